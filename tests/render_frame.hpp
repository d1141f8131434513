#pragma once
// One frame of a quantised scene rendered by the core with feature set F in
// one band over the whole screen (no simulator facade): its pixels as RGB565
// (an RGB888 set's packed afterwards), its depth values and the pixels
// shaded. For the tests that compare two sets' frames pixel for pixel.
#include <cstdint>
#include <vector>

#include "scanshade/core/pixel.hpp"
#include "scanshade/core/render.hpp"
#include "scanshade/sim/frame_memory.hpp"
#include "scanshade/sim/quantise.hpp"

namespace scanshade_test {

struct frame_out {
  std::vector<std::uint16_t> color;  // RGB565 (packed from RGB888 for that format)
  std::vector<std::uint16_t> depth;
  std::uint64_t pixels_shaded = 0;
};

template <scanshade::core::features F>
frame_out render_frame(const scanshade::sim::quantised_scene& q, std::uint64_t frame) {
  namespace core = scanshade::core;
  const core::scene& sc = q.scene();
  const auto n = static_cast<std::size_t>(sc.out.width * sc.out.height);
  scanshade::sim::host_frame_memory work(core::limits_of(sc, 0), F.format);
  core::frame_memory& mem = work.memory();
  core::frame_stats st{};
  core::frame_geometry geo = core::build_frame<F>(sc, frame, mem, 0, st);
  frame_out out;
  out.depth.resize(n);
  if constexpr (core::is_rgb565(F.format)) {
    out.color.resize(n);
    const core::band_target t{out.color.data(), out.depth.data(), sc.out.width, sc.out.width, 0, sc.out.height};
    core::render_band<F>(sc, mem, geo, 0, t, st);
  } else {
    std::vector<std::uint8_t> rgb(3 * n);
    const core::band_target t{rgb.data(), out.depth.data(), sc.out.width, sc.out.width, 0, sc.out.height};
    core::render_band<F>(sc, mem, geo, 0, t, st);
    out.color.resize(n);
    for (std::size_t i = 0; i < n; ++i) out.color[i] = core::pack_rgb565(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
  }
  out.pixels_shaded = st.pixels_shaded;
  return out;
}

// The pixels (or depth values) in which two frames differ
inline std::size_t differing(const std::vector<std::uint16_t>& a, const std::vector<std::uint16_t>& b) {
  std::size_t d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d += a[i] != b[i] ? 1 : 0;
  return d;
}

}  // namespace scanshade_test
