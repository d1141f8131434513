# A Debian package (cpack -G DEB, or the `package` target): scanshade-fw,
# scanshade-sim, the module presets, the example configuration, the systemd
# unit (firmware/CMakeLists.txt installs those), the example scenes and the
# firmware documentation the unit points at. Named scanshade_<version>_<arch>.deb,
# written to the build directory (build/<preset>/).
#
# Configure with CMAKE_INSTALL_PREFIX=/usr (the package presets do): the
# firmware's preset directory and the unit's paths are compiled in from it.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/scanshade/scenes
  FILES_MATCHING PATTERN "*.toml" PATTERN "*.obj")
install(FILES ${PROJECT_SOURCE_DIR}/docs/firmware.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/scanshade)
# The spi and gpio groups own /dev/spidev* and /dev/gpiochip* (packaging/).
install(FILES ${PROJECT_SOURCE_DIR}/packaging/60-scanshade.rules DESTINATION lib/udev/rules.d)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME scanshade)
set(CPACK_PACKAGE_VENDOR scanshade)
set(CPACK_PACKAGE_CONTACT "scanshade maintainers <scanshade@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "fixed-point scan-line polygon renderer for small SPI LCD panels")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
  "scanshade-fw drives an RGB565 SPI panel (MIPI-DCS over spidev, GPIO lines\n through libgpiod) with a fixed-point flat/Gouraud/Phong renderer, started by\n a systemd unit; scanshade-sim renders the same scenes to PNG on any machine.")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_OUTPUT_FILE_PREFIX ${CMAKE_BINARY_DIR})
# The example under /etc is a conffile (dpkg keeps a user's edits on upgrade);
# the live configuration, /etc/scanshade/scanshade-fw.toml, is the user's copy.
file(WRITE ${CMAKE_BINARY_DIR}/deb-control/conffiles "${CMAKE_INSTALL_FULL_SYSCONFDIR}/scanshade/scanshade-fw.toml.example\n")
# postinst makes the groups (groupadd: passwd) and reloads udev and systemd.
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_BINARY_DIR}/deb-control/conffiles
  ${PROJECT_SOURCE_DIR}/packaging/deb/postinst ${PROJECT_SOURCE_DIR}/packaging/deb/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

# dpkg-shlibdeps finds the packages (and, from their symbols files, the
# versions) of the libraries scanshade-fw and scanshade-sim need. For a cross
# build it must read the target's binaries and look in the target's multiarch
# directories: it does when DEB_HOST_ARCH names the target, which cpack sets
# from CPACK_PROJECT_CONFIG_FILE before it runs it. scripts/cross-test.sh
# checks that every library the programs need is covered.
if(CMAKE_CROSSCOMPILING)
  if(CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE armhf)
  endif()
  file(WRITE ${CMAKE_BINARY_DIR}/deb-control/cpack-host-arch.cmake
       "set(ENV{DEB_HOST_ARCH} ${CPACK_DEBIAN_PACKAGE_ARCHITECTURE})\n")
  set(CPACK_PROJECT_CONFIG_FILE ${CMAKE_BINARY_DIR}/deb-control/cpack-host-arch.cmake)
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS passwd)  # and what dpkg-shlibdeps finds
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
include(CPack)
