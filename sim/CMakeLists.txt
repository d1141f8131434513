# sim/: the host side. Libraries (one per stage) and the scanshade-sim tool.

# Scene files: TOML + OBJ + primitives -> scene_desc (double precision).
add_library(scanshade_scene
  src/scene_load.cpp
  src/obj_mesh.cpp
  src/primitives.cpp
  src/mesh_build.cpp
  src/polygon_split.cpp)
target_include_directories(scanshade_scene PUBLIC include)
target_link_libraries(scanshade_scene
  PUBLIC glm::glm
  PRIVATE scanshade_core tomlplusplus::tomlplusplus tinyobjloader::tinyobjloader_double scanshade_warnings)

# PNG files through libpng, written atomically (temp file + rename).
add_library(scanshade_png src/png_io.cpp)
target_include_directories(scanshade_png PUBLIC include)
target_link_libraries(scanshade_png PRIVATE PNG::PNG scanshade_warnings)

# The simulated SPI panel: decodes the DBI byte stream into a GRAM of the
# controller's size, behind the same link interface as spidev.
add_library(scanshade_panel_sim src/panel_sim.cpp)
target_include_directories(scanshade_panel_sim PUBLIC include)
target_link_libraries(scanshade_panel_sim PUBLIC scanshade_hal PRIVATE scanshade_png scanshade_warnings)

# The load-and-quantise boundary and the host facade over the core.
add_library(scanshade_render src/quantise.cpp src/frame_renderer.cpp src/frame_image.cpp src/measure.cpp)
target_include_directories(scanshade_render PUBLIC include)
target_link_libraries(scanshade_render PUBLIC scanshade_core scanshade_scene glm::glm PRIVATE scanshade_warnings)

# The double-precision references (same-model and ideal), the comparison and
# the error-against-run-time report.
add_library(scanshade_reference src/reference.cpp src/report.cpp)
target_include_directories(scanshade_reference PUBLIC include)
target_link_libraries(scanshade_reference PUBLIC scanshade_render glm::glm PRIVATE scanshade_warnings)

# A window that shows frames scaled up (scanshade-sim view, scanshade-fw
# --display window): SDL2 when found, else a backend that says it is missing.
find_package(SDL2 CONFIG QUIET)
if(TARGET SDL2::SDL2)
  set(scanshade_sdl2 SDL2::SDL2)
else()
  pkg_check_modules(SDL2 QUIET IMPORTED_TARGET sdl2)
  if(TARGET PkgConfig::SDL2)
    set(scanshade_sdl2 PkgConfig::SDL2)
  endif()
endif()
if(scanshade_sdl2)
  add_library(scanshade_view_window src/view_window_sdl.cpp)
  target_link_libraries(scanshade_view_window PRIVATE ${scanshade_sdl2})
  set(SCANSHADE_HAVE_SDL2 1 PARENT_SCOPE)
else()
  message(STATUS "scanshade: SDL2 not found (libsdl2-dev): `scanshade-sim view` and `scanshade-fw --display window` will say so")
  add_library(scanshade_view_window src/view_window_none.cpp)
  set(SCANSHADE_HAVE_SDL2 0 PARENT_SCOPE)
endif()
target_include_directories(scanshade_view_window PUBLIC include)
target_link_libraries(scanshade_view_window PUBLIC scanshade_render PRIVATE scanshade_warnings)

# The render and report commands, apart from the command line so the tests can call them.
add_library(scanshade_sim_tool src/tool.cpp)
target_include_directories(scanshade_sim_tool PUBLIC include)
target_link_libraries(scanshade_sim_tool PUBLIC scanshade_render PRIVATE scanshade_reference scanshade_png scanshade_warnings)

add_executable(scanshade-sim src/main.cpp src/view.cpp)
target_link_libraries(scanshade-sim PRIVATE scanshade_sim_tool scanshade_render scanshade_reference scanshade_view_window
  CLI11::CLI11 scanshade_warnings)
install(TARGETS scanshade-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Frame-time benchmarks (Google Benchmark); never run as a test.
find_package(benchmark REQUIRED)
add_executable(scanshade-bench src/bench_render.cpp)
target_link_libraries(scanshade-bench PRIVATE scanshade_render benchmark::benchmark scanshade_warnings)
target_compile_definitions(scanshade-bench PRIVATE SCANSHADE_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
