// A whole frame as 8-bit RGB, collected from the bands a frame_renderer hands
// out: what the PNG shows and what the references are compared against.
#pragma once

#include <cstdint>
#include <vector>

#include "scanshade/sim/frame_renderer.hpp"

namespace scanshade::sim {

struct rgb_image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes a pixel, rows packed
};

// Copies one band into the image: rgb565 expanded as (v << 3) | (v >> 2) for
// 5 bits and (v << 2) | (v >> 4) for 6 bits, rgb888 as it is.
void copy_band(const band_view& band, rgb_image& image);

// Renders frame `frame` and returns it with its statistics.
rgb_image render_image(frame_renderer& renderer, std::uint64_t frame, frame_stats* stats = nullptr);

}  // namespace scanshade::sim
