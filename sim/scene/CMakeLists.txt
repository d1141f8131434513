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
