# fuzz/: libFuzzer targets for the scene and OBJ loaders (clang only). Built
# by the "fuzz" preset, which compiles everything with
# -fsanitize=fuzzer-no-link,address,undefined; the targets link the fuzzer
# runtime. scripts/fuzz.sh builds and runs them over fuzz/corpus/*.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SCANSHADE_FUZZ needs clang (libFuzzer); use the fuzz preset")
endif()

function(scanshade_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE scanshade_scene scanshade_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE
    SCANSHADE_FUZZ_MESH_DIR="${PROJECT_SOURCE_DIR}/tests/data/scene-load/meshes")
endfunction()

scanshade_add_fuzzer(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE tomlplusplus::tomlplusplus)  # to skip huge primitives
scanshade_add_fuzzer(fuzz_obj fuzz_obj.cpp)
