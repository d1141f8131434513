// A band of finished rows as the frame driver hands it on, and the memory it
// draws bands into: the one band type of the core, the host tools, the
// firmware and its pipeline.
#pragma once

#include <cstdint>

#include "scanshade/core/features.hpp"

namespace scanshade::core {

// Bytes of one colour pixel.
constexpr std::uint32_t pixel_bytes(pixel_format f) { return is_rgb565(f) ? 2 : 3; }

// Where bands are drawn: one colour buffer, or two that alternate (band b
// into color[b % count]) so that a band can be sent while the next is drawn.
// With two, band b's pixels may still be read after its flush returns, up to
// the return of band b + 1's flush (which must wait for that), and the last
// band's up to the next frame.
struct band_buffer {
  void* color[2];
  std::uint32_t count;    // 1 or 2
  std::uint16_t* depth;   // lines * stride values
  std::uint32_t lines;    // rows each buffer holds (the band height)
  std::uint32_t stride;   // pixels between rows, at least the width
};

// One finished band: rows [y0, y0 + lines) of the frame. For the rgb565
// formats `pixels` holds 16-bit values (host order for rgb565, big-endian
// bytes for rgb565_be), for rgb888 three bytes per pixel, R first. Rows are
// `stride` pixels apart. The memory is the driver's; valid during the flush
// (and, with two buffers, as band_buffer says).
struct band_view {
  std::int32_t y0;
  std::int32_t lines;
  std::int32_t width;
  std::int32_t stride;
  pixel_format format;
  const void* pixels;
};

}  // namespace scanshade::core
