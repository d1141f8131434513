# sim/: the host side, one folder per library (src/ + include/scanshade/sim/),
# and the scanshade-sim tool. In dependency order:
#   scene/      scene files: TOML + OBJ + primitives -> scene_desc (scanshade_scene)
#   png/        PNG files through libpng (scanshade_png)
#   panel/      the simulated SPI panel (scanshade_panel_sim)
#   quantise/   the load-and-quantise boundary: scene_desc -> core scene (scanshade_quantise)
#   render/     the host facade over the core (scanshade_render)
#   reference/  the double-precision references and the report (scanshade_reference)
#   view/       the window that shows frames (scanshade_view_window)
#   tools/      scanshade-sim (and scanshade_sim_tool), scanshade-bench
#   bake/       scanshade-bake: a scene as const data for flash (scanshade_bake_lib)

# The executables stay in <build>/sim/ (the README's and the scripts' paths).
set(SCANSHADE_SIM_BINARY_DIR "${CMAKE_CURRENT_BINARY_DIR}")

add_subdirectory(scene)
add_subdirectory(png)
add_subdirectory(panel)
add_subdirectory(quantise)
add_subdirectory(render)
add_subdirectory(reference)
add_subdirectory(view)
set(SCANSHADE_HAVE_SDL2 ${SCANSHADE_HAVE_SDL2} PARENT_SCOPE)
add_subdirectory(tools)
add_subdirectory(bake)
