find_package(GTest REQUIRED)
include(GoogleTest)

# scanshade_add_test(NAME SOURCE... LIBS lib... [RESOURCE_LOCK name])
# RESOURCE_LOCK: ctest runs no two tests holding the same lock at once.
#
# SCANSHADE_SOURCE_DIR and SCANSHADE_TEST_DATA (the checkout's paths) are
# calls into scanshade_test_paths, one small file generated per build, not
# string literals compiled into every test: a clone at another path then
# compiles to the same objects, which the compiler cache reuses
# (scripts/ccache-env.sh). test_paths.hpp declares them.
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp CONTENT [[
#include "test_paths.hpp"
const char* scanshade_test::source_dir() noexcept { return "@PROJECT_SOURCE_DIR@"; }
const char* scanshade_test::test_data_dir() noexcept { return "@CMAKE_CURRENT_SOURCE_DIR@/data"; }
]] @ONLY)
add_library(scanshade_test_paths STATIC ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp)
target_include_directories(scanshade_test_paths PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(scanshade_test_paths INTERFACE -include ${CMAKE_CURRENT_SOURCE_DIR}/test_paths.hpp)
target_compile_definitions(scanshade_test_paths INTERFACE
  "SCANSHADE_SOURCE_DIR=scanshade_test::source_dir()" "SCANSHADE_TEST_DATA=scanshade_test::test_data_dir()")

function(scanshade_add_test name)
  cmake_parse_arguments(T "" "RESOURCE_LOCK" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main scanshade_warnings scanshade_test_paths)
  if(T_RESOURCE_LOCK)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES RESOURCE_LOCK ${T_RESOURCE_LOCK})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# One line per component test file; keep them sorted.
scanshade_add_test(test_png test_png.cpp LIBS scanshade_png)
scanshade_add_test(test_polygon_split test_polygon_split.cpp LIBS scanshade_reference scanshade_scene)
scanshade_add_test(test_scene_load test_scene_load.cpp LIBS scanshade_scene)
scanshade_add_test(test_hal_panel test_hal_panel.cpp LIBS scanshade_hal)
scanshade_add_test(test_hal_dirty test_hal_dirty.cpp LIBS scanshade_hal)
scanshade_add_test(test_panel_sim test_panel_sim.cpp LIBS scanshade_panel_sim scanshade_hal)
scanshade_add_test(test_firmware_config test_firmware_config.cpp LIBS scanshade_fw_config)
scanshade_add_test(test_firmware_run test_firmware_run.cpp LIBS scanshade_panel_sim scanshade_hal scanshade_render scanshade_scene)
scanshade_add_test(test_panel_sim_scenes test_panel_sim_scenes.cpp LIBS scanshade_panel_sim scanshade_render scanshade_scene)
scanshade_add_test(test_facing test_facing.cpp LIBS scanshade_reference scanshade_render scanshade_scene)
scanshade_add_test(test_features test_features.cpp LIBS scanshade_render scanshade_scene)
# test_fixed and test_math check against exact 128-bit references
# (wide_reference.hpp): the compiler's __int128 where there is one, else (a
# 32-bit target: armhf) the tests' own two-half int128 (int128_reference.hpp),
# itself checked by test_int128_reference.
include(CheckCXXSourceCompiles)
check_cxx_source_compiles("__extension__ typedef __int128 i128; int main() { i128 x = 1; return static_cast<int>(x - 1); }"
  SCANSHADE_HAVE_INT128)
if(SCANSHADE_HAVE_INT128)
  set(scanshade_native_int128 1)
else()
  set(scanshade_native_int128 0)
endif()
scanshade_add_test(test_int128_reference test_int128_reference.cpp)
scanshade_add_test(test_fixed test_fixed.cpp test_fixed_portable.cpp LIBS scanshade_core)
# the portable (no __int128) product of wide.hpp, as a Cortex-M0+ build sees it
# and the 16-bit-piece products of a CPU without a long multiply (ARMv6-M)
set_source_files_properties(test_fixed_portable.cpp PROPERTIES COMPILE_OPTIONS "-U__SIZEOF_INT128__;-DSCANSHADE_WIDE_MUL16")
scanshade_add_test(test_math test_math.cpp LIBS scanshade_core)
foreach(t test_int128_reference test_fixed test_math)
  target_compile_definitions(${t} PRIVATE SCANSHADE_TEST_NATIVE_INT128=${scanshade_native_int128})
endforeach()
# The polygon split again with the two-half 128-bit integers of a target
# without __int128 (armhf), its own copy of polygon_split.cpp taking the
# place of the library's, on the same tests (prefixed Portable128.). On a
# target without __int128 the library's copy is that code already, and this
# binary runs it twice over.
add_executable(test_polygon_split_portable test_polygon_split.cpp
  ${PROJECT_SOURCE_DIR}/sim/scene/src/polygon_split.cpp)
set_source_files_properties(${PROJECT_SOURCE_DIR}/sim/scene/src/polygon_split.cpp PROPERTIES
  COMPILE_OPTIONS "-U__SIZEOF_INT128__")
target_link_libraries(test_polygon_split_portable PRIVATE scanshade_reference scanshade_scene GTest::gtest_main
  scanshade_warnings scanshade_test_paths)
gtest_discover_tests(test_polygon_split_portable DISCOVERY_TIMEOUT 60 TEST_PREFIX Portable128.)
scanshade_add_test(test_kernels test_kernels.cpp LIBS scanshade_core)
scanshade_add_test(test_raster test_raster.cpp LIBS scanshade_core)
scanshade_add_test(test_illumination test_illumination.cpp LIBS scanshade_render scanshade_scene)
scanshade_add_test(test_reference test_reference.cpp LIBS scanshade_reference scanshade_scene)
scanshade_add_test(test_product_path test_product_path.cpp LIBS scanshade_reference scanshade_scene)
scanshade_add_test(test_phong_fast test_phong_fast.cpp LIBS scanshade_reference scanshade_render scanshade_scene)
scanshade_add_test(test_render_golden test_render_golden.cpp LIBS scanshade_render scanshade_scene scanshade_png)
scanshade_add_test(test_vertex test_vertex.cpp LIBS scanshade_core)
scanshade_add_test(test_frame_driver test_frame_driver.cpp LIBS scanshade_render scanshade_scene)
scanshade_add_test(test_fw_pipeline test_fw_pipeline.cpp LIBS scanshade_fw_pipeline)

# Every core header compiles alone and twice (include guard), freestanding,
# without exceptions or RTTI (STYLE.md, habit 1): one generated .cpp per
# header, an OBJECT library that is part of `all`.
file(GLOB scanshade_core_headers CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/core/include/scanshade/core/*.hpp")
set(scanshade_header_check_sources "")
foreach(header IN LISTS scanshade_core_headers)
  get_filename_component(stem "${header}" NAME_WE)
  set(source "${CMAKE_CURRENT_BINARY_DIR}/core_header_check/${stem}.cpp")
  file(GENERATE OUTPUT "${source}"
       CONTENT "#include \"scanshade/core/${stem}.hpp\"\n#include \"scanshade/core/${stem}.hpp\"\n")
  list(APPEND scanshade_header_check_sources "${source}")
endforeach()
add_library(core_header_check OBJECT ${scanshade_header_check_sources})
target_link_libraries(core_header_check PRIVATE scanshade_core scanshade_warnings)
target_compile_options(core_header_check PRIVATE -ffreestanding -fno-exceptions -fno-rtti)

# The HAL against a real kernel (scripts/kernel-vm-test.sh: qemu, gpio-sim, an
# SPI capture controller). Opt-in: it downloads Debian's kernel packages and
# takes a minute or more. cmake -DSCANSHADE_KERNEL_VM_TEST=ON, then
# ctest -R kernel_vm_hal (it uses build/release/firmware/scanshade-fw).
option(SCANSHADE_KERNEL_VM_TEST "add the kernel-VM integration test of scanshade-fw (needs root/sudo for apt-get, qemu)" OFF)
if(SCANSHADE_KERNEL_VM_TEST)
  add_test(NAME kernel_vm_hal COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/kernel-vm-test.sh)
  set_tests_properties(kernel_vm_hal PROPERTIES TIMEOUT 1200 LABELS kernel-vm)
endif()

# Every core header alone for a Cortex-M0+ against the freestanding part of
# libstdc++ (arm-none-eabi-g++), and a static frame_work without a static
# constructor. Skipped (exit 77) without the cross compiler; scripts/deps.sh
# installs it.
add_test(NAME core_headers_freestanding COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-core-freestanding.sh)
set_tests_properties(core_headers_freestanding PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The stiff and extreme suite; it also runs the scanshade-sim binary on malformed input.
scanshade_add_test(test_extreme test_extreme.cpp LIBS scanshade_reference scanshade_scene)
target_compile_definitions(test_extreme PRIVATE SCANSHADE_SIM="$<TARGET_FILE:scanshade-sim>")
add_dependencies(test_extreme scanshade-sim)
scanshade_add_test(test_pixel test_pixel.cpp LIBS scanshade_render)
# The RGB565 fast path (eight lanes and scalar) against the general path.
scanshade_add_test(test_span565 test_span565.cpp LIBS scanshade_render scanshade_scene)
scanshade_add_test(test_span_phong_lanes test_span_phong_lanes.cpp LIBS scanshade_render scanshade_scene)
# scanshade-bake: a baked scene (scanshade_bake at build time) against the host path; bad scenes.
include(${PROJECT_SOURCE_DIR}/cmake/scanshade_bake.cmake)
scanshade_add_test(test_bake test_bake.cpp LIBS scanshade_render scanshade_scene)
scanshade_bake(test_bake ${CMAKE_CURRENT_SOURCE_DIR}/data/scene-load/full.toml)
target_compile_definitions(test_bake PRIVATE SCANSHADE_BAKE="$<TARGET_FILE:scanshade-bake>")
# scanshade-sim's commands, in-process (tool.hpp) and as the binary (the README's examples).
scanshade_add_test(test_sim_tool test_sim_tool.cpp LIBS scanshade_sim_tool scanshade_scene)
target_compile_definitions(test_sim_tool PRIVATE SCANSHADE_SIM="$<TARGET_FILE:scanshade-sim>")
add_dependencies(test_sim_tool scanshade-sim)

# The live windows (scanshade-sim view, scanshade-fw --display window) on Xvfb,
# screenshots against `render` and --display sim.
# One private X server at a time: CI once saw a window program fail to open
# a display that Xvfb had just reported while another Xvfb was starting.
scanshade_add_test(test_view_window test_view_window.cpp LIBS scanshade_png scanshade_render RESOURCE_LOCK x_server)
target_compile_definitions(test_view_window PRIVATE SCANSHADE_SIM="$<TARGET_FILE:scanshade-sim>"
  SCANSHADE_FW="$<TARGET_FILE:scanshade-fw>" SCANSHADE_HAVE_SDL2=${SCANSHADE_HAVE_SDL2})
add_dependencies(test_view_window scanshade-sim scanshade-fw)

# The web page (scripts/build-web.sh) in headless Chromium, canvases against `render`.
scanshade_add_test(test_web_page test_web_page.cpp LIBS scanshade_png scanshade_render)
target_compile_definitions(test_web_page PRIVATE SCANSHADE_SIM="$<TARGET_FILE:scanshade-sim>")
add_dependencies(test_web_page scanshade-sim)

# A scene's features decide the code: the frame functions of a flat-only, a
# Gouraud-only, a Phong and a flat triangles-only feature set
# (tests/feature_sets), each an object of its own at -O2 with its kernels out
# of line; the test reads their symbols (nm -C) and fails when a set compiles
# a kernel that it excludes, or lacks one of its own.
add_library(feature_kernels OBJECT feature_sets/flat_only.cpp feature_sets/gouraud_only.cpp feature_sets/phong_blinn.cpp
                                   feature_sets/flat_triangles.cpp feature_sets/flat_triangles_no_depth.cpp)
target_link_libraries(feature_kernels PRIVATE scanshade_core scanshade_warnings)
target_compile_options(feature_kernels PRIVATE -O2 -fno-exceptions -fno-rtti)
add_test(NAME FeatureKernels.ExcludedKernelsAbsent
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:feature_kernels>,:>"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/feature_sets/check_feature_kernels.cmake)

# The tests above that start this build's programs do it through the emulator
# on a cross build (target_program.hpp): CMAKE_CROSSCOMPILING_EMULATOR, its
# words separated by spaces; empty on a native build.
list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " scanshade_emulator)
foreach(t IN ITEMS test_extreme test_firmware_run test_sim_tool test_view_window test_web_page test_bake)
  target_compile_definitions(${t} PRIVATE SCANSHADE_EMULATOR="${scanshade_emulator}")
endforeach()
