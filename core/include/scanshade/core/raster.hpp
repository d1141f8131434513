// The raster stage: walkers that step a polygon's set-up (setup.hpp) down a
// band's rows, and span kernels that fill each row's span. draw_polygon, at
// the end, is the one place that says which loop draws a polygon: the kernel
// chosen at set-up. Per band, a walker only advances the stored edges to the
// band's first row (O(1) per edge) and steps; nothing is set up again.
#pragma once

#include <bit>
#include <cstdint>

#include "scanshade/core/features.hpp"
#include "scanshade/core/frame.hpp"
#include "scanshade/core/illumination.hpp"
#include "scanshade/core/pixel.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/core/setup.hpp"
#include "scanshade/core/span_phong_lanes.hpp"
#include "scanshade/core/span_lanes.hpp"
#include "scanshade/core/vertex.hpp"
#include "scanshade/core/wide.hpp"

// The kernels (walkers and span loops) are inline; a translation unit may
// define SCANSHADE_KERNEL first to keep them out of line, so that its symbols
// name the kernels a feature set compiles (tests/feature_sets).
#ifndef SCANSHADE_KERNEL
#define SCANSHADE_KERNEL inline
#endif

namespace scanshade::core {

// a pixel column is below max_image_px: 16 bits (mul_i64_u16 takes it)
static_assert(max_image_px <= (1 << 16), "a column fits 16 bits");

struct raster_context {
  const scene* sc;
  band_target target;
  frame_stats* stats;
  // The 8-lane loops' count of pixels written, kept over a whole band when
  // given (render_band adds it to stats once), else summed by each kernel
  lanes::counter* band_lanes = nullptr;
  // Exact Phong's light terms under directional lights and a viewer at
  // infinity, kept over the band (illumination.hpp); null: each pixel takes illuminate
  directional_cache* directional = nullptr;
};

namespace detail {

// The Gouraud inner loop for RGB565, no clamping (z, r, g, b carry their
// rounding offsets): when a span has
// two or more pixels its values stay inside 0..255 (they are convex
// combinations of in-range values, off by at most the step rounding, 0.5 of
// 2^-16 LSB per pixel, far below the half LSB of headroom the rounding
// offset leaves); a single-pixel span is clamped by the caller.
template <features F>
SCANSHADE_KERNEL std::uint64_t gouraud_span_565(const band_target& t, int row, int xa, int xb, std::int64_t z,
                                                std::int32_t r, std::int32_t g, std::int32_t b, const span_steps& st) {
  constexpr int sb = F.span_bits;
  auto* px = static_cast<std::uint16_t*>(t.color) + row * t.stride;
  std::uint16_t* zrow = depth_row<F>(t, row);
  std::uint64_t written = 0;
  for (int x = xa; x <= xb; ++x) {
    if constexpr (F.depth_test) {
      const auto z16 = static_cast<std::uint16_t>(z >> depth_span_bits);
      if (z16 < zrow[x]) {
        zrow[x] = z16;
        px[x] = target_order<F>(pack_rgb565(r >> sb, g >> sb, b >> sb));
        ++written;
      }
    } else {
      px[x] = target_order<F>(pack_rgb565(r >> sb, g >> sb, b >> sb));
      ++written;
    }
    z += st.dz; r += st.dc[0]; g += st.dc[1]; b += st.dc[2];
  }
  return written;
}

// The depth test of the general span loops: z Q15, in 64 bits (Q15 of
// 0..65535 nearly fills 31 bits, and the step after the last pixel, or a
// value just past far, must not overflow).
// Clamp false: the caller knows z stays inside 0..65535 (no clamp needed).
template <features F, bool Clamp = true>
SCANSHADE_HOT inline bool depth_pass(std::uint16_t* zrow, int x, std::int64_t z) {
  if constexpr (F.depth_test) {
    const std::int64_t zr = (z + (1 << (depth_span_bits - 1))) >> depth_span_bits;
    const auto z16 = static_cast<int>(Clamp ? clamp_i64(zr, 0, 65535) : zr);
    if (z16 >= zrow[x]) return false;  // nearer wins; ties keep what was drawn first
    zrow[x] = static_cast<std::uint16_t>(z16);
  }
  return true;
}

// The general span loops, one per shading mode: flat (one colour), Gouraud
// (intensities, clamped unless the span stays in range) and Phong (normals,
// and positions when K = 7, lit per pixel). Each returns the pixels written.
template <features F>
SCANSHADE_KERNEL std::uint64_t flat_span(const band_target& t, const polygon_record& pr, bool dither, int row, int xa,
                                         int xb, std::int64_t z, std::int64_t dz) {
  std::uint16_t* zrow = depth_row<F>(t, row);
  std::uint64_t written = 0;
  const int r = clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[0], intensity_bits)));
  const int g = clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[1], intensity_bits)));
  const int b = clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[2], intensity_bits)));
  for (int x = xa; x <= xb; ++x, z += dz) {
    if (!depth_pass<F>(zrow, x, z)) continue;
    store_pixel<F>(t, x, row, r, g, b, dither);
    ++written;
  }
  return written;
}

// A run of Gouraud pixels with no depth test, from cp up to end: a function
// of its own taking its values as arguments, so that on a Cortex-M0+ they
// stay in registers (in the row loop's closure they were reloaded and
// spilled at every pixel).
template <features F>
[[gnu::noinline]] inline void gouraud_run_565(std::uint16_t* cp, std::uint16_t* const end, std::uint32_t r, std::uint32_t g,
                                          std::uint32_t b, const std::int32_t* d) {
  constexpr int sb = F.span_bits;
  // (the steps by one pointer: two arguments on the stack a span, not four)
  const auto dr = static_cast<std::uint32_t>(d[0]), dg = static_cast<std::uint32_t>(d[1]), db = static_cast<std::uint32_t>(d[2]);
  // the three tables are one array (r, then g, then b): with g and b moved up
  // by their table's start, each channel's value is its index (the lean
  // kernels' values are inside 0..255 at every pixel of a span)
  const std::uint16_t* const codes = detail::rgb565_codes.v;
  g += std::uint32_t{detail::rgb565_g_codes} << sb;
  b += std::uint32_t{detail::rgb565_b_codes} << sb;
  do {
    *cp++ = target_order<F>(static_cast<std::uint16_t>(codes[r >> sb] | codes[g >> sb] | codes[b >> sb]));
    r += dr;
    g += dg;
    b += db;
  } while (cp != end);
}

template <features F>
SCANSHADE_KERNEL std::uint64_t gouraud_span(const band_target& t, bool dither, int row, int xa, int xb, std::int64_t z,
                                            std::int64_t dz, const std::int64_t* a_first, const span_steps& steps) {
  std::uint16_t* zrow = depth_row<F>(t, row);
  std::uint64_t written = 0;
  constexpr int sb = F.span_bits;
  constexpr int down = edge_extra_bits + intensity_bits - sb;
  std::int32_t c[3];
  const std::int32_t* dc = steps.dc;
  for (int k = 0; k < 3; ++k) c[k] = static_cast<std::int32_t>(shift_right_round(a_first[1 + k], down));
  constexpr std::int32_t half = std::int32_t{1} << (sb - 1);
  // Fast path: when both ends of the span are inside 0..255 (and depth in
  // range), every value between is too, so the loop needs no clamping.
  const std::int64_t last = xb - xa;
  bool in_range = is_rgb565(F.format) && !(F.dither && dither);
  for (int k = 0; k < 3 && in_range; ++k) {
    const std::int64_t e = std::int64_t{c[k]} + last * dc[k];
    constexpr std::int64_t hi = (std::int64_t{256} << sb) - half - 1;
    in_range = c[k] >= -half && c[k] <= hi && e >= -half && e <= hi;
  }
  if constexpr (F.depth_test) {
    const std::int64_t ze = std::int64_t{z} + last * dz;
    constexpr std::int64_t zhi = (std::int64_t{65535} << depth_span_bits) + (1 << (depth_span_bits - 1)) - 1;
    in_range = in_range && z >= 0 && ze >= 0 && z <= zhi && ze <= zhi;
  }
  if constexpr (is_rgb565(F.format)) {
    if (in_range)
      return gouraud_span_565<F>(t, row, xa, xb, z + (1 << (depth_span_bits - 1)), c[0] + half, c[1] + half,
                                 c[2] + half, steps);
  }
  for (int x = xa; x <= xb; ++x, z += dz, c[0] += dc[0], c[1] += dc[1], c[2] += dc[2]) {  // clamping path
    if (!depth_pass<F>(zrow, x, z)) continue;
    store_pixel<F>(t, x, row, clamp_u8((c[0] + half) >> sb), clamp_u8((c[1] + half) >> sb),
                   clamp_u8((c[2] + half) >> sb), dither);
    ++written;
  }
  return written;
}

// The unit normal of a Phong pixel (flipped for a back face, sign -1) from
// the interpolated one n (Q46): renormalised by a 1/sqrt by table and Newton,
// no division
template <features F>
SCANSHADE_HOT inline vec3_q30 phong_unit_normal(const std::int64_t* n, int sign) {
  const vec3_q30 m{static_cast<std::int32_t>(shift_right_round(n[0], edge_extra_bits)),
                   static_cast<std::int32_t>(shift_right_round(n[1], edge_extra_bits)),
                   static_cast<std::int32_t>(shift_right_round(n[2], edge_extra_bits))};
  const std::int64_t l2 = dot_q60(m, m);
  const std::int64_t inv = rsqrt_fixed<60, 30, F.renormalise_newton>(static_cast<std::uint64_t>(l2));
  return {static_cast<std::int32_t>(sign * shift_right_round(mul_i64_i32(inv, m.x), 30)),
          static_cast<std::int32_t>(sign * shift_right_round(mul_i64_i32(inv, m.y), 30)),
          static_cast<std::int32_t>(sign * shift_right_round(mul_i64_i32(inv, m.z), 30))};
}
// (one plane rounded as phong_unit_normal rounds it: the queue's lanes, round_narrow)
constexpr std::int32_t phong_q30(std::int64_t n) { return static_cast<std::int32_t>(shift_right_round(n, edge_extra_bits)); }

// An intensity sum (Q16) rounded to 0..255: the sum saturates at 255 and its
// terms are non-negative for a scene's non-negative intensities, so one test
// finds the common case; a negative value clamps to 0 whether its rounding
// tie goes up or away from zero
inline void phong_rgb(const rgb_q16& c, int& r, int& g, int& b) {
  constexpr std::int32_t half = std::int32_t{1} << (intensity_bits - 1);
  r = (c.c[0] + half) >> intensity_bits;
  g = (c.c[1] + half) >> intensity_bits;
  b = (c.c[2] + half) >> intensity_bits;
  if (((r | g | b) & ~0xff) != 0) {
    r = clamp_u8(r);
    g = clamp_u8(g);
    b = clamp_u8(b);
  }
}

#if defined(__AVX2__)
// Shades the n queued pixels (span_phong_lanes.hpp: phong_queue) in N
// blocks of eight lanes side by side, or one at a time where the lanes
// decline a block; flush_phong_queue empties the queue.
template <features F, int N>
inline void flush_phong_blocks(lanes::phong_queue& q, int n) {
  for (int i = n; i < N * lanes::width; ++i)  // (the unused lanes repeat the first pixel: in range as it is)
    for (int k = 0; k < 3; ++k) q.n[k][i] = q.n[k][0];
  lanes::i32x8 m[N][3], acc[N][3];
  for (int j = 0; j < N; ++j)
    for (int k = 0; k < 3; ++k) m[j][k] = lanes::round_narrow<edge_extra_bits>(q.n[k] + j * lanes::width);  // phong_q30
  if (lanes::shade_normals<F, N>(acc, m, q.sign, *q.d)) {
    constexpr bool swap = F.format == pixel_format::rgb565_be && std::endian::native == std::endian::little;
    for (int j = 0; j < N; ++j) {
      const lanes::u16x8 px = lanes::pack_block<swap>(acc[j]);
      for (int i = 0; i < lanes::width && j * lanes::width + i < n; ++i) *q.at[j * lanes::width + i] = px[i];
    }
    return;
  }
  for (int i = 0; i < n; ++i) {
    const std::int64_t ni[3] = {q.n[0][i], q.n[1][i], q.n[2][i]};
    const rgb_q16 c = illuminate_directional<F>(*q.d, phong_unit_normal<F>(ni, q.sign));
    int r, g, b;
    phong_rgb(c, r, g, b);
    *q.at[i] = target_order<F>(pack_rgb565(r, g, b));
  }
}
template <features F>
inline void flush_phong_queue(lanes::phong_queue& q) {
  const int n = q.count;
  q.count = 0;
  if (n > 3 * lanes::width) flush_phong_blocks<F, 4>(q, n);
  else if (n > 2 * lanes::width) flush_phong_blocks<F, 3>(q, n);
  else if (n > lanes::width) flush_phong_blocks<F, 2>(q, n);
  else if (n > 0) flush_phong_blocks<F, 1>(q, n);
}
#endif
template <features F>
inline void flush_phong_queue(lanes::no_phong_queue&) {}

#if defined(__AVX2__)
// A polygon's queue made ready for its spans: its material's terms and its
// side (d stays null where the terms are not directional ones: its spans
// take the scalar loop)
template <features F>
inline void open_phong_queue(const raster_context& ctx, const polygon_record& pr, lanes::phong_queue& q) {
  const scene& sc = *ctx.sc;
  const light* lights = pr.object >= sc.object_count ? sc.polygon_lights : sc.lights;
  q.d = ctx.directional != nullptr ? cached_directional<F>(*ctx.directional, lights, sc.light_count, sc.materials[pr.material])
                                   : nullptr;
  q.sign = pr.back_face ? -1 : 1;
}

// The pixels xa..xb of a Phong span queued, those that pass the depth test
// (n the normal's planes at xa, Q46, dn their step): shaded 32 at a time
// by flush_phong_queue, the same integers as phong_span's scalar loop.
template <features F>
SCANSHADE_HOT inline std::uint64_t queue_phong_span(const band_target& t, lanes::phong_queue& q, int row, int xa, int xb, std::int64_t z,
                                                    std::int64_t dz, const std::int64_t* n_first, const std::int64_t* dn) {
  std::uint16_t* zrow = depth_row<F>(t, row);
  auto* crow = static_cast<std::uint16_t*>(t.color) + static_cast<std::ptrdiff_t>(row) * t.stride;
  std::int64_t n[3] = {n_first[0], n_first[1], n_first[2]};
  std::uint64_t written = 0;
  int x = xa;
  auto queue_span = [&]<bool Clamp>() SCANSHADE_HOT_LAMBDA {
    for (; x <= xb; ++x, z += dz, n[0] += dn[0], n[1] += dn[1], n[2] += dn[2]) {
      if (!depth_pass<F, Clamp>(zrow, x, z)) continue;
      const int i = q.count;
      q.n[0][i] = n[0];
      q.n[1][i] = n[1];
      q.n[2][i] = n[2];
      q.at[i] = crow + x;
      if (++q.count == lanes::phong_queue::capacity) flush_phong_queue<F>(q);
      ++written;
    }
  };
  // depth inside 0..65535 at both ends: inside on the whole span (linear)
  constexpr std::int64_t zhi = (std::int64_t{65535} << depth_span_bits) + (1 << (depth_span_bits - 1)) - 1;
  const std::int64_t ze = z + (xb - xa) * dz;
  if (z >= 0 && ze >= 0 && z <= zhi && ze <= zhi) queue_span.template operator()<false>();
  else queue_span.template operator()<true>();
  return written;
}
#endif
template <features F>
inline void open_phong_queue(const raster_context&, const polygon_record&, lanes::no_phong_queue&) {}

template <features F, int K>
SCANSHADE_KERNEL std::uint64_t phong_span(const raster_context& ctx, const polygon_record& pr, int row, int xa, int xb,
                                          std::int64_t z, std::int64_t dz, const std::int64_t* a_first,
                                          const std::int64_t* da1, [[maybe_unused]] lanes::phong_queue_of<F>* queue) {
#if defined(__AVX2__)
  if constexpr (lanes::phong_blocks<F, K>) {
    // the pixels queued, shaded 32 at a time (flush_phong_queue: the same integers)
    if (queue != nullptr && queue->d != nullptr) return queue_phong_span<F>(ctx.target, *queue, row, xa, xb, z, dz, a_first + 1, da1);
  }
#endif
  const band_target& t = ctx.target;
  std::uint16_t* zrow = depth_row<F>(t, row);
  const bool dither = ctx.sc->out.dither;
  std::uint64_t written = 0;
  const scene& sc = *ctx.sc;
  const material& mat = sc.materials[pr.material];
  std::int64_t n[3] = {a_first[1], a_first[2], a_first[3]};
  std::int64_t p[3] = {0, 0, 0};
  constexpr bool pos = K == 7;  // attributes_for: positions are attributes 4..6
  if (pos) for (int k = 0; k < 3; ++k) p[k] = a_first[4 + k];
  const int sign = pr.back_face ? -1 : 1;
  const bool poly = pr.object >= sc.object_count;
  const light* lights = poly ? sc.polygon_lights : sc.lights;
  // directional lights, viewer at infinity: the material's terms, prepared once while the band is drawn
  constexpr bool directional = !pos && directional_only<F>;
  const directional_terms* dt = nullptr;
  if constexpr (directional) {
    if (ctx.directional != nullptr) dt = cached_directional<F>(*ctx.directional, lights, sc.light_count, mat);
  }
  int x = xa;
  for (; x <= xb; ++x, z += dz) {
    if (depth_pass<F>(zrow, x, z)) {
      const vec3_q30 u = phong_unit_normal<F>(n, sign);
      rgb_q16 c{};
      if (dt != nullptr) {
        if constexpr (directional) c = illuminate_directional<F>(*dt, u);
      } else {
        std::int64_t pq[3];
        for (int k = 0; k < 3; ++k) pq[k] = shift_right_round(p[k], edge_extra_bits);
        c = illuminate<F>(sc, lights, sc.light_count, mat, u, pq);
      }
      // (phong_rgb's rounding, with a store in each branch: on a Cortex-M0+ 0.35 M
      // fewer instructions a generic Phong frame than one store after it)
      constexpr std::int32_t half = std::int32_t{1} << (intensity_bits - 1);
      const int r = (c.c[0] + half) >> intensity_bits, g = (c.c[1] + half) >> intensity_bits,
                b = (c.c[2] + half) >> intensity_bits;
      if (((r | g | b) & ~0xff) == 0) store_pixel<F>(t, x, row, r, g, b, dither);
      else store_pixel<F>(t, x, row, clamp_u8(r), clamp_u8(g), clamp_u8(b), dither);
      ++written;
    }
    n[0] += da1[0]; n[1] += da1[1]; n[2] += da1[2];
    if (pos) { p[0] += da1[3]; p[1] += da1[4]; p[2] += da1[5]; }
  }
  return written;
}

// The general span of a polygon with K attributes: flat (K = 1: a flat
// polygon, attributes_for), intensities (K = 4, rgb) or normals (K = 4 or
// 7); each loop only where F has its mode. a_first: the attributes at the
// first pixel; da1: the gradients of attributes 1.. (Phong's normals and
// positions).
template <features F, int K>
inline void shade_span(const raster_context& ctx, const polygon_record& pr, const attribute_set& s, int row,
                       std::int64_t x0, std::int64_t x1, const std::int64_t* a_first, const std::int64_t* da1,
                       const span_steps& steps, lanes::phong_queue_of<F>* queue = nullptr) {
  const band_target& t = ctx.target;
  const bool dither = ctx.sc->out.dither;
  const auto xa = static_cast<int>(x0), xb = static_cast<int>(x1);
  const std::int64_t z = shift_right_round(a_first[0], edge_extra_bits + 16 - depth_span_bits);
  const std::int64_t dz = steps.dz;
  std::uint64_t written = 0;
  if constexpr (K == 1) {
    if constexpr (F.flat) written = flat_span<F>(t, pr, dither, row, xa, xb, z, dz);
  } else if (s.rgb) {
    if constexpr (F.gouraud) written = gouraud_span<F>(t, dither, row, xa, xb, z, dz, a_first, steps);
  } else {
    if constexpr (F.phong) written = phong_span<F, K>(ctx, pr, row, xa, xb, z, dz, a_first, da1, queue);
  }
  ctx.stats->pixels_shaded += written;
}

}  // namespace detail

namespace detail {

// A plane's value at a row's first pixel, in a span format with `down` fewer
// bits, rounded, plus the span loop's own rounding offset.
template <int Down>
constexpr std::int32_t span_value(std::int64_t v, std::int32_t offset) {
  return static_cast<std::int32_t>(((v + (std::int64_t{1} << (Down - 1))) >> Down) + offset);
}

// The band's rows of a polygon's rows [top, bottom]; false when none.
constexpr bool band_rows(const band_target& t, std::int32_t top, std::int32_t bottom, std::int64_t& row0, std::int64_t& row1) {
  row0 = top < t.y0 ? t.y0 : top;
  row1 = bottom > t.y0 + t.lines - 1 ? t.y0 + t.lines - 1 : bottom;
  return row0 <= row1;
}

// A triangle's edges at the band's first row: the long edge a-c, and a-b
// above the middle vertex or b-c from it down (no division when the previous
// band left them there).
template <class TS>
SCANSHADE_HOT inline void triangle_edges_at(const TS& ts, std::int64_t row0, edge_cover& lng,
                                                     edge_cover& sht) {
  copy_cover(lng, ts.lng);
  cover_jump(lng, row0 - ts.lng_row);
  if (row0 <= ts.row_b) {
    copy_cover(sht, ts.upper);
    cover_jump(sht, row0 - ts.upper_row);
  } else {
    copy_cover(sht, ts.lower);
    cover_jump(sht, row0 - ts.lower_row);
  }
}

// b-c at its first row, row_b + 1.
template <class TS>
SCANSHADE_HOT inline void triangle_lower(const TS& ts, edge_cover& e) {
  copy_cover(e, ts.lower);
  cover_jump(e, ts.row_b + 1 - ts.lower_row);
}

// Leaves the edges, stepped past the band's last row row1, for the next band
// (which then takes no division to reach its first row: triangle_edges_at
// jumps each edge from the row it was left at, exactly, wherever that is).
// After the triangle's last row nothing reads them again (the next frame sets
// it up anew), so a build for speed skips them there (a build for size keeps
// the 20-odd bytes: on a Cortex-M0+ the test saves 0.2% of a frame).
template <class TS>
SCANSHADE_HOT inline void triangle_edges_leave(TS& ts, std::int64_t row1, const edge_cover& lng,
                                                        const edge_cover& sht) {
  if constexpr (!build_for_size) {
    if (row1 >= ts.row_bottom) return;
  }
  const auto next = static_cast<std::int32_t>(row1 + 1);
  copy_cover(ts.lng, lng);
  ts.lng_row = next;
  if (row1 <= ts.row_b) { copy_cover(ts.upper, sht); ts.upper_row = next; }
  else { copy_cover(ts.lower, sht); ts.lower_row = next; }
}

// A value of the 8-lane loops, or an empty one in a set without lanes (no
// bytes of stack: on a Cortex-M0+ the 32-byte vectors took 600).
struct no_lane_value {};
template <bool Lanes, class T>
using lane_only = std::conditional_t<Lanes, T, no_lane_value>;

constexpr std::uint16_t flat_pixel_of(const polygon_record& pr) {
  return pack_rgb565(clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[0], intensity_bits))),
                     clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[1], intensity_bits))),
                     clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[2], intensity_bits))));
}

}  // namespace detail

// A triangle on the RGB565 + depth kernels: Gouraud (planes z, r, g, b) or
// flat (the depth plane and one packed pixel), every value a named scalar so
// that it stays in registers.
template <features F, bool Gouraud>
SCANSHADE_KERNEL std::uint64_t draw_triangle_565(const raster_context& ctx, const polygon_record& pr,
                                                 triangle_setup_of<F>& ts) {
  const band_target& t = ctx.target;
  std::int64_t row0 = 0, row1 = 0;
  if (!detail::band_rows(t, ts.row_top, ts.row_bottom, row0, row1)) return 0;
  struct plane {
    std::int64_t c, gx, gy;
  };
  const plane pz{ts.c_of(0), ts.gx_of(0), ts.gy_of(0)};  // (0 without the depth test)
  plane pr_{}, pg{}, pb{};
  if constexpr (Gouraud) {
    pr_ = {ts.c_of(1), ts.gx_of(1), ts.gy_of(1)};
    pg = {ts.c_of(2), ts.gx_of(2), ts.gy_of(2)};
    pb = {ts.c_of(3), ts.gx_of(3), ts.gy_of(3)};
  }

  constexpr int zdown = edge_extra_bits + 16 - depth_span_bits;
  constexpr int cdown = edge_extra_bits + intensity_bits - F.span_bits;
  constexpr std::int32_t zhalf = std::int32_t{1} << (depth_span_bits - 1);
  constexpr std::int32_t chalf = std::int32_t{1} << (F.span_bits - 1);
  constexpr int sb = F.span_bits;
  // a plane value's rounding half and the span loop's offset, in the plane's units: the
  // span value is ((v + bias) >> down) modulo 2^32 (detail::span_value)
  [[maybe_unused]] constexpr std::uint64_t zbias = (std::uint64_t{1} << (zdown - 1)) + (std::uint64_t{zhalf} << zdown);
  [[maybe_unused]] constexpr std::uint64_t cbias = (std::uint64_t{1} << (cdown - 1)) + (std::uint64_t{chalf} << cdown);
  const std::int32_t dz = ts.steps.dz;
  const std::int32_t dr = ts.steps.dc[0], dg = ts.steps.dc[1], db = ts.steps.dc[2];
  // 8 lanes: the planes at the left crossing, stepped down the left edge
  // exactly. The crossing moves by sq or sq + 1 pixels a row, so the planes
  // there move by gy + gx sq, plus gx on a carry: the same integers as
  // c + gy row + gx x0 (modulo 2^64, and the values used are in range).
  // A row whose crossing is left of pixel 0 starts at pixel 0, gx (0 - q)
  // further (rare: the loop keeps only the value at the crossing).
  // (each of their values empty in a build without lanes: detail::lane_only)
  constexpr bool lanes_on = F.span_lanes > 1;
  using u64x4 = detail::lane_only<lanes_on, lanes::u64x4>;
  [[maybe_unused]] detail::lane_only<lanes_on, lanes::steps> ls;
  [[maybe_unused]] detail::lane_only<lanes_on, lanes::counter> own_count;
  [[maybe_unused]] detail::lane_only<lanes_on, lanes::counter*> lane_count{};
  [[maybe_unused]] u64x4 lv_gy{}, lv_gx{}, lv_left{}, lv_c{};
  [[maybe_unused]] u64x4 lv_step[2] = {};  // without and with the carry: indexed, so kept in memory, not in registers
  auto u = [](std::int64_t q) { return static_cast<std::uint64_t>(q); };
  if constexpr (lanes_on) {
    lane_count = ctx.band_lanes != nullptr ? ctx.band_lanes : &own_count;
    lanes::set_steps(ls, dz, dr, dg, db);
    // Each plane walked with its bias, moved up by 32 - down bits (modulo
    // 2^64: the bits dropped are above those a span reads), so that a span's
    // first value is the lane's upper word: no add and no shift by a lane's
    // own count per span (without AVX2 a shift per lane, in scalar code). At
    // covered pixel centres v is at least -2^-8 of a unit (the plane bounds),
    // so v + bias is not negative and the logical shift this stands for
    // equals the arithmetic one.
    static_assert(zdown <= 32 && cdown <= 32);
    constexpr lanes::u64x4 up = {32 - zdown, 32 - cdown, 32 - cdown, 32 - cdown};
    lv_gy = lanes::u64x4{u(pz.gy), u(pr_.gy), u(pg.gy), u(pb.gy)} << up;
    lv_gx = lanes::u64x4{u(pz.gx), u(pr_.gx), u(pg.gx), u(pb.gx)} << up;
    lv_c = (lanes::u64x4{u(pz.c), u(pr_.c), u(pg.c), u(pb.c)} + lanes::u64x4{zbias, cbias, cbias, cbias}) << up;
  }
  auto left_from = [&](const edge_cover& e, std::int64_t row) SCANSHADE_HOT_LAMBDA {
    if constexpr (F.span_lanes > 1) {
      lv_left = lv_c + lv_gy * u(row) + lv_gx * u(e.q);
      lv_step[0] = lv_gy + lv_gx * u(e.sq);
      lv_step[1] = lv_step[0] + lv_gx;
    }
  };
  [[maybe_unused]] constexpr bool swap = F.format == pixel_format::rgb565_be && std::endian::native == std::endian::little;
  std::uint16_t flat_pixel = 0;
  if constexpr (!Gouraud) flat_pixel = target_order<F>(detail::flat_pixel_of(pr));

  // The long edge a-c and the short chain's current edge (a-b above the
  // middle vertex, b-c from it down), each a value of its own so that they
  // stay in registers. Rows above b and rows from b down are two loops, and
  // which side the long edge is on is a template parameter: the row loop
  // chooses nothing at run time.
  const std::int32_t width = t.width;
  const std::ptrdiff_t stride = t.stride;
  const edge_word x_max = width - 1;
  const std::int64_t row_b = ts.row_b;
  edge_cover lng, sht;  // (set by triangle_edges_at: no memset)
  detail::triangle_edges_at(ts, row0, lng, sht);

  // (mul_i64_i32, wide.hpp: a row or a column is a 32-bit value, so a CPU
  // without a long multiply does the narrower product, about half of
  // __aeabi_lmul's work; the same integers)
  const auto row0_32 = static_cast<std::int32_t>(row0);
  [[maybe_unused]] std::int64_t vz = pz.c + mul_i64_i32(pz.gy, row0_32);  // (the scalar flat loop's depth)
  // (a band's pixels at most: 32 bits, one word a row on a 32-bit target)
  std::uint32_t cov = 0, written = 0;
  auto* color = static_cast<std::uint16_t*>(t.color) + (row0 - t.y0) * stride;
  std::uint16_t* depth = depth_row<F>(t, static_cast<std::ptrdiff_t>(row0 - t.y0));  // a row of the band
  auto one_row = [&](edge_cover& le, edge_cover& re) SCANSHADE_HOT_LAMBDA {
    // (pixel columns: the edges' own word, 32 bits on a 32-bit target)
    const edge_word lq = le.q, rq = re.q;
    const edge_word x0 = lq < 0 ? 0 : lq;
    const edge_word x1 = rq - 1 > x_max ? x_max : rq - 1;
    if (x0 <= x1) {
      cov += static_cast<std::uint32_t>(x1 - x0 + 1);
      if constexpr (F.span_lanes > 1) {
        lanes::u64x4 at_x0 = lv_left;
        if (lq < 0) at_x0 -= lv_gx * u(lq);
        lanes::span<sb, depth_span_bits, Gouraud, swap, F.depth_test>(color, depth, static_cast<int>(x0), static_cast<int>(x1 - x0 + 1),
                                                        at_x0, ls, flat_pixel, width, *lane_count);
      } else {
        const auto x0_32 = static_cast<std::int32_t>(x0);  // a column: 0 <= x0 < width (below 2^16: mul_i64_u16)
        const auto x0_u = static_cast<std::uint32_t>(x0);
        std::uint32_t zu = 0;
        if constexpr (F.depth_test) zu = static_cast<std::uint32_t>(detail::span_value<zdown>(vz + mul_i64_u16(pz.gx, x0_u), zhalf));
        // on locals, as the Gouraud loop above
        const auto udz = static_cast<std::uint32_t>(dz);
        const std::uint16_t pixel = flat_pixel;
        std::uint16_t* cp = color + x0_32;
        std::uint32_t n = 0;
        if constexpr (F.depth_test) {
          std::uint16_t* dp = depth + x0_32;
          for (auto k = static_cast<std::int32_t>(x1 - x0) + 1; k > 0; --k, ++dp, ++cp, zu += udz) {
            const auto z16 = static_cast<std::uint16_t>(zu >> depth_span_bits);
            if (z16 < *dp) { *dp = z16; *cp = pixel; ++n; }
          }
        } else {  // every pixel of the span is written: a fill
          (void)zu;
          (void)udz;
          n = static_cast<std::uint32_t>(x1 - x0 + 1);
          fill_u16(cp, static_cast<std::int32_t>(n), pixel);
        }
        written += n;
      }
    }
    color += stride;
    if constexpr (F.depth_test) depth += stride;
    // (inlined in the flat loop, whose few live values leave registers for it: on a
    // Cortex-M0+ 1% of a flat frame; in the Gouraud loop a call spills less)
    const std::int64_t carry = cover_step<!Gouraud>(le);
    cover_step<!Gouraud>(re);
    if constexpr (F.span_lanes > 1) {
      lv_left += lv_step[carry];
    } else {
      vz += pz.gy;  // (the flat loop: the scalar Gouraud rows are gouraud_rows below)
    }
  };
  if constexpr (F.span_lanes > 1) {
    auto walk = [&]<bool LongLeft>() SCANSHADE_HOT_LAMBDA {
      std::int64_t row = row0;
      left_from(LongLeft ? lng : sht, row0);
      for (const std::int64_t upper_end = row_b < row1 ? row_b : row1; row <= upper_end; ++row) {
        if constexpr (LongLeft) one_row(lng, sht); else one_row(sht, lng);
      }
      if (row > row1) return;
      if (row != row0) {
        detail::triangle_lower(ts, sht);  // at row_b + 1, this row
        if constexpr (!LongLeft) left_from(sht, row);
      }
      for (; row <= row1; ++row) {
        if constexpr (LongLeft) one_row(lng, sht); else one_row(sht, lng);
      }
    };
    if (ts.long_left) walk.template operator()<true>(); else walk.template operator()<false>();
  } else if constexpr (Gouraud) {
    // The scalar Gouraud rows (targets without SIMD: a Cortex-M0+), one loop
    // on locals, no closure. Each plane's value at the left edge's crossing
    // is stepped down that edge as the 8-lane walk steps it (gy + gx sq a
    // row, plus gx on a carry: the same integers as c + gy row + gx x0,
    // modulo 2^64), so a row takes no product; a row whose crossing is left
    // of pixel 0 starts gx (0 - q) further (rare). The left edge changes at
    // b only when the long edge is on the right; the values are taken there
    // again. z is attribute 0 (absent without the depth test), r, g, b 1..3.
    // Each walked value carries the span's rounding and offset, as the lanes'
    // bias does: the span value is its bits down..down + 31, ((v + 2^(down-1))
    // >> down) + half modulo 2^32 (down <= 32: the 64-bit sum's carries past
    // bit 63 reach no bit of them). The walk holds each value and its steps
    // moved up by 32 - down bits (modulo 2^64: the bits it drops are above
    // those the span reads), so that the span value is the upper word, no
    // shift (on a Cortex-M0+ a shift of the two words and a call a plane a
    // row).
    static_assert(cdown <= 32 && zdown <= 32);
    // each plane's value at the crossing (biased), and its step a row without
    // and with the carry, attribute k's at k (z 0, set and read only with the
    // depth test; r, g, b 1..3): arrays in memory, stepped through the row's
    // step pointer (as scalars GCC kept a second copy of each value, 12
    // instructions a row on a Cortex-M0+)
    struct plane_walks {
      std::uint64_t at[4], step[2][4];
    } w;
    edge_cover& le = ts.long_left ? lng : sht;
    edge_cover& re = ts.long_left ? sht : lng;
    auto left_at = [&](std::int32_t row) {  // once a band, and at b
      const auto q = static_cast<std::int32_t>(le.q), sq = static_cast<std::int32_t>(le.sq);
      auto walk_of = [&]<int down>(const plane& p, int k, std::uint64_t bias) {
        constexpr int up = 32 - down;
        // (a row, and a crossing right of pixel 0, is below 2^16: the inline
        // 64 x 16 product, not the call; a plane triangle's corners are
        // inside 2^plane_coordinate_bits sub-pixels)
        static_assert(detail::image_bits <= 16 && detail::plane_coordinate_bits - subpixel_bits <= 16);
        const std::int64_t at_q = q >= 0 ? mul_i64_u16(p.gx, static_cast<std::uint32_t>(q)) : mul_i64_i32(p.gx, q);
        w.at[k] = (u(p.c) + bias + u(mul_i64_u16(p.gy, static_cast<std::uint32_t>(row))) + u(at_q)) << up;
        // (most edges of a small triangle move 0 or 1 pixel a row: no product)
        w.step[0][k] = (u(p.gy) + (sq == 0 ? 0u : sq == 1 ? u(p.gx) : u(mul_i64_i32(p.gx, sq)))) << up;
        w.step[1][k] = w.step[0][k] + (u(p.gx) << up);
      };
      if constexpr (F.depth_test) walk_of.template operator()<zdown>(pz, 0, zbias);
      walk_of.template operator()<cdown>(pr_, 1, cbias);
      walk_of.template operator()<cdown>(pg, 2, cbias);
      walk_of.template operator()<cdown>(pb, 3, cbias);
    };
    // a walked value in the span format: its upper word, gx (0 - q) further
    // where the crossing is left of pixel 0 (rare: a call of its own)
    auto upper = [](std::uint64_t v) { return static_cast<std::uint32_t>(v >> 32); };
    auto left_of_0 = [&]<int down>(const plane& p, int k, edge_word lq) {
      return upper(w.at[k] + (u(mul_i64_i32(p.gx, static_cast<std::int32_t>(-lq))) << (32 - down)));
    };
    // (rows in 32 bits: below max_image_px)
    const auto first = static_cast<std::int32_t>(row0), last = static_cast<std::int32_t>(row1);
    const std::int32_t lower_from = ts.row_b + 1;
    const auto udz = static_cast<std::uint32_t>(dz), udr = static_cast<std::uint32_t>(dr),
               udg = static_cast<std::uint32_t>(dg), udb = static_cast<std::uint32_t>(db);
    left_at(first);
    for (std::int32_t row = first; row <= last; ++row) {
      if (row == lower_from && row != first) {
        detail::triangle_lower(ts, sht);  // b-c from the row after b
        if (!ts.long_left) left_at(row);
      }
      // (pixel columns: the edges' own word, 32 bits on a 32-bit target)
      const edge_word lq = le.q, rq = re.q;
      const edge_word x0 = lq < 0 ? 0 : lq;
      const edge_word x1 = rq - 1 > x_max ? x_max : rq - 1;
      if (x0 <= x1) {
        const auto n = static_cast<std::uint32_t>(x1 - x0 + 1);
        cov += n;
        // each plane's value in the span format, cdown fewer bits, rounded, plus
        // the span loop's rounding offset (detail::span_value: its low 32 bits
        // are the same for the unsigned shift)
        std::uint32_t r = upper(w.at[1]), g = upper(w.at[2]), bl = upper(w.at[3]);
        if (lq < 0) [[unlikely]] {
          r = left_of_0.template operator()<cdown>(pr_, 1, lq);
          g = left_of_0.template operator()<cdown>(pg, 2, lq);
          bl = left_of_0.template operator()<cdown>(pb, 3, lq);
        }
        std::uint16_t* cp = color + x0;
        if constexpr (!F.depth_test) {
          // every pixel is written: no count and no depth in the loop, the
          // end pointer its only test (fewer live values: on a Cortex-M0+,
          // fewer of them spilled at every pixel)
          (void)udz;
          detail::gouraud_run_565<F>(cp, cp + n, r, g, bl, ts.steps.dc);
          written += n;
        } else {
          std::uint32_t zu = lq < 0 ? left_of_0.template operator()<zdown>(pz, 0, lq) : upper(w.at[0]);
          std::uint16_t* dp = depth + x0;
          std::uint32_t m = 0;
          for (std::uint32_t k = n; k > 0; --k, ++cp, ++dp) {
            const auto z16 = static_cast<std::uint16_t>(zu >> depth_span_bits);
            if (z16 < *dp) {
              *dp = z16;
              *cp = target_order<F>(pack_rgb565(static_cast<int>(r >> sb), static_cast<int>(g >> sb),
                                                static_cast<int>(bl >> sb)));
              ++m;
            }
            zu += udz;
            r += udr;
            g += udg;
            bl += udb;
          }
          written += m;
        }
      }
      color += stride;
      if constexpr (F.depth_test) depth += stride;
      const edge_word c = cover_step(le);
      cover_step(re);
      const std::uint64_t* st = w.step[c];
      for (int k = first_plane_of(F); k < 4; ++k) w.at[k] += st[k];
    }
  } else {
    // The scalar flat form (targets without SIMD, where code size counts: a
    // Cortex-M0+): one copy of the row loop, the edges by reference, the
    // same rows and values as the walk above.
    edge_cover& le = ts.long_left ? lng : sht;
    edge_cover& re = ts.long_left ? sht : lng;
    // (rows in 32 bits: below max_image_px)
    const auto first = static_cast<std::int32_t>(row0), last = static_cast<std::int32_t>(row1);
    const std::int32_t lower_from = ts.row_b + 1;
    for (std::int32_t row = first; row <= last; ++row) {
      if (row == lower_from && row != first) detail::triangle_lower(ts, sht);  // b-c from the row after b
      one_row(le, re);
    }
  }
  detail::triangle_edges_leave(ts, row1, lng, sht);
  if constexpr (F.span_lanes > 1) {
    if (ctx.band_lanes == nullptr) written += static_cast<std::uint32_t>(own_count.sum());
  }
  ctx.stats->pixels_shaded += written;
  return cov;
}

// Any other triangle: its K planes, the first pixel's values c + gy row +
// gx x0, exact to the plane's rounding at every row however long the
// triangle (nothing accumulates down an edge), and the span steps gx.
// With `fast` (kernel::triangle_phong_fast) the spans are fast Phong's.
template <features F, int K>
SCANSHADE_KERNEL std::uint64_t draw_triangle(const raster_context& ctx, const polygon_record& pr,
                                             const attribute_set& s, triangle_setup_of<F>& ts,
                                             const fast_phong_terms* fast = nullptr) {
  const band_target& t = ctx.target;
  std::int64_t row0 = 0, row1 = 0;
  if (!detail::band_rows(t, ts.row_top, ts.row_bottom, row0, row1)) return 0;
  edge_cover lng, sht;  // (set by triangle_edges_at: no memset)
  detail::triangle_edges_at(ts, row0, lng, sht);
  // left chain: a-c when the middle vertex is on the right, else a-b then b-c
  edge_cover& le = ts.long_left ? lng : sht;
  edge_cover& re = ts.long_left ? sht : lng;
  std::int64_t rowv[K];
  for (int k = 0; k < K; ++k) rowv[k] = ts.c_of(k) + ts.gy_of(k) * row0;
  std::uint64_t covered = 0;
  const std::int64_t x_max = t.width - 1;
  [[maybe_unused]] detail::fast_quad_rows quad_rows;  // (fast Phong's whole-triangle form: its rows stepped)
  lanes::phong_queue_of<F> queue;  // exact Phong's pixels, shaded 32 at a time (empty where the set has no blocks)
  if constexpr (lanes::phong_blocks<F, K>) {
    if (!s.rgb && fast == nullptr) detail::open_phong_queue<F>(ctx, pr, queue);
  }
  for (std::int64_t row = row0; row <= row1; ++row) {
    if (row == ts.row_b + 1 && row != row0) detail::triangle_lower(ts, sht);
    const std::int64_t il = le.q, ir = re.q - 1;
    const std::int64_t x0 = il < 0 ? 0 : il;
    const std::int64_t x1 = ir > x_max ? x_max : ir;
    if (x0 <= x1) {
      // shade_span reads the slots its attribute set names, K of them
      std::int64_t first[max_attributes];
      int used = K;  // fast Phong's whole-triangle form reads the depth only
      if constexpr (F.fast_phong && K == 4) used = fast != nullptr && fast->whole ? 1 : K;
      // (a column: 0 <= x0 < width, below 2^16)
      for (int k = 0; k < used; ++k) first[k] = rowv[k] + mul_i64_u16(ts.gx_of(k), static_cast<std::uint32_t>(x0));
      // the attributes not computed 0 (slots from K on are read by no kernel: first[] = {} was a
      // memset call a row on a Cortex-M0+, and a loop to max_attributes cost the host 1% of a Phong frame)
      for (int k = used; k < K; ++k) first[k] = 0;
      if (fast != nullptr) {
        if constexpr (F.fast_phong && K == 4) {
          const std::int64_t z = shift_right_round(first[0], edge_extra_bits + 16 - depth_span_bits);
          ctx.stats->pixels_shaded += detail::phong_fast_span<F, depth_span_bits>(
              t, *fast, ctx.sc->out.dither, static_cast<int>(row - t.y0), row, static_cast<int>(x0), static_cast<int>(x1), z,
              ts.steps.dz, first + 1, ts.gx_from_1(), quad_rows);
        }
      } else {
        detail::shade_span<F, K>(ctx, pr, s, static_cast<int>(row - t.y0), x0, x1, first, ts.gx_from_1(), ts.steps, &queue);
      }
      covered += static_cast<std::uint64_t>(x1 - x0 + 1);
    }
    for (int k = 0; k < K; ++k) rowv[k] += ts.gy_of(k);
    // step both edges; the carries are data (they alternate along a slanted
    // edge), so no branches here
    cover_step(le);
    cover_step(re);
  }
  detail::flush_phong_queue<F>(queue);
  detail::triangle_edges_leave(ts, row1, lng, sht);
  return covered;
}

namespace detail {

// Puts a chain on the edge whose y-range holds the row's sample line, at
// that row: from where it is, or from the top when the row is above its
// edge. An edge starts at the first row whose sample line reaches it (as a
// whole-frame walk starts it) and is jumped from there; false when the chain
// ran out.
template <int K, int First, class CH, class CS>
inline bool chain_to(CH& ch, int dir, const CS& cs, const polygon_corners& base, const attribute_set& s,
                     std::int64_t row) {
  const std::int32_t yc = sample_line(row);
  auto vert = [&](std::uint8_t i) -> const screen_vertex& { return base[cs.order[i]]; };
  bool moved = false;
  if (ch.next == ch.cur || (ch.cur != cs.top && vert(ch.cur).y > yc)) {
    ch.cur = cs.top;
    ch.next = chain_step(cs.top, dir, cs.n);
    moved = true;
  }
  while (vert(ch.next).y <= yc) {
    if (ch.next == cs.bottom) return false;
    ch.cur = ch.next;
    ch.next = chain_step(ch.cur, dir, cs.n);
    moved = true;
  }
  if (moved) {
    const std::int32_t from = first_row(vert(ch.cur).y), start = start_row(cs.row_top);
    ch.row = from > start ? from : start;
    ch.y_end = vert(ch.next).y;
    edge_start<K, decltype(ch.e)::slots, First>(ch.e, vert(ch.cur), vert(ch.next), sample_line(ch.row), s);
  }
  edge_jump<K, decltype(ch.e)::slots, First>(ch.e, row - ch.row);
  ch.row = static_cast<std::int32_t>(row);
  return true;
}

}  // namespace detail

namespace detail {

// A span's first value and gradient between its two crossings l and r, for
// the span starting at pixel x0: the convex combination A_l + (A_r - A_l) d / w,
// exact however narrow the span (its gradient is huge when it covers a single
// pixel), with one reciprocal inv = 2^(61+e) / w: on a target without
// 128-bit integers span_reciprocal (no division; every span of a polygon
// inside the guard band is narrower than its 2^16 px), elsewhere the
// compiler's 128-bit division (one divide instruction on x86-64; the same
// integer either way). Reciprocal false: mul_div_round's on every target,
// for a set whose polygons are triangles that the walk draws only where
// the planes cannot (rare; span_reciprocal is 500 B of a Cortex-M0+ core).
// (First: the first attribute interpolated, as edge_start's; the ones below it are 0.)
template <int K, bool Reciprocal, int First = 0, class EW>
inline void span_between(const EW& l, const EW& r, std::int64_t x0, std::int64_t* grad,
                         std::int64_t* first) {
  if constexpr (First > 0) grad[0] = first[0] = 0;
  const std::int64_t w = r.x - l.x;  // Q32 px, > 0 when a pixel is covered
  const std::int64_t d = ((x0 << 32) + (std::int64_t{1} << 31)) - l.x;  // Q32 px
  if (w > 0) {
    const int e = bit_width_u64(static_cast<std::uint64_t>(w));
#if defined(__SIZEOF_INT128__)
    constexpr bool by_reciprocal = false;
#else
    constexpr bool by_reciprocal = Reciprocal;
#endif
    const std::int64_t inv = by_reciprocal && w < (std::int64_t{1} << 48)
                                 ? static_cast<std::int64_t>(span_reciprocal(static_cast<std::uint64_t>(w)))
                                 : mul_div_round(std::int64_t{1} << 62, std::int64_t{1} << (e - 1), w);  // 2^(61+e)/w
    const std::int64_t frac = mul_shift_round(d, inv, 61 + e - 30);  // d / w, Q30
    for (int k = First; k < K; ++k) {
      const std::int64_t delta = r.a[k] - l.a[k];
      grad[k] = mul_shift_round(delta, inv, 61 + e - 32);
      // (a set with polygons: frac, Q30, below 2^32, NarrowB's two pieces; a
      // set of triangles, whose walk is rare, keeps the one general copy)
      if constexpr (Reciprocal) first[k] = l.a[k] + mul_shift_round<30, true>(delta, frac);
      else first[k] = l.a[k] + mul_shift_round(delta, frac, 30);
    }
  } else {
    for (int k = First; k < K; ++k) { grad[k] = 0; first[k] = l.a[k]; }
  }
}

// span_between's integers by a shorter road, for the spans of one pixel or
// more (w in [2^32, 2^48)) whose operands are inside bounds where no step of
// span_between saturates: |d| < 2^(e+1), -2^50 < A_r - A_l <= 2^50. Then the
// products delta inv (<= 2^112) and d inv (< 2^(63+e)) fit 128 bits, and each
// quotient, and every value floor(q / 2^61) on the way to it, fits 64 bits:
// round(p / 2^s), ties away from zero, is floor(q / 2^s) with q = p + 2^(s-1)
// - [p < 0], taken as floor(floor(q / 2^61) / 2^(s-61)) (floors compose), a
// fixed 128-bit shift and a 64-bit one. False (nothing written) outside the
// bounds, or where the host has no 128-bit integers.
template <int K, int First = 0, class EW>
SCANSHADE_HOT inline bool span_between_wide([[maybe_unused]] const EW& l, [[maybe_unused]] const EW& r,
                                            [[maybe_unused]] std::int64_t x0, [[maybe_unused]] std::int64_t* grad,
                                            [[maybe_unused]] std::int64_t* first) {
#if defined(__SIZEOF_INT128__)
  using i128 = int128_native;
  __extension__ typedef unsigned __int128 u128;
  const std::int64_t w = r.x - l.x;
  const std::int64_t d = ((x0 << 32) + (std::int64_t{1} << 31)) - l.x;
  constexpr std::int64_t w_lo = std::int64_t{1} << 32, w_hi = std::int64_t{1} << 48;
  if (w < w_lo || w >= w_hi) return false;
  const int e = bit_width_u64(static_cast<std::uint64_t>(w));  // 33..48
  const std::int64_t d_lim = std::int64_t{1} << (e + 1);
  std::int64_t delta[K] = {};
  // -2^50 < delta <= 2^50 for all: every delta + (2^50 - 1) in [0, 2^51), no bit from 51 up in their or
  constexpr std::int64_t a_lim = std::int64_t{1} << 50;
  std::uint64_t high = 0;
  for (int k = First; k < K; ++k) {
    delta[k] = r.a[k] - l.a[k];
    high |= static_cast<std::uint64_t>(delta[k]) + static_cast<std::uint64_t>(a_lim - 1);
  }
  if (!(d < d_lim && d > -d_lim) || (high >> 51) != 0) return false;
  // mul_div_round(2^62, 2^(e-1), w): (2^(61+e) + floor(w / 2)) / w, in (2^61, 2^62]
  const auto inv = static_cast<std::int64_t>(((u128{1} << (61 + e)) + static_cast<std::uint64_t>(w >> 1)) /
                                             static_cast<std::uint64_t>(w));
  // s >= 62, so the half 2^(s-1) is a multiple of 2^61 and adds 2^(s-62)
  // after the fixed shift: floor((p - [p < 0]) / 2^61) + 2^(s-62), then >> (s-61)
  auto round_shift = [](i128 p, int s) SCANSHADE_HOT_LAMBDA {
    const auto t = static_cast<std::int64_t>((p + (p >> 127)) >> 61) + (std::int64_t{1} << (s - 62));
    return t >> (s - 61);
  };
  const std::int64_t frac = round_shift(static_cast<i128>(d) * inv, 31 + e);
  if constexpr (First > 0) grad[0] = first[0] = 0;
  for (int k = First; k < K; ++k) {
    grad[k] = round_shift(static_cast<i128>(delta[k]) * inv, 29 + e);
    const i128 p = static_cast<i128>(delta[k]) * frac;  // |frac| < 2^32: below 2^82
    first[k] = l.a[k] + static_cast<std::int64_t>((p + (i128{1} << 29) + (p >> 127)) >> 30);
  }
  return true;
#else
  return false;
#endif
}

}  // namespace detail

// A convex polygon of any vertex count: the left and right chains walked
// down the rows, and each span interpolating between its two crossings,
// (A_r - A_l) / (x_r - x_l) with one reciprocal per span. Lean565: a span
// whose values stay in range goes to the RGB565 + depth loops (8 lanes
// where the target has them); the others to shade_span.
template <features F, int K, bool Lean565>
SCANSHADE_KERNEL std::uint64_t draw_convex(const raster_context& ctx, const polygon_record& pr,
                                           const attribute_set& s, convex_setup_of<F>& cs, const polygon_corners& base) {
  const band_target& t = ctx.target;
  std::int64_t row0 = 0, row1 = 0;
  if (!detail::band_rows(t, cs.row_top, cs.row_bottom, row0, row1)) return 0;
  const int ldir = cs.forward_is_right ? -1 : 1;
  auto& left = cs.left;
  auto& right = cs.right;
  std::uint64_t covered = 0;
  const std::int64_t x_max = t.width - 1;
  std::int64_t span_grad[max_attributes_of(F)] = {};
  std::int64_t a_first[max_attributes_of(F)] = {};
  // the 8-lane loop's state (empty in a build without lanes: detail::lane_only)
  constexpr bool lanes_on = F.span_lanes > 1;
  [[maybe_unused]] detail::lane_only<lanes_on, lanes::counter> own_count;
  [[maybe_unused]] detail::lane_only<lanes_on, lanes::counter*> lane_count{};
  if constexpr (lanes_on) lane_count = ctx.band_lanes != nullptr ? ctx.band_lanes : &own_count;
  [[maybe_unused]] detail::lane_only<lanes_on, lanes::steps> ls;
  [[maybe_unused]] std::uint64_t written = 0;
  lanes::phong_queue_of<F> queue;  // exact Phong's pixels, shaded 32 at a time (empty where the set has no blocks)
  if constexpr (lanes::phong_blocks<F, K>) {
    if (!s.rgb) detail::open_phong_queue<F>(ctx, pr, queue);
  }
  // the band's first row positions both chains; a later row moves a chain only when it reaches the edge's end
  // (a set without the depth test walks no depth: first_plane_of)
  constexpr int first = first_plane_of(F);
  if (!detail::chain_to<K, first>(left, ldir, cs, base, s, row0) || !detail::chain_to<K, first>(right, -ldir, cs, base, s, row0))
    return 0;
  for (std::int64_t row = row0; row <= row1; ++row) {
    const std::int32_t yc = sample_line(row);
    if (yc >= left.y_end && !detail::chain_to<K, first>(left, ldir, cs, base, s, row)) break;
    if (yc >= right.y_end && !detail::chain_to<K, first>(right, -ldir, cs, base, s, row)) break;
    const std::int64_t il = left.e.c.q;
    const std::int64_t ir = right.e.c.q - 1;
    std::int64_t x0 = il < 0 ? 0 : il;
    std::int64_t x1 = ir > x_max ? x_max : ir;
    if (x0 <= x1) {
      // the first pixel's value is the convex combination A_l + (A_r - A_l) d / w,
      // exact however narrow the span (its gradient is huge when it covers a single pixel)
      if (!detail::span_between_wide<K, first>(left.e, right.e, x0, span_grad, a_first))
        detail::span_between<K, (polygon_order_of(F) > 3), first>(left.e, right.e, x0, span_grad, a_first);
      const span_steps steps = inner_steps<F, K>(span_grad[0], span_grad + 1, s.rgb);
      const int r = static_cast<int>(row - t.y0);
      bool fast = false;
      if constexpr (Lean565) {
        // shade_span's test: both ends of the span inside 0..255 and depth in range
        constexpr int sb = F.span_bits;
        constexpr int down = edge_extra_bits + intensity_bits - sb;
        constexpr int zdown = edge_extra_bits + 16 - depth_span_bits;
        constexpr std::int32_t half = std::int32_t{1} << (sb - 1);
        constexpr std::int64_t zhalf = std::int64_t{1} << (depth_span_bits - 1);
        // (v in [lo, hi] as one unsigned comparison of v - lo with hi - lo; 0 or 1, and-ed
        // without branches)
        auto within = [](std::int64_t v, std::int64_t lo, std::int64_t hi) SCANSHADE_HOT_LAMBDA {
          return static_cast<std::uint32_t>(static_cast<std::uint64_t>(v - lo) <= static_cast<std::uint64_t>(hi - lo));
        };
        const std::int64_t last = x1 - x0;
        const std::int64_t z = shift_right_round(a_first[0], zdown);
        std::int32_t c[3];
        constexpr std::int64_t hi = (std::int64_t{256} << sb) - half - 1;
        constexpr std::int64_t zhi = (std::int64_t{65535} << depth_span_bits) + zhalf - 1;
        std::uint32_t in_range = 1;
        if constexpr (F.depth_test) in_range = within(z, 0, zhi) & within(z + last * steps.dz, 0, zhi);
        for (int k = 0; k < 3; ++k) {
          c[k] = static_cast<std::int32_t>(shift_right_round(a_first[1 + k], down));
          in_range &= within(c[k], -half, hi) & within(std::int64_t{c[k]} + last * steps.dc[k], -half, hi);
        }
        fast = in_range != 0;
        if (fast) {
          if constexpr (F.span_lanes > 1) {
            constexpr bool swap = F.format == pixel_format::rgb565_be && std::endian::native == std::endian::little;
            lanes::set_steps(ls, steps.dz, steps.dc[0], steps.dc[1], steps.dc[2]);
            auto u = [](std::int64_t q) { return static_cast<std::uint64_t>(q); };
            // (the span values in the lanes' upper words)
            const lanes::u64x4 at_x0 = lanes::u64x4{u(z + zhalf), u(c[0] + half), u(c[1] + half), u(c[2] + half)} << 32;
            lanes::span<sb, depth_span_bits, true, swap, F.depth_test>(static_cast<std::uint16_t*>(t.color) + r * t.stride,
                                                         depth_row<F>(t, r), static_cast<int>(x0),
                                                         static_cast<int>(x1 - x0 + 1), at_x0, ls, 0, t.width,
                                                         *lane_count);
          } else {
            written += detail::gouraud_span_565<F>(t, r, static_cast<int>(x0), static_cast<int>(x1), z + zhalf,
                                                   c[0] + half, c[1] + half, c[2] + half, steps);
          }
        }
      }
      if (!fast) detail::shade_span<F, K>(ctx, pr, s, r, x0, x1, a_first, span_grad + 1, steps, &queue);
      covered += static_cast<std::uint64_t>(x1 - x0 + 1);
    }
    edge_step<K, max_attributes_of(F), first>(left.e);
    edge_step<K, max_attributes_of(F), first>(right.e);
    ++left.row;
    ++right.row;
  }
  detail::flush_phong_queue<F>(queue);
  if constexpr (Lean565) {
    if constexpr (F.span_lanes > 1) {
      if (ctx.band_lanes == nullptr) written += own_count.sum();
    }
    ctx.stats->pixels_shaded += written;
  }
  return covered;
}

template <features F>
inline std::uint64_t draw_polygon(const raster_context& ctx, const polygon_record& pr, polygon_setup_of<F>& ps,
                                  const polygon_corners& base);

namespace detail {

// A polygon that snapping made concave, cut into triangles by ear clipping
// (the reference cuts it the same way); each ear is set up as it is drawn.
template <features F>
SCANSHADE_KERNEL std::uint64_t draw_concave(const raster_context& ctx, const polygon_record& pr,
                                            const attribute_set& s, const polygon_corners& base) {
  std::uint8_t order[max_polygon_vertices] = {};  // (GCC cannot see that n bounds the reads)
  std::uint32_t n = 0;
  for (std::uint32_t i = 0; i < pr.count && n < max_polygon_vertices; ++i) {
    if (n > 0 && base[i].x == base[order[n - 1]].x && base[i].y == base[order[n - 1]].y) continue;
    order[n++] = static_cast<std::uint8_t>(i);
  }
  while (n > 1 && base[order[0]].x == base[order[n - 1]].x && base[order[0]].y == base[order[n - 1]].y) --n;
  std::int64_t area2 = 0;
  for (std::uint32_t i = 0, j = n - 1; i < n; j = i++)
    area2 += std::int64_t{base[order[j]].x} * base[order[i]].y - std::int64_t{base[order[i]].x} * base[order[j]].y;
  const bool lean = lean_565<F>(*ctx.sc);
  std::uint64_t covered = 0;
  auto ear = [&](std::uint8_t a, std::uint8_t b, std::uint8_t c, std::int64_t cr) {
    polygon_setup_of<F> es{};
    es.attributes = s;
    const std::uint8_t tri[3] = {a, b, c};
    setup_triangle<F>(es, pr, base, tri, cr, lean);
    covered += draw_polygon<F>(ctx, pr, es, base);
  };
  auto vert = [&](std::uint32_t i) -> const screen_vertex& { return base[order[i]]; };
  while (n > 3) {
    bool cut = false;
    for (std::uint32_t i = 0; i < n && !cut; ++i) {
      const std::uint32_t ia = (i + n - 1) % n, ib = i, ic = (i + 1) % n;
      const std::int64_t cr = cross3(vert(ia), vert(ib), vert(ic));
      if ((area2 > 0) ? cr <= 0 : cr >= 0) continue;
      bool empty = true;
      for (std::uint32_t j = 0; j < n && empty; ++j) {
        if (j == ia || j == ib || j == ic) continue;
        const screen_vertex& p = vert(j);
        const std::int64_t c1 = cross3(vert(ia), vert(ib), p), c2 = cross3(vert(ib), vert(ic), p),
                           c3 = cross3(vert(ic), vert(ia), p);
        if (area2 > 0 ? (c1 >= 0 && c2 >= 0 && c3 >= 0) : (c1 <= 0 && c2 <= 0 && c3 <= 0)) empty = false;
      }
      if (!empty) continue;
      ear(order[ia], order[ib], order[ic], cr);
      for (std::uint32_t j = i; j + 1 < n; ++j) order[j] = order[j + 1];
      --n;
      cut = true;
    }
    if (!cut) return covered;  // not simple: stop rather than draw twice
  }
  const std::int64_t cr = cross3(vert(0), vert(1), vert(2));
  if (cr != 0) ear(order[0], order[1], order[2], cr);
  return covered;
}

}  // namespace detail

// Which loop draws a polygon: the kernel its set-up chose, and for the
// general loops the attribute count. Returns the pixels covered.
template <features F>
inline std::uint64_t draw_polygon(const raster_context& ctx, const polygon_record& pr, polygon_setup_of<F>& ps,
                                  const polygon_corners& base) {
  const attribute_set& s = ps.attributes;
  // Which attribute counts reach the general loops (attributes_for: 1 flat,
  // 4 intensities or normals, 7 positions too). Where every scene of the set
  // takes the RGB565 kernels (lean_565: no dither), set-up gives those a flat
  // or Gouraud triangle and a Gouraud convex polygon, so the general loops
  // see no flat triangle and no intensities.
  constexpr bool always_lean = lean_target<F>() && !F.dither;
  constexpr bool seven = F.phong && (F.point || F.local_viewer);
  constexpr bool four = F.phong || (F.gouraud && !always_lean);
  constexpr bool flat_triangle = F.flat && !always_lean;
  // the convex walk's state: the slot's, or (a set of triangles only) a walk
  // set up again now, the same as the one the slot would have held (out of
  // line: the rare walk's stack frame is not added to every triangle's)
  auto walked = [&](auto&& draw) __attribute__((noinline)) -> std::uint64_t {
    if constexpr (stores_walk<polygon_setup_of<F>>) {
      return draw(ps.poly);
    } else {
      triangle_walk_n<max_attributes_of(F)> w;
      w.attributes = ps.attributes;
      const std::uint8_t order[3] = {0, 1, 2};
      detail::setup_convex(w, base, order, 3, cross3(base[0], base[1], base[2]), lean_565<F>(*ctx.sc));
      if (w.k == kernel::none) return 0;
      return draw(w.poly);
    }
  };
  switch (ps.k) {
    case kernel::none:
      return 0;
    case kernel::triangle_565:
      if constexpr (lean_target<F>() && F.gouraud) return draw_triangle_565<F, true>(ctx, pr, ps.tri);
      return 0;
    case kernel::triangle_565_flat:
      if constexpr (lean_target<F>() && F.flat) return draw_triangle_565<F, false>(ctx, pr, ps.tri);
      return 0;
    case kernel::triangle:
      if constexpr (flat_triangle) {
        if (s.count == 1) return draw_triangle<F, 1>(ctx, pr, s, ps.tri);
      }
      if constexpr (seven) {
        if (s.count == 7) return draw_triangle<F, 7>(ctx, pr, s, ps.tri);
      }
      if constexpr (four) {
        if (s.count == 4) return draw_triangle<F, 4>(ctx, pr, s, ps.tri);
      }
      return 0;
    case kernel::convex_565:
      if constexpr (lean_target<F>() && F.gouraud)
        return walked([&](convex_setup_of<F>& cs) { return draw_convex<F, 4, true>(ctx, pr, s, cs, base); });
      return 0;
    case kernel::convex:
      if constexpr (F.flat && may_walk(F)) {
        if (s.count == 1) return walked([&](convex_setup_of<F>& cs) { return draw_convex<F, 1, false>(ctx, pr, s, cs, base); });
      }
      if constexpr (seven) {
        if (s.count == 7) return walked([&](convex_setup_of<F>& cs) { return draw_convex<F, 7, false>(ctx, pr, s, cs, base); });
      }
      if constexpr (four) {
        if (s.count == 4) return walked([&](convex_setup_of<F>& cs) { return draw_convex<F, 4, false>(ctx, pr, s, cs, base); });
      }
      return 0;
    case kernel::concave:
      if constexpr (F.polygon_vertices > 3) return detail::draw_concave<F>(ctx, pr, s, base);
      return 0;
    case kernel::triangle_phong_fast:
      if constexpr (F.fast_phong && F.phong) return draw_triangle<F, 4>(ctx, pr, s, ps.fast.tri, &ps.fast.terms);
      return 0;
  }
  return 0;
}

// One polygon on its own (vertices in either winding; no frame memory): set
// up and drawn into the band. Returns the pixels covered.
template <features F>
inline std::uint64_t raster_polygon(const raster_context& ctx, const polygon_record& pr, const polygon_corners& base) {
  polygon_setup_of<F> ps{};
  setup_polygon<F>(ps, pr, *ctx.sc, base);
  return draw_polygon<F>(ctx, pr, ps, base);
}

// The same for a record whose corners are its own, sv[first_vertex ..].
template <features F>
inline std::uint64_t draw_polygon(const raster_context& ctx, const polygon_record& pr, polygon_setup_of<F>& ps,
                                  const screen_vertex* sv) {
  return draw_polygon<F>(ctx, pr, ps, polygon_corners{sv + pr.first_vertex, nullptr, nullptr});
}
template <features F>
inline std::uint64_t raster_polygon(const raster_context& ctx, const polygon_record& pr, const screen_vertex* sv) {
  return raster_polygon<F>(ctx, pr, polygon_corners{sv + pr.first_vertex, nullptr, nullptr});
}

}  // namespace scanshade::core
