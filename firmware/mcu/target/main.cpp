// A baked scene on a bare Cortex-M: frames rendered band by band into one
// static band buffer, each band handed to flush(y0, lines, pixels). Nothing
// allocates; the frame memory is one static core::frame_work (zero-initialised
// .bss, no constructor) sized at compile time by core::capacity from the
// bake's scene limits and the pool of set-ups this board holds. A board
// supplies its own flush (a strong definition replaces the weak one here) and
// its own frame loop; docs/mcu.md.
#include <cstdint>

#include "baked_scene.hpp"
#include "scanshade/core/frame_driver.hpp"

namespace core = scanshade::core;

#ifndef SCANSHADE_MCU_BAND_LINES
#define SCANSHADE_MCU_BAND_LINES 16
#endif
#ifndef SCANSHADE_MCU_ACTIVE_POLYGONS
#define SCANSHADE_MCU_ACTIVE_POLYGONS 0
#endif
#ifndef SCANSHADE_MCU_KEPT_SETUPS
#define SCANSHADE_MCU_KEPT_SETUPS 0
#endif

namespace {

// The features the bake derived from the scene; SCANSHADE_MCU_GENERIC=1 builds
// the generic set instead (every feature, but the depth test where the scene
// turns it off, as the host draws it), to measure what specialising buys.
#if SCANSHADE_MCU_GENERIC
constexpr core::features F = [] {
  core::features f = core::generic_rgb565;
  f.depth_test = baked::features.depth_test;
  return f;
}();
#else
constexpr core::features F = baked::features;
#endif

// The scene's limits in bands of SCANSHADE_MCU_BAND_LINES rows, with an
// active list of SCANSHADE_MCU_ACTIVE_POLYGONS polygons (0: every polygon; a
// band crossed by more is drawn in several passes, the same pixels), of
// which SCANSHADE_MCU_KEPT_SETUPS keep their set-ups from band to band (0:
// all; a polygon crossing bands without one is set up again at each).
constexpr core::scene_limits limits = [] {
  core::scene_limits l = baked::limits(SCANSHADE_MCU_BAND_LINES);
  l.active_polygons = SCANSHADE_MCU_ACTIVE_POLYGONS;
  l.kept_setups = SCANSHADE_MCU_KEPT_SETUPS;
  return l;
}();
static_assert(F.format == core::pixel_format::rgb565, "flush takes host-order RGB565");

core::frame_work_of<limits, F> work;  // pool slots, vertices, records and depth band as F needs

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
  core::frame_memory mem = work.memory();
  const core::band_buffer buffer = work.bands();
  for (const std::uint64_t frame : frames) {
    frame_begin(static_cast<std::uint32_t>(frame));
    core::frame_stats st{};
    core::render_frame<F>(baked::scene, frame, mem, buffer, [](const core::band_view& b) {
      flush(b.y0, b.lines, static_cast<const std::uint16_t*>(b.pixels));
      return true;
    }, st);
    frame_end(static_cast<std::uint32_t>(frame), st.dropped, static_cast<std::uint32_t>(st.pixels_shaded));
  }
  return 0;
}
