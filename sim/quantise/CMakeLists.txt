# The load-and-quantise boundary: scene_desc (double) -> the core's fixed-point
# scene and frame. Needs the scene types and the core only, not the facade.
add_library(scanshade_quantise src/quantise.cpp)
target_include_directories(scanshade_quantise PUBLIC include)
target_link_libraries(scanshade_quantise PUBLIC scanshade_core scanshade_scene glm::glm PRIVATE scanshade_warnings)
