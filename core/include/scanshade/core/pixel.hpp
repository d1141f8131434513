// Pixel targets: the last step of the per-pixel path. 8-bit intensities are
// packed into the band buffer as RGB565 (optionally with a 4x4 ordered
// dither) or RGB888. Buffers are views the caller owns.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>

#include "scanshade/core/features.hpp"

namespace scanshade::core {

// A band of rows [y0, y0 + lines) of the frame, as caller-owned memory.
struct band_target {
  void* color;           // uint16_t per pixel (rgb565, host order) or 3 bytes (rgb888)
  std::uint16_t* depth;  // one per pixel, same layout (unread by a set without the depth test)
  int width;             // pixels per row actually drawn
  int stride;            // pixels between rows
  int y0;
  int lines;
};

// n 16-bit values v from p (pixels or depth values; p 2-byte aligned). A
// target without SIMD registers (a Cortex-M0+, span lanes 1) stores two a
// word from the first word boundary, eight a loop step (a word in the time
// of a halfword); one with them keeps the plain loop, which the compiler
// vectorises.
inline void fill_u16(std::uint16_t* p, std::int32_t n, std::uint16_t v) {
  if constexpr (SCANSHADE_SPAN_LANES > 1) {
    for (std::int32_t i = 0; i < n; ++i) p[i] = v;
    return;
  }
  typedef std::uint32_t word __attribute__((may_alias, aligned(4)));
  if (n > 0 && (reinterpret_cast<std::uintptr_t>(p) & 2u) != 0) {
    *p++ = v;
    --n;
  }
  const std::uint32_t w = v | (std::uint32_t{v} << 16);
  word* q = reinterpret_cast<word*>(p);
  for (; n >= 8; n -= 8, q += 4) {
    q[0] = w;
    q[1] = w;
    q[2] = w;
    q[3] = w;
  }
  for (; n >= 2; n -= 2) *q++ = w;
  if (n > 0) *reinterpret_cast<std::uint16_t*>(q) = v;
}

// Row `row` of the band's depth values; null for a set without the depth
// test, whose band memory may hold none (frame_work).
template <features F>
constexpr std::uint16_t* depth_row(const band_target& t, std::ptrdiff_t row) {
  if constexpr (F.depth_test) return t.depth + row * t.stride;
  else return nullptr;
}

namespace detail {
// Nearest 5- or 6-bit code for an 8-bit value, as the PNG expansion
// (v << 3 | v >> 2, v << 2 | v >> 4) reads it back.
template <int Bits>
struct quantise_table {
  std::uint8_t v[256]{};
  constexpr quantise_table() {
    constexpr int levels = (1 << Bits) - 1;
    for (int i = 0; i < 256; ++i) {
      int best = 0, best_err = 1 << 20;
      for (int c = 0; c <= levels; ++c) {
        const int e8 = Bits == 5 ? ((c << 3) | (c >> 2)) : ((c << 2) | (c >> 4));
        const int err = e8 > i ? e8 - i : i - e8;
        if (err < best_err) { best_err = err; best = c; }
      }
      v[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(best);
    }
  }
};
inline constexpr quantise_table<5> quantise5{};
inline constexpr quantise_table<6> quantise6{};

// The same codes already shifted into place: packing is three loads and two
// ors. One array, r's codes, then g's from rgb565_g_codes, then b's from
// rgb565_b_codes.
inline constexpr std::size_t rgb565_g_codes = 256, rgb565_b_codes = 512;
struct rgb565_tables {
  std::uint16_t v[768]{};
  constexpr rgb565_tables() {
    for (std::size_t i = 0; i < 256; ++i) {
      v[i] = static_cast<std::uint16_t>(quantise5.v[i] << 11);
      v[rgb565_g_codes + i] = static_cast<std::uint16_t>(quantise6.v[i] << 5);
      v[rgb565_b_codes + i] = quantise5.v[i];
    }
  }
};
inline constexpr rgb565_tables rgb565_codes{};

// 4x4 Bayer matrix: pixel (x, y) is moved by (m - 7.5) / 16 of one code step
// before the nearest code is taken, so flat areas average to the exact value.
inline constexpr std::int8_t bayer4[16] = {0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5};
}  // namespace detail

// r, g, b in 0..255 (callers clamp or prove the range). Always inlined: three
// loads and two ors, which -Os otherwise calls once per pixel (a Cortex-M0+
// Gouraud frame spent more on the call than on the packing).
[[gnu::always_inline]] constexpr std::uint16_t pack_rgb565(int r, int g, int b) {
  return static_cast<std::uint16_t>(detail::rgb565_codes.v[static_cast<std::uint8_t>(r)] |
                                    detail::rgb565_codes.v[detail::rgb565_g_codes + static_cast<std::uint8_t>(g)] |
                                    detail::rgb565_codes.v[detail::rgb565_b_codes + static_cast<std::uint8_t>(b)]);
}

constexpr int clamp_u8(int v) { return v < 0 ? 0 : (v > 255 ? 255 : v); }

// Ordered dither: each channel moved by a fraction of its own code step
// (8 LSB for 5 bits, 4 for 6 bits) before taking the nearest code.
[[gnu::always_inline]] constexpr std::uint16_t pack_rgb565_dithered(int r, int g, int b, int x, int y) {
  const int m = detail::bayer4[static_cast<std::size_t>(((y & 3) << 2) | (x & 3))];
  const int d5 = ((2 * m - 15) * 8) / 32;  // -3..3 of 8 LSB steps
  const int d6 = ((2 * m - 15) * 4) / 32;  // -1..1 of 4 LSB steps
  return pack_rgb565(clamp_u8(r + d5), clamp_u8(g + d6), clamp_u8(b + d5));
}

// Expansion of a packed pixel back to 8 bits per channel, as PNG files show it.
constexpr void unpack_rgb565(std::uint16_t v, std::uint8_t out[3]) {
  const int r = v >> 11, g = (v >> 5) & 63, b = v & 31;
  out[0] = static_cast<std::uint8_t>((r << 3) | (r >> 2));
  out[1] = static_cast<std::uint8_t>((g << 2) | (g >> 4));
  out[2] = static_cast<std::uint8_t>((b << 3) | (b >> 2));
}

// A packed value in the target's byte order.
template <features F>
constexpr std::uint16_t target_order(std::uint16_t v) {
  if constexpr (F.format == pixel_format::rgb565_be && std::endian::native == std::endian::little) {
    return __builtin_bswap16(v);
  } else {
    return v;
  }
}

template <features F>
inline void store_pixel(const band_target& t, int x, int row, int r, int g, int b, bool dither) {
  if constexpr (is_rgb565(F.format)) {
    auto* p = static_cast<std::uint16_t*>(t.color) + row * t.stride + x;
    if constexpr (F.dither) {
      if (dither) { *p = target_order<F>(pack_rgb565_dithered(r, g, b, x, t.y0 + row)); return; }
    }
    *p = target_order<F>(pack_rgb565(r, g, b));
  } else {
    auto* p = static_cast<std::uint8_t*>(t.color) + 3 * (row * t.stride + x);
    p[0] = static_cast<std::uint8_t>(r);
    p[1] = static_cast<std::uint8_t>(g);
    p[2] = static_cast<std::uint8_t>(b);
  }
}

}  // namespace scanshade::core
