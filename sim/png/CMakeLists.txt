# PNG files through libpng, written atomically (temp file + rename).
add_library(scanshade_png src/png_io.cpp)
target_include_directories(scanshade_png PUBLIC include)
target_link_libraries(scanshade_png PRIVATE PNG::PNG scanshade_warnings)
