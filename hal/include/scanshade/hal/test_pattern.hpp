// A bring-up picture for a new panel: eight colour bars (wrong colour order
// or inversion shows at once), a one-pixel white frame (wrong offsets show
// as a missing or wrapped edge) and a square that moves with the frame
// number (a static scene with a small moving part, for dirty mode).
#pragma once

#include <cstdint>

#include "scanshade/hal/dbi_bus.hpp"

namespace scanshade::hal {

inline std::uint16_t test_pattern_pixel(int x, int y, int width, int height, std::uint64_t frame) {
  constexpr std::uint16_t bars[8] = {0xFFFF, 0xFFE0, 0x07FF, 0x07E0, 0xF81F, 0xF800, 0x001F, 0x0000};
  if (x == 0 || y == 0 || x == width - 1 || y == height - 1) return 0xFFFF;
  const int side = (width < height ? width : height) / 6 + 1;
  const int span_x = width - side, span_y = height - side;
  // The pose comes from the frame number alone: a bounce of period 2*span.
  auto bounce = [](std::uint64_t f, int span) {
    if (span <= 0) return 0;
    const auto p = static_cast<int>(f % static_cast<std::uint64_t>(2 * span));
    return p < span ? p : 2 * span - p;
  };
  const int sx = bounce(frame * 3, span_x), sy = bounce(frame * 2, span_y);
  if (x >= sx && x < sx + side && y >= sy && y < sy + side)
    return static_cast<std::uint16_t>(0x8410 ^ ((x - sx) * 31 / side) ^ (((y - sy) * 63 / side) << 5));
  if (y > height * 3 / 4)  // grey ramp: shows the 5/6-bit steps
    return static_cast<std::uint16_t>(((x * 31 / width) << 11) | ((x * 63 / width) << 5) | (x * 31 / width));
  return bars[x * 8 / width];
}

// Fills `lines` rows starting at y0 into `out` (width pixels per row).
inline void test_pattern_band(std::uint16_t* out, int y0, int lines, int width, int height,
                              std::uint64_t frame) {
  for (int r = 0; r < lines; ++r)
    for (int x = 0; x < width; ++x)
      out[static_cast<std::ptrdiff_t>(r) * width + x] = test_pattern_pixel(x, y0 + r, width, height, frame);
}

}  // namespace scanshade::hal
