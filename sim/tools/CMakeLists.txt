# The render and report commands, apart from the command line so the tests can call them.
add_library(scanshade_sim_tool src/tool.cpp)
target_include_directories(scanshade_sim_tool PUBLIC include)
target_link_libraries(scanshade_sim_tool PUBLIC scanshade_render PRIVATE scanshade_reference scanshade_png scanshade_warnings)

add_executable(scanshade-sim src/main.cpp src/view.cpp)
target_link_libraries(scanshade-sim PRIVATE scanshade_sim_tool scanshade_render scanshade_reference scanshade_view_window
  CLI11::CLI11 scanshade_warnings)
set_target_properties(scanshade-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${SCANSHADE_SIM_BINARY_DIR}")
install(TARGETS scanshade-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Frame-time benchmarks (Google Benchmark); never run as a test.
find_package(benchmark REQUIRED)
add_executable(scanshade-bench src/bench_render.cpp)
target_link_libraries(scanshade-bench PRIVATE scanshade_render benchmark::benchmark scanshade_warnings)
target_compile_definitions(scanshade-bench PRIVATE SCANSHADE_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
set_target_properties(scanshade-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${SCANSHADE_SIM_BINARY_DIR}")
