// Scan conversion of convex polygons of any vertex count, the classic way:
// the left and right edge chains are walked down the scan lines, and each
// scan line's span runs between the two crossings. Coverage is exact: the
// crossing of an edge with a row's sample line is tracked as an integer
// quotient and remainder (no rounding), so the top-left rule holds on the
// snapped vertices and polygons sharing an edge cover each pixel once.
//
// Interpolants (depth; intensities for Gouraud; normals, and positions where
// point lights or a local viewer need them, for Phong) are stepped down the
// edges (A' = A + dA per scan line) and along each span (per pixel), with a
// sub-pixel pre-step to the first row's and the first pixel's centre. A
// triangle's attributes are planes set up once: the row value is stepped by
// the plane's dA/dy per scan line, the pre-step to the span's first pixel is
// one multiply per row, and along the span the step is dA/dx. Along a
// polygon with more vertices the span step is (A_r - A_l) / (x_r - x_l), one
// reciprocal per span:
//
//   I_p = (x_5 - x_p)/(x_5 - x_4) I_4 + (x_p - x_4)/(x_5 - x_4) I_5
#pragma once

#include <cstdint>

#include "scanshade/core/features.hpp"
#include "scanshade/core/frame.hpp"
#include "scanshade/core/illumination.hpp"
#include "scanshade/core/pixel.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/core/span_lanes.hpp"
#include "scanshade/core/vertex.hpp"
#include "scanshade/core/wide.hpp"

namespace scanshade::core {

inline constexpr int edge_extra_bits = 16;  // attributes down edges carry 16 bits below their own format
inline constexpr int max_attributes = 7;
inline constexpr int depth_span_bits = 15;  // depth along spans: Q15 in int32, 0..65535

// Which attributes a polygon interpolates.
struct attribute_set {
  int count;          // 1 + ...
  bool rgb;           // [1..3] intensities (Q16)
  bool position;      // [4..6] eye position (Q24)
};

constexpr std::int64_t attribute(const screen_vertex& v, const attribute_set& s, int k) {
  if (k == 0) return static_cast<std::int64_t>(v.z);
  if (s.rgb) return v.rgb[k - 1];
  if (k <= 3) return k == 1 ? v.n.x : (k == 2 ? v.n.y : v.n.z);
  return v.p[k - 4];
}

// One edge of a chain, positioned at a row.
struct edge_walk {
  std::int64_t q, r, den, sq, sr;  // q = ceil((X - 8) / 16) exactly, X the crossing in 1/16 px; r its error term
  std::int64_t x, dx;              // crossing in Q32 pixels (for interpolation only)
  std::int64_t a[max_attributes], da[max_attributes];
  std::int32_t y_end;
};

namespace detail {
// An edge's exact crossing, stepped row by row (the coverage part of edge_walk).
struct edge_cover {
  std::int64_t q, r, den, sq, sr;
};

[[gnu::always_inline]] inline void cover_start(edge_cover& e, const screen_vertex& va, const screen_vertex& vb,
                                               std::int32_t yc) {
  const std::int64_t dy = std::int64_t{vb.y} - va.y;  // > 0
  const std::int64_t dxs = std::int64_t{vb.x} - va.x;
  e.den = dy * subpixel_one;
  // ceil(n / den) = floor((n + den - 1) / den): tracked as a floor so that
  // each row adds sq or sq + 1 to the first pixel
  const std::int64_t n = (std::int64_t{va.x} - sample_offset) * dy + (std::int64_t{yc} - va.y) * dxs + e.den - 1;
  e.q = div_floor(n, e.den);
  e.r = n - e.q * e.den;
  const std::int64_t step = dxs * subpixel_one;
  e.sq = div_floor(step, e.den);
  e.sr = step - e.sq * e.den;
}

}  // namespace detail

// The exact crossing only (coverage): two divisions.
inline void edge_start_coverage(edge_walk& e, const screen_vertex& va, const screen_vertex& vb, std::int32_t yc) {
  detail::edge_cover c{};
  detail::cover_start(c, va, vb, yc);
  e.q = c.q;
  e.r = c.r;
  e.den = c.den;
  e.sq = c.sq;
  e.sr = c.sr;
  e.y_end = vb.y;
}

// The crossing, and the crossing in Q32 pixels and the attributes stepped
// down the edge (polygons with more than three vertices interpolate between
// their two crossings).
inline void edge_start(edge_walk& e, const screen_vertex& va, const screen_vertex& vb, std::int32_t yc,
                       const attribute_set& s) {
  edge_start_coverage(e, va, vb, yc);
  const std::int64_t dy = std::int64_t{vb.y} - va.y;
  const std::int64_t dxs = std::int64_t{vb.x} - va.x;
  const std::int64_t ty = std::int64_t{yc} - va.y;
  e.x = (std::int64_t{va.x} << (32 - subpixel_bits)) + mul_div_round(dxs << (32 - subpixel_bits), ty, dy);
  e.dx = mul_div_round(dxs, std::int64_t{1} << 32, dy);
  for (int k = 0; k < s.count; ++k) {
    const std::int64_t a0 = attribute(va, s, k) << edge_extra_bits;
    const std::int64_t d = (attribute(vb, s, k) << edge_extra_bits) - a0;
    e.a[k] = a0 + mul_div_round(d, ty, dy);
    e.da[k] = mul_div_round(d, subpixel_one, dy);
  }
}

template <int K>
inline void edge_step(edge_walk& e) {
  e.q += e.sq;
  e.r += e.sr;
  if (e.r >= e.den) { e.r -= e.den; ++e.q; }
  e.x += e.dx;
  for (int k = 0; k < K; ++k) e.a[k] += e.da[k];
}

// The first pixel whose centre is at or right of the crossing.
constexpr std::int64_t edge_first_pixel(const edge_walk& e) { return e.q; }

struct raster_context {
  const scene* sc;
  band_target target;
  frame_stats* stats;
};

// Per-pixel steps in the inner loops' own formats, derived from the
// gradients once per triangle (or once per span of a longer polygon).
struct span_steps {
  std::int32_t dz;     // depth, Q15
  std::int32_t dc[3];  // intensities, Q(span_bits)
};

template <features F, int K>
constexpr span_steps inner_steps(const std::int64_t* g, bool rgb) {
  span_steps st{};
  st.dz = static_cast<std::int32_t>(clamp_i64(shift_right_round(g[0], edge_extra_bits + 16 - depth_span_bits), INT32_MIN / 2, INT32_MAX / 2));
  if (K >= 4 && rgb) {
    constexpr int down = edge_extra_bits + intensity_bits - F.span_bits;
    for (int k = 0; k < 3; ++k)
      st.dc[k] = static_cast<std::int32_t>(clamp_i64(shift_right_round(g[1 + k], down), INT32_MIN / 2, INT32_MAX / 2));
  }
  return st;
}

namespace detail {

// The Gouraud inner loop for RGB565, no clamping (z, r, g, b carry their
// rounding offsets): when a span has
// two or more pixels its values stay inside 0..255 (they are convex
// combinations of in-range values, off by at most the step rounding, 0.5 of
// 2^-16 LSB per pixel, far below the half LSB of headroom the rounding
// offset leaves); a single-pixel span is clamped by the caller.
template <features F>
inline std::uint64_t gouraud_span_565(const band_target& t, int row, int xa, int xb, std::int64_t z, std::int32_t r,
                                      std::int32_t g, std::int32_t b, const span_steps& st) {
  constexpr int sb = F.span_bits;
  auto* px = static_cast<std::uint16_t*>(t.color) + row * t.stride;
  std::uint16_t* zrow = t.depth + row * t.stride;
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

template <features F>
inline void shade_span(const raster_context& ctx, const polygon_record& pr, const attribute_set& s, int row,
                       std::int64_t x0, std::int64_t x1, const std::int64_t* a_first, const std::int64_t* da,
                       const span_steps& steps) {
  const band_target& t = ctx.target;
  std::uint16_t* zrow = t.depth + row * t.stride;
  const bool dither = ctx.sc->out.dither;
  std::uint64_t written = 0;
  const auto xa = static_cast<int>(x0), xb = static_cast<int>(x1);
  // depth along the span in 64 bits: Q15 of 0..65535 nearly fills 31 bits, and
  // the step after the last pixel (or a value just past far) must not overflow
  std::int64_t z = shift_right_round(a_first[0], edge_extra_bits + 16 - depth_span_bits);
  const std::int64_t dz = steps.dz;
  auto depth_pass = [&](int x) -> bool {
    if constexpr (F.depth_test) {
      const auto z16 = static_cast<int>(clamp_i64((z + (1 << (depth_span_bits - 1))) >> depth_span_bits, 0, 65535));
      if (z16 >= zrow[x]) return false;  // nearer wins; ties keep what was drawn first
      zrow[x] = static_cast<std::uint16_t>(z16);
    }
    return true;
  };
  if (pr.mode == shading::flat || (!F.gouraud && !F.phong)) {
    const int r = clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[0], intensity_bits)));
    const int g = clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[1], intensity_bits)));
    const int b = clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[2], intensity_bits)));
    for (int x = xa; x <= xb; ++x, z += dz) {
      if (!depth_pass(x)) continue;
      store_pixel<F>(t, x, row, r, g, b, dither);
      ++written;
    }
  } else if (s.rgb) {
    if constexpr (F.gouraud || F.screen_polygons || F.phong) {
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
        if (in_range) {
          ctx.stats->pixels_shaded += gouraud_span_565<F>(t, row, xa, xb, z + (1 << (depth_span_bits - 1)), c[0] + half,
                                                          c[1] + half, c[2] + half, steps);
          return;
        }
      }
      for (int x = xa; x <= xb; ++x, z += dz, c[0] += dc[0], c[1] += dc[1], c[2] += dc[2]) {  // clamping path
        if (!depth_pass(x)) continue;
        store_pixel<F>(t, x, row, clamp_u8((c[0] + half) >> sb), clamp_u8((c[1] + half) >> sb),
                       clamp_u8((c[2] + half) >> sb), dither);
        ++written;
      }
    }
  } else {
    if constexpr (F.phong) {
      const scene& sc = *ctx.sc;
      const material& mat = sc.materials[pr.material];
      std::int64_t n[3] = {a_first[1], a_first[2], a_first[3]};
      std::int64_t p[3] = {0, 0, 0};
      const bool pos = s.position;
      if (pos) for (int k = 0; k < 3; ++k) p[k] = a_first[4 + k];
      const int sign = pr.back_face ? -1 : 1;
      for (int x = xa; x <= xb; ++x, z += dz) {
        if (depth_pass(x)) {
          // renormalise the interpolated normal: 1/sqrt by table and Newton, no division
          const vec3_q30 m{static_cast<std::int32_t>(shift_right_round(n[0], edge_extra_bits)),
                           static_cast<std::int32_t>(shift_right_round(n[1], edge_extra_bits)),
                           static_cast<std::int32_t>(shift_right_round(n[2], edge_extra_bits))};
          const std::int64_t l2 = dot_q60(m, m);
          const std::int64_t inv = rsqrt_fixed<60, 30, F.renormalise_newton>(static_cast<std::uint64_t>(l2));
          const vec3_q30 u{static_cast<std::int32_t>(sign * shift_right_round(m.x * inv, 30)),
                           static_cast<std::int32_t>(sign * shift_right_round(m.y * inv, 30)),
                           static_cast<std::int32_t>(sign * shift_right_round(m.z * inv, 30))};
          std::int64_t pq[3];
          for (int k = 0; k < 3; ++k) pq[k] = shift_right_round(p[k], edge_extra_bits);
          const bool poly = pr.object >= sc.object_count;
          const rgb_q16 c = illuminate<F>(sc, poly ? sc.polygon_lights : sc.lights, sc.light_count, mat, u, pq);
          store_pixel<F>(t, x, row, clamp_u8(static_cast<int>(shift_right_round(c.c[0], intensity_bits))),
                         clamp_u8(static_cast<int>(shift_right_round(c.c[1], intensity_bits))),
                         clamp_u8(static_cast<int>(shift_right_round(c.c[2], intensity_bits))), dither);
          ++written;
        }
        n[0] += da[1]; n[1] += da[2]; n[2] += da[3];
        if (pos) { p[0] += da[4]; p[1] += da[5]; p[2] += da[6]; }
      }
    }
  }
  ctx.stats->pixels_shaded += written;
}

}  // namespace detail

constexpr attribute_set attributes_for(const polygon_record& pr, const scene& sc, const features& f) {
  attribute_set s{1, false, false};
  if (pr.mode == shading::gouraud || (pr.mode == shading::phong && !pr.lit)) { s.rgb = true; s.count = 4; }
  else if (pr.mode == shading::phong) {
    s.count = 4;  // [1..3] normal (Q30)
    bool need_pos = false;
    if (f.local_viewer && sc.cam.local_viewer) need_pos = true;
    if (f.point)
      for (std::uint32_t i = 0; i < sc.light_count; ++i) need_pos = need_pos || sc.lights[i].kind == light_kind::point;
    if (need_pos) { s.position = true; s.count = 7; }
  }
  return s;
}

// Scan-converts one convex polygon (vertices in either winding, no two
// consecutive equal, non-zero area) into the band. Returns pixels covered.
template <features F, int K>
inline std::uint64_t raster_convex(const raster_context& ctx, const polygon_record& pr, const attribute_set& s,
                                   const screen_vertex* const* v, std::uint32_t n, std::int64_t area2) {
  const band_target& t = ctx.target;
  std::uint32_t top = 0, bottom = 0;
  for (std::uint32_t i = 1; i < n; ++i) {
    if (v[i]->y < v[top]->y) top = i;
    if (v[i]->y > v[bottom]->y) bottom = i;
  }
  const std::int32_t ytop = v[top]->y, ybot = v[bottom]->y;
  std::int64_t row0 = div_ceil(std::int64_t{ytop} - sample_offset, subpixel_one);
  std::int64_t row1 = div_ceil(std::int64_t{ybot} - sample_offset, subpixel_one) - 1;
  if (row0 < t.y0) row0 = t.y0;
  if (row1 > t.y0 + t.lines - 1) row1 = t.y0 + t.lines - 1;
  if (row0 > row1) return 0;

  span_steps steps{};

  // area2 > 0 (clockwise on the y-down screen): walking forward from the top
  // vertex follows the right chain.
  const bool forward_is_right = area2 > 0;
  struct chain {
    std::uint32_t cur, next;
    int dir;
    bool started;
    edge_walk e;
  } left{top, top, forward_is_right ? -1 : 1, false, {}}, right{top, top, forward_is_right ? 1 : -1, false, {}};
  auto step_index = [n](std::uint32_t i, int dir) { return dir > 0 ? (i + 1 == n ? 0 : i + 1) : (i == 0 ? n - 1 : i - 1); };
  // Positions the chain on the edge whose y-range holds yc; false when it ran out.
  auto advance = [&](chain& ch, std::int32_t yc) -> bool {
    bool moved = !ch.started;
    if (!ch.started) { ch.next = step_index(ch.cur, ch.dir); ch.started = true; }
    while (v[ch.next]->y <= yc) {
      if (ch.next == bottom) return false;
      ch.cur = ch.next;
      ch.next = step_index(ch.cur, ch.dir);
      moved = true;
    }
    if (moved) {
      edge_start(ch.e, *v[ch.cur], *v[ch.next], yc, s);
    }
    return true;
  };

  std::uint64_t covered = 0;
  const std::int64_t x_max = t.width - 1;
  std::int64_t span_grad[max_attributes] = {};
  std::int64_t a_first[max_attributes] = {};
  for (std::int64_t row = row0; row <= row1; ++row) {
    const auto yc = sample_line(row);
    if (!advance(left, yc) || !advance(right, yc)) break;
    const std::int64_t il = edge_first_pixel(left.e);
    const std::int64_t ir = edge_first_pixel(right.e) - 1;
    std::int64_t x0 = il < 0 ? 0 : il;
    std::int64_t x1 = ir > x_max ? x_max : ir;
    if (x0 <= x1) {
      // (A_r - A_l) / (x_r - x_l): one reciprocal per span; the first pixel's
      // value is the convex combination A_l + (A_r - A_l) d / w, exact however
      // narrow the span (its gradient is huge when it covers a single pixel)
      const std::int64_t w = right.e.x - left.e.x;  // Q32 px, > 0 when a pixel is covered
      const std::int64_t d = ((x0 << 32) + (std::int64_t{1} << 31)) - left.e.x;  // Q32 px
      if (w > 0) {
        const int e = bit_width_u64(static_cast<std::uint64_t>(w));
        const std::int64_t inv = mul_div_round(std::int64_t{1} << 62, std::int64_t{1} << (e - 1), w);  // 2^(61+e)/w
        const std::int64_t frac = mul_shift_round(d, inv, 61 + e - 30);  // d / w, Q30
        for (int k = 0; k < K; ++k) {
          const std::int64_t delta = right.e.a[k] - left.e.a[k];
          span_grad[k] = mul_shift_round(delta, inv, 61 + e - 32);
          a_first[k] = left.e.a[k] + mul_shift_round(delta, frac, 30);
        }
      } else {
        for (int k = 0; k < K; ++k) { span_grad[k] = 0; a_first[k] = left.e.a[k]; }
      }
      const std::int64_t* g = span_grad;
      steps = inner_steps<F, K>(g, s.rgb);
      detail::shade_span<F>(ctx, pr, s, static_cast<int>(row - t.y0), x0, x1, a_first, g, steps);
      covered += static_cast<std::uint64_t>(x1 - x0 + 1);
    }
    edge_step<K>(left.e);
    edge_step<K>(right.e);
  }
  return covered;
}


namespace detail {

// one row down: the first pixel moves by sq or sq + 1; the carry is data
// (it alternates along a slanted edge), so no branch
[[gnu::always_inline]] inline std::int64_t cover_step(edge_cover& e) {
  e.r += e.sr;
  const std::int64_t c = e.r >= e.den ? 1 : 0;
  e.r -= e.den & -c;
  e.q += e.sq + c;
  return c;  // 1 when the first pixel moved by sq + 1
}

// One attribute's plane over the pixel grid (see raster_triangle).
struct plane {
  std::int64_t c, gx, gy;  // edge precision: 16 bits below the attribute's format
};

struct triangle_frame {
  std::int64_t dx1, dy1, dx2, dy2, cross, inv, sign, cabs;
  std::int32_t ax, ay;
};

// The frame of triangle (a, b, c) for plane_of; false when a vertex is 2^16
// (4096 px) or more from the origin, outside the bounds the planes are proved
// for. cross (twice the signed area, 1/256 px^2; > 0: b is right of a-c) may
// be 0, and then nothing else is set.
[[gnu::always_inline]] constexpr bool frame_of(const screen_vertex& a, const screen_vertex& b, const screen_vertex& c, triangle_frame& f) {
  constexpr std::int32_t lim = std::int32_t{1} << 16;
  auto small = [](std::int32_t q) { return q < lim && q > -lim; };
  if (!(small(a.x) && small(a.y) && small(b.x) && small(b.y) && small(c.x) && small(c.y))) return false;
  f = {std::int64_t{b.x} - a.x, std::int64_t{b.y} - a.y, std::int64_t{c.x} - a.x, std::int64_t{c.y} - a.y, 0, 0, 1, 0, a.x, a.y};
  f.cross = f.dx1 * f.dy2 - f.dx2 * f.dy1;
  if (f.cross == 0) return true;
  f.sign = f.cross < 0 ? -1 : 1;
  f.cabs = f.cross < 0 ? -f.cross : f.cross;
  f.inv = (std::int64_t{1} << 62) / f.cabs;
  return true;
}

// A gradient is n 2^20 / area2 per pixel (16 extra bits, 16 subpixels): below
// 2^44 exactly when |n| < 2^24 |area2|. Checked on n, before any product that
// a larger gradient would overflow.
constexpr bool gradient_fits(std::int64_t n, std::int64_t cabs) {
  const std::int64_t lim = cabs << 24;  // cabs < 2^35
  return n < lim && n > -lim;
}

[[gnu::always_inline]] constexpr plane plane_of(const triangle_frame& f, std::int64_t va, std::int64_t vb, std::int64_t vc, bool& ok) {
  constexpr int to_px = 62 - edge_extra_bits - subpixel_bits;
  const std::int64_t d1 = vb - va, d2 = vc - va;
  const std::int64_t nx = f.sign * (d1 * f.dy2 - d2 * f.dy1), ny = f.sign * (f.dx1 * d2 - f.dx2 * d1);  // < 2^53
  plane p{};
  if (!(gradient_fits(nx, f.cabs) && gradient_fits(ny, f.cabs))) {
    ok = false;
    return p;
  }
  p.gx = mul_shift_half_up(nx, f.inv, to_px);
  p.gy = mul_shift_half_up(ny, f.inv, to_px);
  // pixel (px, py) samples (16 px + 8, 16 py + 8)
  p.c = (va << edge_extra_bits) -
        ((p.gx * (std::int64_t{f.ax} - sample_offset) + p.gy * (std::int64_t{f.ay} - sample_offset) + subpixel_one / 2) >>
         subpixel_bits);
  return p;
}

// A triangle sorted by y (a top, b middle, c bottom) and the band's rows
// whose sample lines lie in [a.y, c.y); false when there are none.
struct triangle_rows {
  const screen_vertex *a, *b, *c;
  std::int64_t row0, row1;
};
[[gnu::always_inline]] constexpr bool rows_of(const screen_vertex* const* v, const band_target& t, triangle_rows& r) {
  std::uint32_t top = 0, bottom = 0;
  for (std::uint32_t i = 1; i < 3; ++i) {
    if (v[i]->y < v[top]->y) top = i;
    if (v[i]->y >= v[bottom]->y) bottom = i;
  }
  if (top == bottom) return false;
  r.a = v[top];
  r.b = v[3 - top - bottom];
  r.c = v[bottom];
  r.row0 = first_row_from(r.a->y);
  r.row1 = first_row_from(r.c->y) - 1;
  if (r.row0 < t.y0) r.row0 = t.y0;
  if (r.row1 > t.y0 + t.lines - 1) r.row1 = t.y0 + t.lines - 1;
  return r.row0 <= r.row1;
}

// A plane's value at a row's first pixel, in a span format with `down` fewer
// bits, rounded, plus the span loop's own rounding offset.
template <int Down>
constexpr std::int32_t span_value(std::int64_t v, std::int32_t offset) {
  return static_cast<std::int32_t>(((v + (std::int64_t{1} << (Down - 1))) >> Down) + offset);
}

}  // namespace detail

// The hot case as its own lean loop: a Gouraud or flat triangle into RGB565
// with the depth test, no dither. The same planes and exact edges as
// raster_triangle, with every value a named scalar so that it stays in
// registers. Returns false (nothing drawn) when the triangle is outside the
// plane bounds; the general path then takes it.
template <features F, bool Gouraud>
inline bool raster_triangle_565(const raster_context& ctx, const polygon_record& pr, const screen_vertex* const* v,
                                std::uint64_t& covered) {
  const band_target& t = ctx.target;
  covered = 0;
  detail::triangle_rows tr{};
  if (!detail::rows_of(v, t, tr)) return true;
  const screen_vertex& a = *tr.a;
  const screen_vertex& b = *tr.b;
  const screen_vertex& c = *tr.c;
  const std::int64_t row0 = tr.row0, row1 = tr.row1;

  detail::triangle_frame f{};
  if (!detail::frame_of(a, b, c, f)) return false;
  const std::int64_t cross = f.cross;
  if (cross == 0) return true;
  bool ok = true;
  const detail::plane pz = detail::plane_of(f, a.z, b.z, c.z, ok);
  detail::plane pr_{}, pg{}, pb{};
  if constexpr (Gouraud) {
    pr_ = detail::plane_of(f, a.rgb[0], b.rgb[0], c.rgb[0], ok);
    pg = detail::plane_of(f, a.rgb[1], b.rgb[1], c.rgb[1], ok);
    pb = detail::plane_of(f, a.rgb[2], b.rgb[2], c.rgb[2], ok);
  }
  if (!ok) return false;

  constexpr int zdown = edge_extra_bits + 16 - depth_span_bits;
  constexpr int cdown = edge_extra_bits + intensity_bits - F.span_bits;
  constexpr std::int32_t zhalf = std::int32_t{1} << (depth_span_bits - 1);
  constexpr std::int32_t chalf = std::int32_t{1} << (F.span_bits - 1);
  constexpr int sb = F.span_bits;
  const auto dz = static_cast<std::int32_t>(shift_right_round(pz.gx, zdown));
  const auto dr = static_cast<std::int32_t>(shift_right_round(pr_.gx, cdown));
  const auto dg = static_cast<std::int32_t>(shift_right_round(pg.gx, cdown));
  const auto db = static_cast<std::int32_t>(shift_right_round(pb.gx, cdown));
  lanes::steps ls;
  lanes::counter lane_count;
  // 8 lanes: the planes at the left crossing, stepped down the left edge
  // exactly. The crossing moves by sq or sq + 1 pixels a row, so the planes
  // there move by gy + gx sq, plus gx on a carry: the same integers as
  // c + gy row + gx x0 (modulo 2^64, and the values used are in range).
  // A row whose crossing is left of pixel 0 starts at pixel 0, gx (0 - q)
  // further (rare: the loop keeps only the value at the crossing).
  lanes::span_start lss{};
  lanes::u64x4 lv_gy{}, lv_gx{}, lv_left{};
  lanes::u64x4 lv_step[2] = {};  // without and with the carry: indexed, so kept in memory, not in registers
  auto u = [](std::int64_t q) { return static_cast<std::uint64_t>(q); };
  if constexpr (F.span_lanes > 1) {
    lanes::set_steps(ls, dz, dr, dg, db);
    lv_gy = lanes::u64x4{u(pz.gy), u(pr_.gy), u(pg.gy), u(pb.gy)};
    lv_gx = lanes::u64x4{u(pz.gx), u(pr_.gx), u(pg.gx), u(pb.gx)};
    const std::uint64_t zbias = (std::uint64_t{1} << (zdown - 1)) + (std::uint64_t{zhalf} << zdown);
    const std::uint64_t cbias = (std::uint64_t{1} << (cdown - 1)) + (std::uint64_t{chalf} << cdown);
    lss.bias = lanes::u64x4{zbias, cbias, cbias, cbias};
    lss.down = lanes::u64x4{zdown, cdown, cdown, cdown};
  }
  auto left_from = [&](const detail::edge_cover& e, std::int64_t row) __attribute__((always_inline)) {
    if constexpr (F.span_lanes > 1) {
      const lanes::u64x4 at0 = {u(pz.c), u(pr_.c), u(pg.c), u(pb.c)};
      lv_left = at0 + lv_gy * u(row) + lv_gx * u(e.q);
      lv_step[0] = lv_gy + lv_gx * u(e.sq);
      lv_step[1] = lv_step[0] + lv_gx;
    }
  };
  [[maybe_unused]] constexpr bool swap = F.format == pixel_format::rgb565_be && std::endian::native == std::endian::little;
  std::uint16_t flat_pixel = 0;
  if constexpr (!Gouraud)
    flat_pixel = target_order<F>(pack_rgb565(clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[0], intensity_bits))),
                                             clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[1], intensity_bits))),
                                             clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[2], intensity_bits)))));

  // The long edge a-c and the short chain's current edge (a-b above the
  // middle vertex, b-c from it down), each a value of its own so that they
  // stay in registers. Rows above b and rows from b down are two loops, and
  // which side the long edge is on (left when b is right of a-c) is a
  // template parameter: the row loop chooses nothing at run time.
  const std::int32_t width = t.width;
  const std::ptrdiff_t stride = t.stride;
  const std::int64_t x_max = width - 1;
  // the last row whose sample line is above b
  const std::int64_t row_b = first_row_from(b.y) - 1;
  detail::edge_cover lng{}, sht{};
  detail::cover_start(lng, a, c, sample_line(row0));
  if (row0 <= row_b) detail::cover_start(sht, a, b, sample_line(row0));
  else detail::cover_start(sht, b, c, sample_line(row0));

  std::int64_t vz = pz.c + pz.gy * row0, vr = pr_.c + pr_.gy * row0, vg = pg.c + pg.gy * row0, vb = pb.c + pb.gy * row0;
  std::uint64_t cov = 0, written = 0;
  auto* color = static_cast<std::uint16_t*>(t.color) + (row0 - t.y0) * stride;
  std::uint16_t* depth = t.depth + (row0 - t.y0) * stride;
  auto one_row = [&](detail::edge_cover& le, detail::edge_cover& re) __attribute__((always_inline)) {
    const std::int64_t lq = le.q, rq = re.q;
    const std::int64_t x0 = lq < 0 ? 0 : lq;
    const std::int64_t x1 = rq - 1 > x_max ? x_max : rq - 1;
    if (x0 <= x1) {
      cov += static_cast<std::uint64_t>(x1 - x0 + 1);
      if constexpr (F.span_lanes > 1) {
        lanes::u64x4 at_x0 = lv_left;
        if (lq < 0) at_x0 -= lv_gx * u(lq);
        lanes::span<sb, depth_span_bits, Gouraud, swap>(color, depth, static_cast<int>(x0), static_cast<int>(x1 - x0 + 1),
                                                        at_x0, lss, ls, flat_pixel, width, lane_count);
      } else if constexpr (Gouraud) {
        const std::int32_t z = detail::span_value<zdown>(vz + pz.gx * x0, zhalf);
        // unsigned: the step after the last pixel may leave the range (it wraps, unread)
        auto zu = static_cast<std::uint32_t>(z);
        auto r = static_cast<std::uint32_t>(detail::span_value<cdown>(vr + pr_.gx * x0, chalf));
        auto g = static_cast<std::uint32_t>(detail::span_value<cdown>(vg + pg.gx * x0, chalf));
        auto bl = static_cast<std::uint32_t>(detail::span_value<cdown>(vb + pb.gx * x0, chalf));
        for (auto x = static_cast<int>(x0); x <= static_cast<int>(x1); ++x) {
          const auto z16 = static_cast<std::uint16_t>(zu >> depth_span_bits);
          if (z16 < depth[x]) {
            depth[x] = z16;
            color[x] = target_order<F>(pack_rgb565(static_cast<int>(r >> sb), static_cast<int>(g >> sb),
                                                   static_cast<int>(bl >> sb)));
            ++written;
          }
          zu += static_cast<std::uint32_t>(dz);
          r += static_cast<std::uint32_t>(dr);
          g += static_cast<std::uint32_t>(dg);
          bl += static_cast<std::uint32_t>(db);
        }
      } else {
        auto zu = static_cast<std::uint32_t>(detail::span_value<zdown>(vz + pz.gx * x0, zhalf));
        for (auto x = static_cast<int>(x0); x <= static_cast<int>(x1); ++x, zu += static_cast<std::uint32_t>(dz)) {
          const auto z16 = static_cast<std::uint16_t>(zu >> depth_span_bits);
          if (z16 < depth[x]) { depth[x] = z16; color[x] = flat_pixel; ++written; }
        }
      }
    }
    color += stride;
    depth += stride;
    const std::int64_t carry = detail::cover_step(le);
    detail::cover_step(re);
    if constexpr (F.span_lanes > 1) {
      lv_left += lv_step[carry];
    } else {
      vz += pz.gy;
      if constexpr (Gouraud) { vr += pr_.gy; vg += pg.gy; vb += pb.gy; }
    }
  };
  auto walk = [&]<bool LongLeft>() __attribute__((always_inline)) {
    std::int64_t row = row0;
    left_from(LongLeft ? lng : sht, row0);
    for (const std::int64_t upper_end = row_b < row1 ? row_b : row1; row <= upper_end; ++row) {
      if constexpr (LongLeft) one_row(lng, sht); else one_row(sht, lng);
    }
    if (row > row1) return;
    if (row != row0) {
      detail::cover_start(sht, b, c, sample_line(row));
      if constexpr (!LongLeft) left_from(sht, row);
    }
    for (; row <= row1; ++row) {
      if constexpr (LongLeft) one_row(lng, sht); else one_row(sht, lng);
    }
  };
  if (cross > 0) walk.template operator()<true>(); else walk.template operator()<false>();
  if constexpr (F.span_lanes > 1) written += lane_count.sum();
  ctx.stats->pixels_shaded += written;
  covered = cov;
  return true;
}

// A triangle: each attribute is a plane over the pixel grid, set up once with
// one reciprocal of the triangle's area,
//
//   A(px, py) = c + gx px + gy py   (pixel centre (px, py), edge precision)
//
// so a row's first pixel is c + gy row + gx x0: exact to the plane's rounding
// at every row however long the triangle (nothing accumulates down an edge),
// and the span steps are gx. Coverage comes from the edges' exact crossings.
//
// Bounds for this path (else the triangle goes to raster_convex): vertex
// coordinates below 2^16 (4096 px) in magnitude, so differences are below
// 2^17 and the doubled area below 2^35; attributes below 2^35 (depth raw
// 2^32, intensities Q16 2^24, normals Q30, positions Q24 below 2^33). Then
// the numerators d1 dy2 - d2 dy1 stay below 2^53, and the gradients are
// checked below 2^44 per pixel, so c (< 2^61), c + gy row and gx x0 (rows and
// columns below 2^12) fit int64. inv = 2^62 / |area2| has at least 27
// significant bits; a gradient's relative error 2^-27 over the triangle
// moves a value by less than 2^-8 of its unit, and the values at covered
// pixel centres, convex combinations of the vertex values, stay in range.
template <features F, int K>
inline std::uint64_t raster_triangle(const raster_context& ctx, const polygon_record& pr, const attribute_set& s,
                                     const screen_vertex* const* v) {
  const band_target& t = ctx.target;
  detail::triangle_rows tr{};
  if (!detail::rows_of(v, t, tr)) return 0;
  const screen_vertex& a = *tr.a;
  const screen_vertex& b = *tr.b;
  const screen_vertex& c = *tr.c;
  const std::int64_t row0 = tr.row0, row1 = tr.row1;

  detail::triangle_frame f{};
  bool plane_ok = detail::frame_of(a, b, c, f) && f.cross != 0;
  const std::int64_t cross = f.cross;
  // shade_span reads the slots its attribute set names, up to max_attributes
  std::int64_t gx[max_attributes] = {}, gy[K], c0[K];
  for (int k = 0; k < K && plane_ok; ++k) {
    const detail::plane p = detail::plane_of(f, attribute(a, s, k), attribute(b, s, k), attribute(c, s, k), plane_ok);
    gx[k] = p.gx;
    gy[k] = p.gy;
    c0[k] = p.c;
  }
  if (!plane_ok) return raster_convex<F, K>(ctx, pr, s, v, 3, cross3(*v[0], *v[1], *v[2]));
  const span_steps steps = inner_steps<F, K>(gx, s.rgb);

  const bool mid_right = cross > 0;
  detail::edge_cover le{}, re{};
  const auto yc0 = sample_line(row0);
  // left chain: a-c when the middle vertex is on the right, else a-b then b-c
  bool left_upper = !mid_right && yc0 < b.y;
  bool right_upper = mid_right && yc0 < b.y;
  if (mid_right) detail::cover_start(le, a, c, yc0);
  else if (left_upper) detail::cover_start(le, a, b, yc0);
  else detail::cover_start(le, b, c, yc0);
  if (!mid_right) detail::cover_start(re, a, c, yc0);
  else if (right_upper) detail::cover_start(re, a, b, yc0);
  else detail::cover_start(re, b, c, yc0);

  std::int64_t rowv[K];
  for (int k = 0; k < K; ++k) rowv[k] = c0[k] + gy[k] * row0;
  std::uint64_t covered = 0, written = 0;
  const std::int64_t x_max = t.width - 1;
  const bool no_dither = !(F.dither && ctx.sc->out.dither);
  const bool fast565 = is_rgb565(F.format) && F.depth_test && F.span_bits >= 16 && K == 4 && s.rgb && no_dither;
  // flat: one packed value for the whole polygon, only depth along the span
  const bool flat565 = is_rgb565(F.format) && F.depth_test && K == 1 && pr.mode == shading::flat && no_dither;
  const std::uint16_t flat_pixel = target_order<F>(pack_rgb565(
      clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[0], intensity_bits))),
      clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[1], intensity_bits))),
      clamp_u8(static_cast<int>(shift_right_round(pr.flat.c[2], intensity_bits)))));
  constexpr std::int64_t zhalf = std::int64_t{1} << (depth_span_bits - 1);
  constexpr int zdown = edge_extra_bits + 16 - depth_span_bits;
  for (std::int64_t row = row0; row <= row1; ++row) {
    const auto yc = sample_line(row);
    if (left_upper && yc >= b.y) { left_upper = false; detail::cover_start(le, b, c, yc); }
    if (right_upper && yc >= b.y) { right_upper = false; detail::cover_start(re, b, c, yc); }
    const std::int64_t il = le.q, ir = re.q - 1;
    const std::int64_t x0 = il < 0 ? 0 : il;
    const std::int64_t x1 = ir > x_max ? x_max : ir;
    if (x0 <= x1) {
      std::int64_t first[max_attributes] = {};
      for (int k = 0; k < K; ++k) first[k] = rowv[k] + gx[k] * x0;
      const int r = static_cast<int>(row - t.y0);
      if (fast565) {
        if constexpr (K == 4) {  // fast565 holds only then; the other instantiations have no first[1..3]
          constexpr int down = edge_extra_bits + intensity_bits - F.span_bits;
          constexpr std::int64_t half = std::int64_t{1} << (F.span_bits - 1);
          const std::int64_t z = ((first[0] + (std::int64_t{1} << (zdown - 1))) >> zdown) + zhalf;
          const std::int64_t cr = ((first[1] + (std::int64_t{1} << (down - 1))) >> down) + half;
          const std::int64_t cg = ((first[2] + (std::int64_t{1} << (down - 1))) >> down) + half;
          const std::int64_t cb = ((first[3] + (std::int64_t{1} << (down - 1))) >> down) + half;
          written += detail::gouraud_span_565<F>(t, r, static_cast<int>(x0), static_cast<int>(x1), z,
                                                 static_cast<std::int32_t>(cr), static_cast<std::int32_t>(cg),
                                                 static_cast<std::int32_t>(cb), steps);
        }
      } else if (flat565) {
        std::int64_t zz = ((first[0] + (std::int64_t{1} << (zdown - 1))) >> zdown) + zhalf;
        auto* px = static_cast<std::uint16_t*>(t.color) + r * t.stride;
        std::uint16_t* zrow = t.depth + r * t.stride;
        for (auto x = static_cast<int>(x0); x <= static_cast<int>(x1); ++x, zz += steps.dz) {
          const auto z16 = static_cast<std::uint16_t>(zz >> depth_span_bits);
          if (z16 < zrow[x]) { zrow[x] = z16; px[x] = flat_pixel; ++written; }
        }
      } else {
        detail::shade_span<F>(ctx, pr, s, r, x0, x1, first, gx, steps);
      }
      covered += static_cast<std::uint64_t>(x1 - x0 + 1);
    }
    for (int k = 0; k < K; ++k) rowv[k] += gy[k];
    // step both edges; the carries are data (they alternate along a slanted
    // edge), so no branches here
    detail::cover_step(le);
    detail::cover_step(re);
  }
  ctx.stats->pixels_shaded += written;
  return covered;
}

// The lean RGB565 loop for a triangle whose target and mode it serves (a
// Gouraud or flat polygon interpolates exactly the intensities, or only the
// depth, that it steps); false when it did not draw the triangle.
template <features F>
inline bool raster_triangle_lean(const raster_context& ctx, const polygon_record& pr, const screen_vertex* const* v,
                                 std::uint64_t& covered) {
  if constexpr (is_rgb565(F.format) && F.depth_test && F.span_bits >= 16) {
    if (!(F.dither && ctx.sc->out.dither)) {
      if (pr.mode == shading::gouraud) return raster_triangle_565<F, true>(ctx, pr, v, covered);
      if (pr.mode == shading::flat) return raster_triangle_565<F, false>(ctx, pr, v, covered);
    }
  }
  return false;
}

// A convex polygon on the general paths, by what it interpolates.
template <features F>
inline std::uint64_t raster_convex_general(const raster_context& ctx, const polygon_record& pr,
                                           const screen_vertex* const* v, std::uint32_t n, std::int64_t area2) {
  const attribute_set s = attributes_for(pr, *ctx.sc, F);
  if (n == 3) {
    if (s.count == 1) return raster_triangle<F, 1>(ctx, pr, s, v);
    if constexpr (F.phong && (F.point || F.local_viewer)) {
      if (s.count == 7) return raster_triangle<F, 7>(ctx, pr, s, v);
    }
    return raster_triangle<F, 4>(ctx, pr, s, v);
  }
  if (s.count == 1) return raster_convex<F, 1>(ctx, pr, s, v, n, area2);
  if constexpr (F.phong && (F.point || F.local_viewer)) {
    if (s.count == 7) return raster_convex<F, 7>(ctx, pr, s, v, n, area2);
  }
  return raster_convex<F, 4>(ctx, pr, s, v, n, area2);
}

template <features F>
inline std::uint64_t raster_convex_any(const raster_context& ctx, const polygon_record& pr,
                                       const screen_vertex* const* v, std::uint32_t n, std::int64_t area2) {
  if (std::uint64_t covered = 0; n == 3 && raster_triangle_lean<F>(ctx, pr, v, covered)) return covered;
  return raster_convex_general<F>(ctx, pr, v, n, area2);
}

// Any simple polygon: convex ones directly; one that snapping made concave
// is cut into triangles by ear clipping (the reference cuts it the same way).
template <features F>
inline std::uint64_t raster_polygon(const raster_context& ctx, const polygon_record& pr, const screen_vertex* sv) {
  if (pr.count == 3) {
    // a triangle is convex; repeated vertices leave it without area
    const screen_vertex* t[3] = {&sv[pr.first_vertex], &sv[pr.first_vertex + 1], &sv[pr.first_vertex + 2]};
    if (std::uint64_t covered = 0; raster_triangle_lean<F>(ctx, pr, t, covered)) return covered;  // takes zero area itself
    const std::int64_t a2 = cross3(*t[0], *t[1], *t[2]);
    return a2 == 0 ? 0 : raster_convex_general<F>(ctx, pr, t, 3, a2);
  }
  const screen_vertex* v[max_polygon_vertices];
  std::uint32_t n = 0;
  for (std::uint32_t i = 0; i < pr.count && n < max_polygon_vertices; ++i) {
    const screen_vertex* p = &sv[pr.first_vertex + i];
    if (n > 0 && p->x == v[n - 1]->x && p->y == v[n - 1]->y) continue;
    v[n++] = p;
  }
  while (n > 1 && v[0]->x == v[n - 1]->x && v[0]->y == v[n - 1]->y) --n;
  if (n < 3) return 0;
  std::int64_t area2 = 0;
  for (std::uint32_t i = 0, j = n - 1; i < n; j = i++) {
    const screen_vertex& p = *v[j];
    const screen_vertex& q = *v[i];
    area2 += std::int64_t{p.x} * q.y - std::int64_t{q.x} * p.y;
  }
  if (area2 == 0) return 0;
  bool convex = true;
  for (std::uint32_t i = 0; i < n && convex; ++i) {
    const std::uint32_t i1 = i + 1 < n ? i + 1 : i + 1 - n, i2 = i + 2 < n ? i + 2 : i + 2 - n;
    const std::int64_t c = cross3(*v[i], *v[i1], *v[i2]);
    if ((area2 > 0 && c < 0) || (area2 < 0 && c > 0)) convex = false;
  }
  if (convex) return raster_convex_any<F>(ctx, pr, v, n, area2);
  std::uint64_t covered = 0;
  while (n > 3) {
    bool cut = false;
    for (std::uint32_t i = 0; i < n && !cut; ++i) {
      const screen_vertex* a = v[(i + n - 1) % n];
      const screen_vertex* b = v[i];
      const screen_vertex* c = v[(i + 1) % n];
      const std::int64_t cr = cross3(*a, *b, *c);
      if ((area2 > 0) ? cr <= 0 : cr >= 0) continue;
      bool empty = true;
      for (std::uint32_t j = 0; j < n && empty; ++j) {
        const screen_vertex* p = v[j];
        if (p == a || p == b || p == c) continue;
        const std::int64_t c1 = cross3(*a, *b, *p), c2 = cross3(*b, *c, *p), c3 = cross3(*c, *a, *p);
        if (area2 > 0 ? (c1 >= 0 && c2 >= 0 && c3 >= 0) : (c1 <= 0 && c2 <= 0 && c3 <= 0)) empty = false;
      }
      if (!empty) continue;
      const screen_vertex* tri[3] = {a, b, c};
      covered += raster_convex_any<F>(ctx, pr, tri, 3, cr);
      for (std::uint32_t j = i; j + 1 < n; ++j) v[j] = v[j + 1];
      --n;
      cut = true;
    }
    if (!cut) return covered;  // not simple: stop rather than draw twice
  }
  const std::int64_t cr = cross3(*v[0], *v[1], *v[2]);
  if (cr != 0) covered += raster_convex_any<F>(ctx, pr, v, 3, cr);
  return covered;
}

}  // namespace scanshade::core
