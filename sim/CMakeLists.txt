# sim/: the host side. Libraries (one per stage) and the scanshade-sim tool.

# Scene files: TOML + OBJ + primitives -> scene_desc (double precision).
add_library(scanshade_scene
  src/scene_load.cpp
  src/obj_mesh.cpp
  src/primitives.cpp
  src/mesh_build.cpp)
target_include_directories(scanshade_scene PUBLIC include)
target_link_libraries(scanshade_scene
  PUBLIC glm::glm
  PRIVATE tomlplusplus::tomlplusplus tinyobjloader::tinyobjloader_double scanshade_warnings)

# PNG files through libpng, written atomically (temp file + rename).
add_library(scanshade_png src/png_io.cpp)
target_include_directories(scanshade_png PUBLIC include)
target_link_libraries(scanshade_png PRIVATE PNG::PNG scanshade_warnings)

# The simulated SPI panel: decodes the DBI byte stream into a GRAM of the
# controller's size, behind the same link interface as spidev.
add_library(scanshade_panel_sim src/panel_sim.cpp)
target_include_directories(scanshade_panel_sim PUBLIC include)
target_link_libraries(scanshade_panel_sim PUBLIC scanshade_hal PRIVATE scanshade_png scanshade_warnings)
