# scanshade_bake(TARGET scene.toml [NAMESPACE ns]): bakes the scene at build
# time (scanshade-bake) into <binary dir>/baked/TARGET/baked_scene.hpp and puts
# that directory on TARGET's include path, so its sources `#include
# "baked_scene.hpp"`. The tool is the scanshade-bake target of this build (in
# a cross build, run through CMAKE_CROSSCOMPILING_EMULATOR) or, in a build
# that has no such target (the bare-metal one), SCANSHADE_BAKE_EXECUTABLE (a
# host build's scanshade-bake).
function(scanshade_bake target scene)
  cmake_parse_arguments(B "" "NAMESPACE" "" ${ARGN})
  if(NOT B_NAMESPACE)
    set(B_NAMESPACE baked)
  endif()
  if(TARGET scanshade-bake)
    # a cross build runs its own scanshade-bake through the emulator (qemu-user)
    set(tool ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:scanshade-bake>)
    set(tool_dep scanshade-bake)
  elseif(SCANSHADE_BAKE_EXECUTABLE)
    set(tool ${SCANSHADE_BAKE_EXECUTABLE})
    set(tool_dep ${SCANSHADE_BAKE_EXECUTABLE})
  else()
    message(FATAL_ERROR "scanshade_bake: no scanshade-bake target and no SCANSHADE_BAKE_EXECUTABLE")
  endif()
  get_filename_component(scene_abs "${scene}" ABSOLUTE)
  set(dir "${CMAKE_CURRENT_BINARY_DIR}/baked/${target}")
  set(header "${dir}/baked_scene.hpp")
  add_custom_command(OUTPUT "${header}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${dir}"
    COMMAND ${tool} "${scene_abs}" -o "${header}" --namespace ${B_NAMESPACE}
    DEPENDS "${scene_abs}" ${tool_dep}
    COMMENT "Baking ${scene} for ${target}"
    VERBATIM)
  add_custom_target(${target}_baked DEPENDS "${header}")
  add_dependencies(${target} ${target}_baked)
  target_include_directories(${target} PRIVATE "${dir}")
endfunction()
