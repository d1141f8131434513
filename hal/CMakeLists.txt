# hal/: the bus, DBI device and panel layers (portable), and the Linux link
# (spidev + libgpiod v1 or v2, chosen from the pkg-config version).

add_library(scanshade_hal
  src/errors.cpp
  src/spi_log.cpp
  src/dbi_bus.cpp
  src/panels.cpp
  src/panel.cpp
  src/dirty.cpp)
target_include_directories(scanshade_hal PUBLIC include)
target_compile_features(scanshade_hal PUBLIC cxx_std_20)
target_link_libraries(scanshade_hal PRIVATE scanshade_warnings)

pkg_check_modules(GPIOD IMPORTED_TARGET libgpiod)
if(GPIOD_FOUND AND GPIOD_VERSION VERSION_GREATER_EQUAL 2.0)
  set(SCANSHADE_GPIO_BACKEND src/gpiod_v2.cpp)
elseif(GPIOD_FOUND AND GPIOD_VERSION VERSION_GREATER_EQUAL 1.5)
  set(SCANSHADE_GPIO_BACKEND src/gpiod_v1.cpp)
else()
  message(STATUS "libgpiod not found: scanshade-fw will only drive the simulated panel")
  set(SCANSHADE_GPIO_BACKEND src/gpio_none.cpp)
endif()

add_library(scanshade_hal_linux
  src/spidev_link.cpp
  src/gpio_common.cpp
  ${SCANSHADE_GPIO_BACKEND})
target_link_libraries(scanshade_hal_linux
  PUBLIC scanshade_hal
  PRIVATE scanshade_warnings)
if(GPIOD_FOUND)
  target_link_libraries(scanshade_hal_linux PRIVATE PkgConfig::GPIOD)
  message(STATUS "libgpiod ${GPIOD_VERSION}: ${SCANSHADE_GPIO_BACKEND}")
endif()
