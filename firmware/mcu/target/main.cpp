// A baked scene on a bare Cortex-M: frames rendered band by band into one
// static band buffer, each band handed to flush(y0, lines, pixels). Nothing
// allocates; the frame memory is static arrays sized by the bake's capacity
// constants. A board supplies its own flush (a strong definition replaces
// the weak one here) and its own frame loop; docs/mcu.md.
#include <cstdint>

#include "baked_scene.hpp"
#include "scanshade/core/render.hpp"

namespace core = scanshade::core;

#ifndef SCANSHADE_MCU_BAND_LINES
#define SCANSHADE_MCU_BAND_LINES 16
#endif

namespace {

constexpr std::uint32_t band_lines = SCANSHADE_MCU_BAND_LINES;
constexpr std::uint32_t bands = baked::band_count(band_lines);
constexpr std::uint32_t lines_per_band = bands == 1 ? baked::height : band_lines;
// The features the bake derived from the scene; SCANSHADE_MCU_GENERIC=1 builds
// the generic set instead (every feature), to measure what specialising buys.
#if SCANSHADE_MCU_GENERIC
constexpr core::features F = core::generic_rgb565;
#else
constexpr core::features F = baked::features;
#endif

core::transformed_vertex vertices[baked::vertex_capacity];
core::screen_vertex screen_vertices[baked::screen_vertex_capacity];
core::polygon_record polygons[baked::polygon_capacity];
core::polygon_setup setups[baked::polygon_capacity];
std::uint32_t bin_entries[baked::bin_entry_capacity(band_lines)];
std::uint32_t bin_starts[bands + 1];
std::uint16_t color[baked::width * lines_per_band];
std::uint16_t depth[F.depth_test ? baked::width * lines_per_band : 1];

// The animation frames this image renders (the emulator compares both with the host).
constexpr std::uint64_t frames[] = {0, SCANSHADE_MCU_LATER_FRAME};

}  // namespace

extern "C" {
// One finished band: `lines` rows of baked::width RGB565 pixels (host order)
// starting at row y0. Weak: a board's strong definition replaces it.
[[gnu::weak, gnu::noinline]] void flush(int y0, int lines, const std::uint16_t* pixels) {
  (void)y0; (void)lines; (void)pixels;
  __asm__ volatile("" ::: "memory");
}
// Markers the emulator hooks to count instructions per frame.
[[gnu::weak, gnu::noinline]] void frame_begin(std::uint32_t frame) { (void)frame; __asm__ volatile("" ::: "memory"); }
[[gnu::weak, gnu::noinline]] void frame_end(std::uint32_t frame, std::uint32_t dropped, std::uint32_t pixels_shaded) {
  (void)frame; (void)dropped; (void)pixels_shaded;
  __asm__ volatile("" ::: "memory");
}
}

int main() {
  core::frame_memory mem{vertices, baked::vertex_capacity, screen_vertices, baked::screen_vertex_capacity,
                         polygons, baked::polygon_capacity, setups, bin_entries, baked::bin_entry_capacity(band_lines),
                         bin_starts, bands};
  for (const std::uint64_t frame : frames) {
    frame_begin(static_cast<std::uint32_t>(frame));
    core::frame_stats st{};
    const core::frame_geometry geo = core::build_frame<F>(baked::scene, frame, mem, band_lines, st);
    for (std::uint32_t b = 0; b < geo.band_count; ++b) {
      const int y0 = static_cast<int>(b * geo.band_lines);
      const int lines = baked::height - y0 < static_cast<int>(geo.band_lines) ? baked::height - y0 : static_cast<int>(geo.band_lines);
      const core::band_target t{color, F.depth_test ? depth : nullptr, baked::width, baked::width, y0, lines};
      core::render_band<F>(baked::scene, mem, geo, b, t, st);
      flush(y0, lines, color);
    }
    frame_end(static_cast<std::uint32_t>(frame), st.dropped, static_cast<std::uint32_t>(st.pixels_shaded));
  }
  return 0;
}
