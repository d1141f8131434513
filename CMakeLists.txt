cmake_minimum_required(VERSION 3.25)
project(scanshade VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SCANSHADE_WERROR "Treat warnings as errors" OFF)
option(SCANSHADE_HOST "Build the host side (simulator, HAL, firmware, tests)" ON)
option(SCANSHADE_FUZZ "Build the libFuzzer targets (clang only)" OFF)
option(SCANSHADE_HOST_AVX2 "Build for x86-64-v3 (AVX2) when the build machine has it" OFF)

# The host binaries run where they are built: on an x86-64 machine with AVX2
# the eight-lane spans (core/span_lanes.hpp) take one register instead of two.
# Checked by running a probe, so a machine without AVX2 keeps the baseline.
if(SCANSHADE_HOST_AVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set(probe "${CMAKE_BINARY_DIR}/isa-probe/probe.cpp")
  file(WRITE "${probe}" "int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"x86-64-v3\") ? 0 : 1; }\n")
  try_run(isa_run isa_compile "${CMAKE_BINARY_DIR}/isa-probe" "${probe}")
  if(isa_compile AND isa_run EQUAL 0)
    add_compile_options(-march=x86-64-v3)
    message(STATUS "scanshade: building for x86-64-v3 (this machine has AVX2)")
  else()
    message(STATUS "scanshade: this machine has no x86-64-v3; baseline x86-64")
  endif()
endif()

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
  add_subdirectory(sim/bake)
  add_subdirectory(hal)
  add_subdirectory(firmware)
  include(cmake/package.cmake)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
endif()
if(SCANSHADE_FUZZ)
  add_subdirectory(fuzz)
endif()
