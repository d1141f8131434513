// A Cortex-M0+ image of the core for one feature set (SCANSHADE_SIZE_SET,
// a name from feature_sets.hpp): build_frame and render_band instantiated
// and called from the entry point, nothing else. scripts/mcu-core-size.sh
// compiles it with -Os and section GC and prints the .text it keeps.
#include <cstdint>

#include "feature_sets.hpp"
#include "scanshade/core/render.hpp"

#ifndef SCANSHADE_SIZE_SET
#error "define SCANSHADE_SIZE_SET to a feature set of feature_sets.hpp"
#endif

namespace {
constexpr scanshade::core::features F = scanshade::feature_sets::SCANSHADE_SIZE_SET;
}

// Inputs the compiler cannot see through: the calls below are kept whole.
extern "C" {
const scanshade::core::scene* volatile size_scene;
scanshade::core::frame_memory* volatile size_memory;
scanshade::core::band_target* volatile size_target;
volatile std::uint32_t size_band_lines;
volatile std::uint32_t size_frame;
scanshade::core::frame_stats size_stats;
scanshade::core::frame_geometry size_geometry;

[[noreturn]] void _start() {
  for (;;) {
    size_geometry = scanshade::core::build_frame<F>(*size_scene, size_frame, *size_memory, size_band_lines, size_stats);
    for (std::uint32_t b = 0; b < size_geometry.band_count; ++b)
      scanshade::core::render_band<F>(*size_scene, *size_memory, size_geometry, b, *size_target, size_stats);
  }
}
}
