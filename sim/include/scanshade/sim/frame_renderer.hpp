// The host-side facade over the fixed-point core: owns the quantised scene and
// the per-frame work memory, renders a frame in bands and hands each band to a
// sink (a PNG writer, the panel driver's flush, the simulated panel).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "scanshade/sim/scene_desc.hpp"

namespace scanshade::sim {

enum class pixel_format : std::uint8_t { rgb565, rgb888 };

struct render_options {
  pixel_format format = pixel_format::rgb565;
  int band_lines = 0;  // 0: the whole frame in one band
};

// One band of finished pixels. For rgb565 `pixels` holds uint16_t values in
// host order (R in bits 15..11); for rgb888 3 bytes per pixel, R first.
// Rows are `width` pixels apart. The memory is valid only during the call.
struct band_view {
  int y0 = 0;
  int lines = 0;
  int width = 0;
  pixel_format format = pixel_format::rgb565;
  const void* pixels = nullptr;
};

struct frame_stats {
  std::uint32_t polygons = 0;        // polygons in the scene
  std::uint32_t polygons_drawn = 0;  // after culling and clipping, with at least one pixel
  std::uint64_t pixels_shaded = 0;   // pixels that passed the depth test and were written
};

class frame_renderer {
 public:
  frame_renderer(const scene_desc& scene, render_options options);
  ~frame_renderer();
  frame_renderer(const frame_renderer&) = delete;
  frame_renderer& operator=(const frame_renderer&) = delete;

  int width() const;
  int height() const;

  // Renders animation frame `frame` (its pose computed from the number alone)
  // and calls `sink` once per band, top to bottom.
  frame_stats render(std::uint64_t frame, const std::function<void(const band_view&)>& sink);

 private:
  struct impl;
  std::unique_ptr<impl> impl_;
};

}  // namespace scanshade::sim
