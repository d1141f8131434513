# firmware/: scanshade-fw, its module presets and the systemd unit.

add_library(scanshade_fw_config STATIC src/fw_config.cpp)
# toml++'s value<int64_t>() casts a float without a range check; GCC's
# -fsanitize=undefined leaves such casts unchecked, so a sanitized build
# checks them here (a config with width = 1e300 must be refused, not cast).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
  target_compile_options(scanshade_fw_config PRIVATE -fsanitize=float-cast-overflow)
endif()
target_include_directories(scanshade_fw_config PUBLIC src)
target_link_libraries(scanshade_fw_config
  PUBLIC scanshade_hal
  # scanshade_scene for its TOML source-text helper (toml_source.hpp)
  PRIVATE scanshade_scene tomlplusplus::tomlplusplus scanshade_warnings)

# The band pipeline apart, so its unit test can drive it without a panel.
find_package(Threads REQUIRED)
add_library(scanshade_fw_pipeline STATIC src/band_pipeline.cpp)
target_include_directories(scanshade_fw_pipeline PUBLIC src)
target_link_libraries(scanshade_fw_pipeline PUBLIC scanshade_hal Threads::Threads PRIVATE scanshade_warnings)

add_executable(scanshade-fw src/main.cpp src/cli.cpp src/frame_loop.cpp src/band_source.cpp src/replay.cpp
  src/report.cpp src/display_window.cpp)
target_link_libraries(scanshade-fw PRIVATE
  scanshade_fw_config scanshade_fw_pipeline scanshade_hal_linux scanshade_panel_sim scanshade_view_window CLI11::CLI11
  scanshade_warnings)
# The scene through the core's frame driver: the scene loader and the
# quantiser, not the host facade (frame_renderer).
if(TARGET scanshade_quantise AND TARGET scanshade_scene)
  target_link_libraries(scanshade-fw PRIVATE scanshade_quantise scanshade_scene scanshade_core)
  target_compile_definitions(scanshade-fw PRIVATE SCANSHADE_FW_HAVE_RENDER=1)
else()
  message(STATUS "scanshade-fw: no scanshade_quantise, only the built-in test pattern")
  target_compile_definitions(scanshade-fw PRIVATE SCANSHADE_FW_HAVE_RENDER=0)
endif()
target_compile_definitions(scanshade-fw PRIVATE
  SCANSHADE_FW_PRESET_DIR="${CMAKE_INSTALL_FULL_DATADIR}/scanshade/presets"
  SCANSHADE_FW_SOURCE_PRESET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/presets")

# cmake --install: the binary, the presets, an example config and the unit.
install(TARGETS scanshade-fw RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB SCANSHADE_FW_PRESETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/presets/*.toml)
install(FILES ${SCANSHADE_FW_PRESETS} DESTINATION ${CMAKE_INSTALL_DATADIR}/scanshade/presets)
set(SCANSHADE_FW_BIN ${CMAKE_INSTALL_FULL_BINDIR}/scanshade-fw)
set(SCANSHADE_FW_CONF ${CMAKE_INSTALL_FULL_SYSCONFDIR}/scanshade/scanshade-fw.toml)
configure_file(scanshade-fw.service.in ${CMAKE_CURRENT_BINARY_DIR}/scanshade-fw.service @ONLY)
set(SCANSHADE_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING
  "where the systemd unit goes, relative to the install prefix")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/scanshade-fw.service DESTINATION ${SCANSHADE_SYSTEMD_UNIT_DIR})
install(FILES presets/st7789-240x240-hat.toml DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/scanshade
  RENAME scanshade-fw.toml.example)
