# core/: the freestanding fixed-point renderer, header-only.
add_library(scanshade_core INTERFACE)
target_include_directories(scanshade_core INTERFACE include)
target_compile_features(scanshade_core INTERFACE cxx_std_20)
