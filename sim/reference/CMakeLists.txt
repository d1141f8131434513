# The double-precision references (same-model and ideal), the comparison and
# the error-against-run-time report.
add_library(scanshade_reference src/reference.cpp src/report.cpp)
target_include_directories(scanshade_reference PUBLIC include)
target_link_libraries(scanshade_reference PUBLIC scanshade_render glm::glm PRIVATE scanshade_warnings)
