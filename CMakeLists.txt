cmake_minimum_required(VERSION 3.25)
project(scanshade VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SCANSHADE_WERROR "Treat warnings as errors" OFF)
option(SCANSHADE_HOST "Build the host side (simulator, HAL, firmware, tests)" ON)
option(SCANSHADE_FUZZ "Build the libFuzzer targets (clang only)" OFF)

add_library(scanshade_warnings INTERFACE)
target_compile_options(scanshade_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # GCC 12 at -O3 reports std::string appends as overlapping memcpy (GCC bug 105329)
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${SCANSHADE_WERROR}>:-Werror>)

add_subdirectory(core)
if(SCANSHADE_HOST)
  include(GNUInstallDirs)
  find_package(PkgConfig REQUIRED)
  find_package(glm REQUIRED)
  find_package(tomlplusplus REQUIRED)
  find_package(tinyobjloader REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(PNG REQUIRED)
  add_subdirectory(sim)
  add_subdirectory(hal)
  add_subdirectory(firmware)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
endif()
if(SCANSHADE_FUZZ)
  add_subdirectory(fuzz)
endif()
