# The bare-metal ELFs: for every scene in SCANSHADE_MCU_SCENES, one for
# Cortex-M0+ (ARMv6-M: no FPU, no hardware divide) and one for Cortex-M4,
# each named SCENE-CPU.elf. Built with cmake/toolchains/arm-none-eabi.cmake
# from the host build (firmware/mcu/CMakeLists.txt), which passes the host's
# scanshade-bake as SCANSHADE_BAKE_EXECUTABLE.
cmake_minimum_required(VERSION 3.25)
project(scanshade_mcu LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(SCANSHADE_MCU_SCENES "" CACHE STRING "scene files to bake, one pair of ELFs each")
set(SCANSHADE_MCU_CPUS "cortex-m0plus;cortex-m4" CACHE STRING "CPUs (-mcpu) to build each scene for")
set(SCANSHADE_MCU_BAND_LINES 16 CACHE STRING "rows per band")
set(SCANSHADE_MCU_ACTIVE_POLYGONS 0 CACHE STRING "polygons the active list holds (0: every polygon; a band crossed by more is drawn in passes)")
set(SCANSHADE_MCU_KEPT_SETUPS 0 CACHE STRING "set-ups kept from band to band (0: one per active polygon; others are set up as drawn)")
set(SCANSHADE_MCU_LATER_FRAME 37 CACHE STRING "the second animation frame each ELF renders")
option(SCANSHADE_MCU_GENERIC "build with the generic feature set instead of the scene's (for comparison)" OFF)

set(root ${CMAKE_CURRENT_SOURCE_DIR}/../../..)
include(${root}/cmake/scanshade_bake.cmake)
add_subdirectory(${root}/core core)

add_library(mcu_options INTERFACE)
target_compile_options(mcu_options INTERFACE
  -Os -g -ffunction-sections -fdata-sections -mthumb -mfloat-abi=soft -fno-tree-loop-distribute-patterns
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit>
  -fno-unwind-tables -fno-asynchronous-unwind-tables
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)
target_link_options(mcu_options INTERFACE
  -mthumb -mfloat-abi=soft -nostartfiles -nostdlib -T ${CMAKE_CURRENT_SOURCE_DIR}/mcu.ld
  -Wl,--gc-sections -Wl,--no-warn-rwx-segments)
# memcpy and memset (struct copies, clears) from newlib-nano's libc; the 64-bit
# helpers (__aeabi_lmul, __aeabi_uldivmod, ...) from libgcc. Nothing else of
# the C library is referenced, so no heap and no stdio is linked.
target_link_libraries(mcu_options INTERFACE -Wl,--start-group c_nano gcc -Wl,--end-group)

foreach(scene IN LISTS SCANSHADE_MCU_SCENES)
  get_filename_component(name "${scene}" NAME_WE)
  foreach(cpu IN LISTS SCANSHADE_MCU_CPUS)
    set(t ${name}-${cpu})
    add_executable(${t} main.cpp startup.c)
    set_target_properties(${t} PROPERTIES SUFFIX .elf)
    target_compile_options(${t} PRIVATE -mcpu=${cpu})
    target_link_options(${t} PRIVATE -mcpu=${cpu} -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${t}.map)
    target_compile_definitions(${t} PRIVATE SCANSHADE_MCU_BAND_LINES=${SCANSHADE_MCU_BAND_LINES}
      SCANSHADE_MCU_ACTIVE_POLYGONS=${SCANSHADE_MCU_ACTIVE_POLYGONS} SCANSHADE_MCU_KEPT_SETUPS=${SCANSHADE_MCU_KEPT_SETUPS}
      SCANSHADE_MCU_LATER_FRAME=${SCANSHADE_MCU_LATER_FRAME} SCANSHADE_MCU_GENERIC=$<BOOL:${SCANSHADE_MCU_GENERIC}>)
    target_link_libraries(${t} PRIVATE scanshade_core mcu_options)
    scanshade_bake(${t} ${scene})
  endforeach()
endforeach()
