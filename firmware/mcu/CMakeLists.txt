# The microcontroller builds (SCANSHADE_MCU=ON; cmake --workflow --preset mcu).
# The host build bakes each scene of scenes/mcu/ with its own scanshade-bake
# and builds the bare-metal ELFs in a nested build with the arm-none-eabi
# toolchain (target/): ELFs under <build>/firmware/mcu/elf/. The tests run each
# ELF in Unicorn against the host render (run_elf.py) and check its symbols
# (check_symbols.py).
include(ExternalProject)
find_program(SCANSHADE_ARM_GCC arm-none-eabi-gcc)
find_program(SCANSHADE_ARM_NM arm-none-eabi-nm)
if(NOT SCANSHADE_ARM_GCC OR NOT SCANSHADE_ARM_NM)
  message(FATAL_ERROR "SCANSHADE_MCU: arm-none-eabi-gcc not found (Debian: gcc-arm-none-eabi libnewlib-arm-none-eabi "
                      "libstdc++-arm-none-eabi-newlib; scripts/deps.sh installs them)")
endif()
set(SCANSHADE_MCU_SCENE_DIR "${PROJECT_SOURCE_DIR}/scenes/mcu" CACHE PATH "scenes to build for the microcontrollers")
set(SCANSHADE_MCU_BAND_LINES 16 CACHE STRING "rows per band of the microcontroller builds")
# the active list's polygons (0: every polygon); a band crossed by more
# polygons is drawn in several passes, the same pixels. 84: the most triangles
# crossing one 16-line band of the bench sphere over frames 0..719; of them,
# at most 36 cross into a later band at once and keep a set-up (the others
# are set up as they are drawn): SCANSHADE_MCU_KEPT_SETUPS
# (test_frame_driver FrameDriver.TheMcuSpheresBusiestBand prints both; 68 and 36 for 8 lines)
set(SCANSHADE_MCU_ACTIVE_POLYGONS 84 CACHE STRING "polygons the microcontroller builds' active list holds (0: every polygon)")
set(SCANSHADE_MCU_KEPT_SETUPS 36 CACHE STRING "set-ups they keep from band to band (0: one per active polygon)")
set(cpus cortex-m0plus cortex-m4)
set(later_frame 37)
file(GLOB scenes CONFIGURE_DEPENDS "${SCANSHADE_MCU_SCENE_DIR}/*.toml")
list(SORT scenes)
set(elf_dir "${CMAKE_CURRENT_BINARY_DIR}/elf")
# lists go to the nested build with | between items (LIST_SEPARATOR)
string(REPLACE ";" "|" scenes_arg "${scenes}")
string(REPLACE ";" "|" cpus_arg "${cpus}")
ExternalProject_Add(mcu_firmware
  SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/target"
  BINARY_DIR "${elf_dir}"
  CMAKE_ARGS
    -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/toolchains/arm-none-eabi.cmake
    -DCMAKE_BUILD_TYPE=MinSizeRel
    -DSCANSHADE_BAKE_EXECUTABLE=$<TARGET_FILE:scanshade-bake>
    "-DSCANSHADE_MCU_SCENES=${scenes_arg}"
    "-DSCANSHADE_MCU_CPUS=${cpus_arg}"
    -DSCANSHADE_MCU_BAND_LINES=${SCANSHADE_MCU_BAND_LINES}
    -DSCANSHADE_MCU_ACTIVE_POLYGONS=${SCANSHADE_MCU_ACTIVE_POLYGONS}
    -DSCANSHADE_MCU_KEPT_SETUPS=${SCANSHADE_MCU_KEPT_SETUPS}
    -DSCANSHADE_MCU_LATER_FRAME=${later_frame}
  LIST_SEPARATOR |
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  DEPENDS scanshade-bake)

if(BUILD_TESTING)
  # Debian's python3, which python3-unicorn installs into (not a pyenv one)
  find_program(SCANSHADE_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  foreach(scene IN LISTS scenes)
    get_filename_component(name "${scene}" NAME_WE)
    foreach(cpu IN LISTS cpus)
      set(elf "${elf_dir}/${name}-${cpu}.elf")
      add_test(NAME mcu.run.${name}-${cpu}
        COMMAND ${SCANSHADE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_elf.py "${elf}" --scene "${scene}"
                --sim $<TARGET_FILE:scanshade-sim> --cpu ${cpu} --nm ${SCANSHADE_ARM_NM})
      set_tests_properties(mcu.run.${name}-${cpu} PROPERTIES TIMEOUT 600)
      add_test(NAME mcu.symbols.${name}-${cpu}
        COMMAND ${SCANSHADE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.py "${elf}" --nm ${SCANSHADE_ARM_NM})
    endforeach()
  endforeach()
endif()
