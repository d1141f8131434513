# The host facade over the core: frame_renderer, frame images, measurements.
add_library(scanshade_render src/frame_renderer.cpp src/frame_image.cpp src/measure.cpp)
target_include_directories(scanshade_render PUBLIC include)
target_link_libraries(scanshade_render
  PUBLIC scanshade_core scanshade_quantise scanshade_scene glm::glm
  PRIVATE scanshade_warnings)
