# scanshade-bake: a scene baked for flash (a host tool; docs/mcu.md).
add_library(scanshade_bake_lib src/bake.cpp)
target_include_directories(scanshade_bake_lib PUBLIC include)
target_link_libraries(scanshade_bake_lib PUBLIC scanshade_quantise PRIVATE scanshade_warnings)

add_executable(scanshade-bake src/main.cpp)
target_link_libraries(scanshade-bake PRIVATE scanshade_bake_lib scanshade_quantise scanshade_scene CLI11::CLI11 scanshade_warnings)
