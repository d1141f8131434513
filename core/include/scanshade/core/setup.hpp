// Set-up: once per polygon per frame, everything the raster stage needs that
// costs a division or a wide product, stored in caller memory (one
// polygon_setup per polygon record): the kernel that draws the polygon, its
// rows, and either a triangle's planes and exact edges or a convex polygon's
// edge chains. A band's walker only advances the stored edges to its first
// row (cover_jump, edge_jump: O(1) per edge, exact) and steps.
//
// Coverage is exact: the crossing of an edge with a row's sample line is an
// integer quotient and remainder (no rounding), so the top-left rule holds on
// the snapped vertices and polygons sharing an edge cover each pixel once.
//
// A triangle's attributes are planes over the pixel grid, set up with one
// reciprocal of its area,
//
//   A(px, py) = c + gx px + gy py   (pixel centre (px, py), edge precision)
//
// Any other convex polygon keeps the seed's scan-line interpolation: the
// attributes are stepped down the left and right edges (A' = A + dA per scan
// line) and each span interpolates between its two crossings,
//
//   I_p = (x_5 - x_p)/(x_5 - x_4) I_4 + (x_p - x_4)/(x_5 - x_4) I_5
#pragma once

#include <cstdint>
#include <type_traits>

#include "scanshade/core/features.hpp"
#include "scanshade/core/frame.hpp"
#include "scanshade/core/illumination.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/core/span_phong_fast.hpp"
#include "scanshade/core/vertex.hpp"
#include "scanshade/core/wide.hpp"

namespace scanshade::core {

inline constexpr int edge_extra_bits = 16;  // attributes down edges carry 16 bits below their own format
inline constexpr int max_attributes = 7;
inline constexpr int depth_span_bits = 15;  // depth along spans: Q15 in int32, 0..65535
static_assert(fast_plane_extra_bits == edge_extra_bits);

// Which attributes a polygon interpolates.
struct attribute_set {
  std::uint8_t count;  // 1 + ...
  bool rgb;           // [1..3] intensities (Q16)
  bool position;      // [4..6] eye position (Q24)
};

constexpr std::int64_t attribute(const screen_vertex& v, const attribute_set& s, int k) {
  if (k == 0) return static_cast<std::int64_t>(v.z);
  // k is 1..3 for intensities, 1..3 then 4..6 for normals and positions; the
  // explicit ranges also tell GCC so (its -Warray-bounds cannot see it in the
  // sanitize build)
  if (s.rgb) return k >= 1 && k <= 3 ? v.rgb[k - 1] : 0;
  if (k <= 3) return k == 1 ? v.n.x : (k == 2 ? v.n.y : v.n.z);
  return k <= 6 ? v.p[k - 4] : 0;
}

// (A mode that f excludes gets depth only: no kernel of f reads more.)
constexpr attribute_set attributes_for(const polygon_record& pr, const scene& sc, const features& f) {
  attribute_set s{1, false, false};
  if (pr.mode == shading::gouraud || (pr.mode == shading::phong && !pr.lit)) {
    if (f.gouraud) { s.rgb = true; s.count = 4; }
  } else if (pr.mode == shading::phong && f.phong) {
    s.count = 4;  // [1..3] normal (Q30)
    bool need_pos = false;
    if (f.local_viewer && sc.cam.local_viewer) need_pos = true;
    if (f.point)
      for (std::uint32_t i = 0; i < sc.light_count; ++i) need_pos = need_pos || sc.lights[i].kind == light_kind::point;
    if (need_pos) { s.position = true; s.count = 7; }
  }
  return s;
}

// attribute() in set F: without Phong, attributes_for gives only depth and
// intensities, read in place (no call a corner and attribute at -Os)
template <features F>
[[gnu::always_inline]] constexpr std::int64_t attribute_of(const screen_vertex& v, const attribute_set& s, int k) {
  if constexpr (!F.phong) return k == 0 ? static_cast<std::int64_t>(v.z) : (k >= 1 && k <= 3 ? v.rgb[k - 1] : 0);
  else return attribute(v, s, k);
}

// The most attributes a polygon of set f interpolates (attributes_for).
constexpr int max_attributes_of(const features& f) {
  return f.phong && (f.point || f.local_viewer) ? 7 : (f.gouraud || f.phong ? 4 : 1);
}

// An edge's exact crossing, stepped row by row: q = ceil((X - 8) / 16), X
// the crossing in 1/16 px, tracked as a floor with remainder r so that each
// row adds sq or sq + 1 to the first pixel.
//
// The state fits 32 bits: the corners lie within 2^screen_coordinate_bits
// (1/16 px) of the origin, so |dx|, dy < 2^(screen_coordinate_bits + 1) and
// den = 16 dy, |16 dx| < 2^edge_cover_bits; then |sq| <= |16 dx|,
// 0 <= r, sr < den, a step's r + sr < 2^(edge_cover_bits + 1), and q is a
// pixel column, |q| <= 2^(screen_coordinate_bits - subpixel_bits) + 1. Only
// the start's numerator (a product of two coordinates) and a jump of k rows
// need 64 bits. It is stored in the target's word (edge_word): 32 bits on a
// 32-bit target (half the memory, single-word steps), 64 on a 64-bit one
// (no widening where the walkers mix it with 64-bit attributes); the same
// integers either way.
inline constexpr int edge_cover_bits = screen_coordinate_bits + 1 + subpixel_bits;
static_assert(edge_cover_bits == 24 && edge_cover_bits + 1 < 31, "an edge's step state fits int32");
using edge_word = std::conditional_t<(sizeof(void*) < 8), std::int32_t, std::int64_t>;
struct edge_cover {
  edge_word q, r, den, sq, sr;
};
// d = s, member by member in a build for size (GCC -Os on a Cortex-M0+
// copies the 20-byte value with a memcpy call, and clears one, edge_cover{},
// with a memset call); elsewhere the plain copy (on x86-64 two vector moves:
// member by member cost the host 0.4% of a Gouraud frame)
constexpr void copy_cover(edge_cover& d, const edge_cover& s) {
#if defined(__OPTIMIZE_SIZE__)
  d.q = s.q;
  d.r = s.r;
  d.den = s.den;
  d.sq = s.sq;
  d.sr = s.sr;
#else
  d = s;
#endif
}

SCANSHADE_HOT inline void cover_start(edge_cover& e, const screen_vertex& va, const screen_vertex& vb,
                                               std::int32_t yc) {
  const edge_word dy = edge_word{vb.y} - va.y;  // > 0
  const edge_word dxs = edge_word{vb.x} - va.x;
  e.den = dy * subpixel_one;
  // ceil(n / den) = floor((n + den - 1) / den)
  const std::int64_t ax = std::int64_t{va.x} - sample_offset, ay = std::int64_t{yc} - va.y;
  if constexpr (wide_mul16) {
    // every factor within 2^14 (an edge on a small panel's image: 240 px is
    // 3840 in 1/16 px): n below 2^30 and q den = n - r too, the same
    // integers in 32-bit words without the three 32 x 32 -> 64 calls
    constexpr std::uint32_t half = 1u << 14;
    const std::uint32_t any = (static_cast<std::uint32_t>(ax) + half) | (static_cast<std::uint32_t>(dy) + half) |
                              (static_cast<std::uint32_t>(ay) + half) | (static_cast<std::uint32_t>(dxs) + half);
    if (any < (half << 1)) {
      const std::int32_t n = static_cast<std::int32_t>(ax) * dy + static_cast<std::int32_t>(ay) * dxs + e.den - 1;
      const std::int32_t q = static_cast<std::int32_t>(div_floor(std::int64_t{n}, std::int64_t{e.den}));
      e.q = q;
      e.r = n - q * e.den;
      const edge_word step = dxs * subpixel_one;
      e.sq = static_cast<edge_word>(div_floor(step, e.den));
      e.sr = step - e.sq * e.den;
      return;
    }
  }
  // (every factor fits 32 bits, q is a pixel column: mul_narrow)
  const std::int64_t n = mul_narrow(ax, dy) + mul_narrow(ay, dxs) + e.den - 1;
  const std::int64_t q = div_floor(n, std::int64_t{e.den});
  e.q = static_cast<edge_word>(q);
  e.r = static_cast<edge_word>(n - mul_narrow(q, e.den));
  const edge_word step = dxs * subpixel_one;
  e.sq = static_cast<edge_word>(div_floor(step, e.den));  // operands within 32 bits: a 32-bit division
  e.sr = step - e.sq * e.den;
}

// one row down: the first pixel moves by sq or sq + 1; the carry is data
// (it alternates along a slanted edge), so no branch
// (Inlined: in a row loop with few live values, the flat one; elsewhere,
// in a build for size, called.)
template <bool Inlined = false>
SCANSHADE_HOT inline edge_word cover_step(edge_cover& e);
template <>
[[gnu::always_inline]] inline edge_word cover_step<true>(edge_cover& e) {
  e.r += e.sr;
  // (r and sr are in [0, den): the unsigned comparison is the same, and on
  // a Cortex-M0+ one compare and the carry flag)
  using uword = std::make_unsigned_t<edge_word>;
  const edge_word c = static_cast<uword>(e.r) >= static_cast<uword>(e.den) ? 1 : 0;
  e.r -= e.den & -c;
  e.q += e.sq + c;
  return c;  // 1 when the first pixel moved by sq + 1
}
template <>
SCANSHADE_HOT inline edge_word cover_step<false>(edge_cover& e) {
  return cover_step<true>(e);
}

// k rows down (or up, k < 0) at once: the same integers as k cover_steps
// (the numerator of q grows by k (sq den + sr)), one division when k != 0.
SCANSHADE_HOT inline void cover_jump(edge_cover& e, std::int64_t k) {
  if (k == 0) return;
  const std::int64_t r = e.r + k * e.sr;  // |k| < 2^14, sr < den < 2^24
  const std::int64_t c = div_floor(r, std::int64_t{e.den});
  e.q = static_cast<edge_word>(e.q + k * e.sq + c);
  e.r = static_cast<edge_word>(r - c * e.den);
}

// An edge with its Q32 crossing and attributes stepped down it (polygons with
// more than three vertices interpolate between their two crossings); N
// attribute slots (max_attributes_of the feature set).
template <int N>
struct edge_walk_n {
  static constexpr int slots = N;
  edge_cover c;
  std::int64_t x, dx;  // crossing in Q32 pixels (for interpolation only)
  std::int64_t a[N], da[N];
};
using edge_walk = edge_walk_n<max_attributes>;

// K: the attribute count (s.count), so that the attributes' loop unrolls.
// First: the first attribute walked (1: a set without the depth test walks
// no depth, and attribute 0 stays 0; no kernel of it reads depth).
template <int K, int N, int First = 0>
inline void edge_start(edge_walk_n<N>& e, const screen_vertex& va, const screen_vertex& vb, std::int32_t yc,
                       const attribute_set& s) {
  cover_start(e.c, va, vb, yc);
  const std::int64_t dy = std::int64_t{vb.y} - va.y;
  const std::int64_t dxs = std::int64_t{vb.x} - va.x;
  const std::int64_t ty = std::int64_t{yc} - va.y;
  e.x = (std::int64_t{va.x} << (32 - subpixel_bits)) + mul_div_round(dxs << (32 - subpixel_bits), ty, dy);
  e.dx = mul_div_round(dxs, std::int64_t{1} << 32, dy);
  if constexpr (First > 0) e.a[0] = e.da[0] = 0;
  for (int k = First; k < K; ++k) {
    const std::int64_t a0 = attribute(va, s, k) << edge_extra_bits;
    const std::int64_t d = (attribute(vb, s, k) << edge_extra_bits) - a0;
    e.a[k] = a0 + mul_div_round(d, ty, dy);
    e.da[k] = mul_div_round(d, subpixel_one, dy);
  }
}

template <int K, int N, int First = 0>
SCANSHADE_HOT inline void edge_step(edge_walk_n<N>& e) {
  cover_step(e.c);
  e.x += e.dx;
  for (int k = First; k < K; ++k) e.a[k] += e.da[k];
}

// k edge_steps at once (the attributes only add, so exactly).
template <int K, int N, int First = 0>
SCANSHADE_HOT inline void edge_jump(edge_walk_n<N>& e, std::int64_t k) {
  if (k == 0) return;
  cover_jump(e.c, k);
  e.x += k * e.dx;
  for (int j = First; j < K; ++j) e.a[j] += k * e.da[j];
}

// Per-pixel steps in the inner loops' own formats, derived from the
// gradients once per triangle (or once per span of a longer polygon).
struct span_steps {
  std::int32_t dz;     // depth, Q15
  std::int32_t dc[3];  // intensities, Q(span_bits)
};

// gz: the depth gradient; g1: the gradients of attributes 1.. (intensities)
template <features F, int K>
constexpr span_steps inner_steps(std::int64_t gz, const std::int64_t* g1, bool rgb) {
  span_steps st;  // (every member stored below, not cleared by a memset call)
  st.dc[0] = st.dc[1] = st.dc[2] = 0;
  st.dz = static_cast<std::int32_t>(clamp_i64(shift_right_round(gz, edge_extra_bits + 16 - depth_span_bits), INT32_MIN / 2, INT32_MAX / 2));
  if (K >= 4 && rgb) {
    constexpr int down = edge_extra_bits + intensity_bits - F.span_bits;
    for (int k = 0; k < 3; ++k)
      st.dc[k] = static_cast<std::int32_t>(clamp_i64(shift_right_round(g1[k], down), INT32_MIN / 2, INT32_MAX / 2));
  }
  return st;
}

namespace detail {

struct triangle_frame {
  std::int64_t dx1, dy1, dx2, dy2, cross, inv, sign, cabs;
  std::int32_t ax, ay;
};

// The planes' bound chain. Each link is a constant tied to the ones before by
// a static_assert, so a change of any of them that breaks a later one stops
// the build (the prose of NUMERICS.md, "Coordinates and edges", as code).
//
// A triangle is drawn with planes only when its snapped vertices lie below
// 2^plane_coordinate_bits (1/16 px) in magnitude: every vertex of the image
// (max_image_px) does; one in the guard band beyond may not, and then the
// triangle takes the convex polygon walk.
inline constexpr int plane_coordinate_bits = 16;
static_assert((std::int64_t{max_image_px} << subpixel_bits) <= (std::int64_t{1} << plane_coordinate_bits));
static_assert(plane_coordinate_bits <= screen_coordinate_bits);
// differences of two coordinates, and twice a triangle's area (cross)
inline constexpr int plane_difference_bits = plane_coordinate_bits + 1;
inline constexpr int plane_area_bits = 2 * plane_difference_bits + 1;
static_assert(plane_area_bits == 35);
// an attribute's magnitude: depth raw (uint32), intensities (Q16, 0..255),
// normals (Q30, unit), eye positions (Q24, at most max_world_extent)
inline constexpr int plane_attribute_bits = 35;
static_assert(plane_attribute_bits >= 33 && plane_attribute_bits > intensity_bits + 8 &&
              plane_attribute_bits > 30 + 1 &&
              (std::int64_t{1} << plane_attribute_bits) > (max_world_extent << position_bits));
// a gradient's numerator d1 dy2 - d2 dy1: attribute differences times
// coordinate differences, two of them
inline constexpr int plane_numerator_bits = (plane_attribute_bits + 1) + plane_difference_bits + 1;
static_assert(plane_numerator_bits <= 63);
// a gradient per pixel, at edge precision (edge_extra_bits below the
// attribute's unit): n 2^(edge_extra_bits + subpixel_bits) / area2, accepted
// below 2^plane_gradient_bits (gradient_fits checks the numerator against
// area2 << plane_gradient_margin_bits, which must not overflow either)
inline constexpr int plane_gradient_bits = 44;
inline constexpr int plane_gradient_margin_bits = plane_gradient_bits - edge_extra_bits - subpixel_bits;
static_assert(plane_gradient_margin_bits == 24 && plane_area_bits + plane_gradient_margin_bits <= 62);
// the plane's constant c = a 2^edge_extra_bits - (gx (x - 8) + gy (y - 8)) /
// 16 at the first vertex (the products before the shift: plane_offset_bits),
// and c + gx px + gy py at a pixel (px, py below max_image_px): int64 with
// bits to spare
inline constexpr int plane_offset_bits = plane_gradient_bits + plane_coordinate_bits + 1;
static_assert(plane_offset_bits <= 62);
inline constexpr int plane_constant_bits =
    1 + (plane_offset_bits - subpixel_bits > plane_attribute_bits + edge_extra_bits ? plane_offset_bits - subpixel_bits
                                                                                     : plane_attribute_bits + edge_extra_bits);
inline constexpr int image_bits = 12;
static_assert(std::int64_t{max_image_px} <= (std::int64_t{1} << image_bits));
inline constexpr int plane_pixel_bits =
    1 + (plane_constant_bits > plane_gradient_bits + image_bits + 1 ? plane_constant_bits : plane_gradient_bits + image_bits + 1);
static_assert(plane_constant_bits == 58 && plane_pixel_bits <= 62);
// inv = 2^62 / |area2| keeps at least 62 - plane_area_bits significant bits:
// a gradient's relative error 2^-27 over the triangle moves a value by less
// than 2^-8 of its unit, and the values at covered pixel centres, convex
// combinations of the vertex values, stay in range
inline constexpr int plane_reciprocal_bits = 62;
static_assert(plane_reciprocal_bits - plane_area_bits == 27);

// The frame of triangle (a, b, c) for plane_of; false when a vertex is
// outside plane_coordinate_bits (see the chain above) and planes are wanted. cross (twice the
// signed area, 1/256 px^2; > 0: b is right of a-c) may be 0, and then
// nothing else is set. Without `planes` (a triangle with no plane to set
// up) the reciprocal is not taken.
SCANSHADE_HOT constexpr bool frame_of(const screen_vertex& a, const screen_vertex& b, const screen_vertex& c, triangle_frame& f,
                                      bool planes = true) {
  constexpr std::int32_t lim = std::int32_t{1} << plane_coordinate_bits;
  auto small = [](std::int32_t q) { return q < lim && q > -lim; };
  // (without planes, any snapped corners: the edges are exact at every
  // coordinate of the guard band, edge_cover, and cross fits 64 bits)
  if (planes && !(small(a.x) && small(a.y) && small(b.x) && small(b.y) && small(c.x) && small(c.y))) return false;
  f = {std::int64_t{b.x} - a.x, std::int64_t{b.y} - a.y, std::int64_t{c.x} - a.x, std::int64_t{c.y} - a.y, 0, 0, 1, 0, a.x, a.y};
  f.cross = cross3(a, b, c);  // dx1 dy2 - dx2 dy1 (32 x 32 products: on a Cortex-M0+ not the 64 x 64 helper)
  if (f.cross == 0) return true;
  f.sign = f.cross < 0 ? -1 : 1;
  f.cabs = f.cross < 0 ? -f.cross : f.cross;
  static_assert(plane_reciprocal_bits == 62, "reciprocal_62's numerator");
  if (planes) f.inv = reciprocal_62(f.cabs);
  return true;
}

// A gradient is n 2^20 / area2 per pixel (16 extra bits, 16 subpixels): below
// 2^plane_gradient_bits exactly when |n| < 2^plane_gradient_margin_bits |area2|.
// Checked on n, before any product that a larger gradient would overflow.
constexpr bool gradient_fits(std::int64_t n, std::int64_t cabs) {
  const std::int64_t lim = cabs << plane_gradient_margin_bits;  // cabs < 2^plane_area_bits
  return n < lim && n > -lim;
}

// One attribute's plane: c, gx, gy at edge precision; false when a gradient
// is outside the bounds above.
SCANSHADE_HOT constexpr bool plane_of(const triangle_frame& f, std::int64_t va, std::int64_t vb, std::int64_t vc,
                                              std::int64_t& c, std::int64_t& gx, std::int64_t& gy) {
  constexpr int to_px = plane_reciprocal_bits - edge_extra_bits - subpixel_bits;
  const std::int64_t d1 = vb - va, d2 = vc - va;
  // (the coordinate differences fit 32 bits: 64 x 32 products, cross_i64_i32)
  const auto dx1 = static_cast<std::int32_t>(f.dx1), dy1 = static_cast<std::int32_t>(f.dy1), dx2 = static_cast<std::int32_t>(f.dx2),
             dy2 = static_cast<std::int32_t>(f.dy2);
  const std::int64_t nx = times_sign(cross_i64_i32(d1, dy2, d2, dy1), f.sign),
                     ny = times_sign(cross_i64_i32(d2, dx1, d1, dx2), f.sign);  // < 2^plane_numerator_bits
  if (!(gradient_fits(nx, f.cabs) && gradient_fits(ny, f.cabs))) return false;
  // (nx, ny below 2^32 for most triangles of a small panel: NarrowA)
  gx = mul_shift_half_up<to_px, true>(nx, f.inv);
  gy = mul_shift_half_up<to_px, true>(ny, f.inv);
  // pixel (px, py) samples (16 px + 8, 16 py + 8)
  // (the coordinates fit 32 bits: 64 x 32 products, mul_i64_i32)
  c = (va << edge_extra_bits) -
      ((mul_i64_i32(gx, f.ax - sample_offset) + mul_i64_i32(gy, f.ay - sample_offset) + subpixel_one / 2) >> subpixel_bits);
  return true;
}

}  // namespace detail

// Which loop draws a polygon, chosen once at set-up (see draw_polygon in
// raster.hpp, the one place that maps a kernel to its loop).
enum class kernel : std::uint8_t {
  none,              // covers no pixel
  triangle_565,      // Gouraud triangle, RGB565 + depth, no dither: planes z, r, g, b
  triangle_565_flat, // flat triangle, RGB565 + depth, no dither: the depth plane and one packed pixel
  triangle,          // any other triangle: planes of its attribute set (count 1, 4 or 7)
  convex_565,        // Gouraud convex polygon, RGB565 + depth, no dither: edge-stepped attributes
  convex,            // any other convex polygon (or a triangle outside the planes' bounds)
  concave,           // made concave by snapping: cut into ears per band (rare)
  triangle_phong_fast,  // Phong triangle within the scene's tolerance: its planes and expansions (span_phong_fast.hpp)
};

// A triangle sorted by y (a top, b middle, c bottom): rows row_top..row_bottom
// have sample lines in [a.y, c.y), rows up to row_b are above b. The long edge
// a-c and the short chain's edges a-b and b-c, each positioned at a row (set
// up at the edge's first row; a band leaves them where the next band starts);
// the planes of the attributes First..N-1 (First 1: a set without the depth
// test keeps no depth plane, 24 bytes less a slot; no kernel of it reads
// depth), attribute k's in slot k - First (c_of, gx_of, gy_of).
template <int N, int First = 0>
struct triangle_setup_n {
  static_assert(First == 0 || First == 1);
  static constexpr int first = First;
  std::int32_t row_top, row_b, row_bottom;
  bool long_left;  // b is right of a-c: the long edge is the left one
  edge_cover lng, upper, lower;
  std::int32_t lng_row, upper_row, lower_row;
  static constexpr int slots = N - First > 0 ? N - First : 1;  // (a flat set without depth: one, unused)
  std::int64_t c[slots], gx[slots], gy[slots];
  span_steps steps;
  // attribute k's plane (0 for an attribute without one: depth where First is 1)
  constexpr std::int64_t c_of(int k) const { return k < First ? 0 : c[k - First]; }
  constexpr std::int64_t gx_of(int k) const { return k < First ? 0 : gx[k - First]; }
  constexpr std::int64_t gy_of(int k) const { return k < First ? 0 : gy[k - First]; }
  // the gradients of attributes 1.. (normals, intensities, positions), in slot order
  constexpr const std::int64_t* gx_from_1() const { return gx + (1 - First); }
};

// A convex polygon: its vertices (deduplicated, as indices from the record's
// first vertex), and the left and right chains, each on one edge at one row.
// A band's walker continues the chains from where they are (the previous
// band left them there) or repositions them; either way each edge starts at
// the first row whose sample line reaches it, as a whole-frame walk would.
template <int N>
struct edge_chain_n {
  std::uint8_t cur, next;
  std::int32_t row;    // the row e is positioned at
  std::int32_t y_end;  // the edge's lower end (1/16 px): a row whose sample line reaches it moves the chain on
  edge_walk_n<N> e;
};
// V: the most vertices a polygon of the set has (3 for a set of triangles:
// a triangle outside the planes' bounds is walked as a convex polygon)
template <int N, int V>
struct convex_setup_n {
  static constexpr std::uint32_t max_vertices = V;
  std::int32_t row_top, row_bottom;
  std::uint8_t n, top, bottom;
  bool forward_is_right;  // area2 > 0: walking forward from the top follows the right chain
  edge_chain_n<N> left, right;
  std::uint8_t order[V];
};

template <int N, bool Fast, int First>
struct phong_fast_setup_n {
  triangle_setup_n<N, First> tri;
  fast_phong_terms terms;
};
template <int N, int First>
struct phong_fast_setup_n<N, false, First> {  // a set without fast Phong: no terms
  triangle_setup_n<N, First> tri;
};

// First: the first attribute with a plane (triangle_setup_n)
template <int N, int V, bool Fast, int First = 0>
struct polygon_setup_n {
  kernel k;
  attribute_set attributes;
  union {
    triangle_setup_n<N, First> tri;
    convex_setup_n<N, V> poly;
    phong_fast_setup_n<N, Fast, First> fast;  // kernel::triangle_phong_fast
  };
};
// A set of triangles only keeps no walk state in the pool: a triangle outside
// the planes' bounds (rare: a vertex beyond 4096 px, a gradient too steep)
// keeps its kernel, and is walked from a set-up made again at each band it is
// drawn in (draw_polygon), which covers the same pixels with the same values
// as one stepped down from its first row. A slot is then the plane set-up's
// size, not the walk's.
template <int N, bool Fast, int First>
struct polygon_setup_n<N, 3, Fast, First> {
  kernel k;
  attribute_set attributes;
  union {
    triangle_setup_n<N, First> tri;
    phong_fast_setup_n<N, Fast, First> fast;
  };
};
template <class PS>
inline constexpr bool stores_walk = requires(PS& p) { p.poly; };
// the walk of a triangle of such a set, on the stack while it is drawn
template <int N>
struct triangle_walk_n {
  kernel k;
  attribute_set attributes;
  convex_setup_n<N, 3> poly;
};

// The set-up records of feature set f, sized by what it draws: the
// attribute slots its polygons interpolate, the vertices of its largest
// polygon (after clipping), the fast Phong terms only where it has fast
// Phong. The one place that sizes them: frame memory's pool slots are
// polygon_setup_of<F> (frame_work, setup_bytes).
constexpr int polygon_order_of(const features& f) {
  constexpr int most = static_cast<int>(max_polygon_vertices);
  if (f.clipping || f.polygon_vertices >= most) return most;
  return f.polygon_vertices > 3 ? f.polygon_vertices : 3;
}
// the first attribute with a plane: 1 (no depth plane) in a set without the depth test
constexpr int first_plane_of(const features& f) { return f.depth_test ? 0 : 1; }
template <features F>
using polygon_setup_of =
    polygon_setup_n<max_attributes_of(F), polygon_order_of(F), F.fast_phong && F.phong, first_plane_of(F)>;
// Whether a polygon of set f may take the convex walk: one of more than
// three corners, or a triangle outside its planes' bounds, which needs a
// plane to be (a set that interpolates nothing, flat shading without the
// depth test, sets up no plane: its triangles all take the triangle
// kernels, and the walk is absent from its code).
constexpr bool may_walk(const features& f) { return polygon_order_of(f) > 3 || f.depth_test || f.gouraud || f.phong; }
template <features F>
using triangle_setup_of = triangle_setup_n<max_attributes_of(F), first_plane_of(F)>;
template <features F>
using convex_setup_of = convex_setup_n<max_attributes_of(F), polygon_order_of(F)>;
// every set's: memory of these serves any feature set
using polygon_setup = polygon_setup_of<generic_rgb565>;
using triangle_setup = triangle_setup_of<generic_rgb565>;
using convex_setup = convex_setup_of<generic_rgb565>;
template <features F>
inline constexpr std::uint32_t setup_bytes = sizeof(polygon_setup_of<F>);
static_assert(alignof(polygon_setup_of<features{}>) == alignof(polygon_setup));

// The RGB565 kernels (with the depth test where the set has it) serve this
// build (the 8-lane spans need 16 or more span bits) and, without dither,
// this scene.
template <features F>
constexpr bool lean_target() {
  return is_rgb565(F.format) && F.span_bits >= 16;
}
template <features F>
constexpr bool lean_565(const scene& sc) {
  return lean_target<F>() && !(F.dither && sc.out.dither);
}

// The rows whose sample lines lie in [y_lo, y_hi): first and last.
constexpr std::int32_t first_row(std::int32_t y_lo) { return first_row_from(y_lo); }
constexpr std::int32_t last_row(std::int32_t y_hi) { return first_row_from(y_hi) - 1; }

namespace detail {

// The rows a walk starts from: the frame's first row or the polygon's.
constexpr std::int32_t start_row(std::int32_t row_top) { return row_top < 0 ? 0 : row_top; }

inline std::uint8_t chain_step(std::uint8_t i, int dir, std::uint8_t n) {
  return static_cast<std::uint8_t>(dir > 0 ? (i + 1 == n ? 0 : i + 1) : (i == 0 ? n - 1 : i - 1));
}

template <class PS>
inline void setup_convex(PS& ps, const polygon_corners& base, const std::uint8_t* order, std::uint32_t n,
                         std::int64_t area2, bool lean) {
  auto& cs = ps.poly;
  // no polygon of the set has more vertices (the vertex stage drops larger ones)
  if (n > decltype(ps.poly)::max_vertices) { ps.k = kernel::none; return; }
  cs.n = static_cast<std::uint8_t>(n);
  cs.top = 0;
  cs.bottom = 0;
  for (std::uint32_t i = 0; i < n; ++i) cs.order[i] = order[i];
  for (std::uint32_t i = 1; i < n; ++i) {
    if (base[order[i]].y < base[order[cs.top]].y) cs.top = static_cast<std::uint8_t>(i);
    if (base[order[i]].y > base[order[cs.bottom]].y) cs.bottom = static_cast<std::uint8_t>(i);
  }
  cs.row_top = first_row(base[order[cs.top]].y);
  cs.row_bottom = last_row(base[order[cs.bottom]].y);
  cs.forward_is_right = area2 > 0;
  if (cs.row_top > cs.row_bottom) { ps.k = kernel::none; return; }
  // the chains start on no edge (next == cur): the walker positions them
  cs.left = {cs.top, cs.top, 0, 0, {}};
  cs.right = {cs.top, cs.top, 0, 0, {}};
  ps.k = lean && ps.attributes.rgb ? kernel::convex_565 : kernel::convex;  // rgb: the set has Gouraud
}

}  // namespace detail

// Sets up a triangle (vertices in any order, area2 its doubled signed area,
// not 0): planes when its coordinates and gradients are inside their bounds,
// else the convex polygon walk. `lean`: the RGB565 kernels may draw it
// (lean_565): the Gouraud one when it interpolates intensities, the flat one
// for a flat triangle.
template <features F>
inline void setup_triangle(polygon_setup_of<F>& ps, const polygon_record& pr, const polygon_corners& base,
                           const std::uint8_t* order, std::int64_t area2, bool lean) {
  const screen_vertex* v[3] = {&base[order[0]], &base[order[1]], &base[order[2]]};
  std::uint32_t top = 0, bottom = 0;
  for (std::uint32_t i = 1; i < 3; ++i) {
    if (v[i]->y < v[top]->y) top = i;
    if (v[i]->y >= v[bottom]->y) bottom = i;
  }
  if (top == bottom) { ps.k = kernel::none; return; }
  const screen_vertex& a = *v[top];
  const screen_vertex& b = *v[3 - top - bottom];
  const screen_vertex& c = *v[bottom];
  triangle_setup_of<F>& ts = ps.tri;
  ts.row_top = first_row(a.y);
  ts.row_bottom = last_row(c.y);
  if (ts.row_top > ts.row_bottom) { ps.k = kernel::none; return; }
  detail::triangle_frame f{};
  const attribute_set& s = ps.attributes;
  // a set without the depth test has no depth plane (no kernel of the set
  // reads depth), so a flat triangle there has no plane
  constexpr int first = first_plane_of(F);
  bool ok = detail::frame_of(a, b, c, f, s.count > first) && f.cross != 0;
  // the planes past s.count are never read (and s.count is at most kmax)
  constexpr int kmax = max_attributes_of(F);
  for (int k = first; k < s.count && k < kmax && ok; ++k)
    ok = detail::plane_of(f, attribute_of<F>(a, s, k), attribute_of<F>(b, s, k), attribute_of<F>(c, s, k), ts.c[k - first],
                          ts.gx[k - first], ts.gy[k - first]);
  if (!ok) {
    if constexpr (!may_walk(F)) {  // (no plane: frame_of holds for every triangle with area)
      (void)area2;
      ps.k = kernel::none;
    } else if constexpr (stores_walk<polygon_setup_of<F>>) {
      detail::setup_convex(ps, base, order, 3, area2, lean);
    } else {  // the kind of walk only (it covers rows: checked above), as setup_convex names it; set up when drawn
      (void)area2;
      ps.k = lean && ps.attributes.rgb ? kernel::convex_565 : kernel::convex;
    }
    return;
  }
  ts.steps = inner_steps<F, kmax>(ts.gx_of(0), ts.gx_from_1(), s.rgb);
  ts.long_left = f.cross > 0;
  ts.row_b = last_row(b.y);
  cover_start(ts.lng, a, c, sample_line(ts.row_top));
  // an edge without rows (a-b or b-c horizontal, or between two sample lines) is never walked
  // (cleared member by member: GCC -Os on a Cortex-M0+ makes edge_cover{} a memset call)
  auto clear = [](edge_cover& e) { e.q = e.r = e.den = e.sq = e.sr = 0; };
  if (ts.row_top <= ts.row_b) cover_start(ts.upper, a, b, sample_line(ts.row_top));
  else clear(ts.upper);
  if (ts.row_b < ts.row_bottom) cover_start(ts.lower, b, c, sample_line(ts.row_b + 1));
  else clear(ts.lower);
  ts.lng_row = ts.upper_row = ts.row_top;
  ts.lower_row = ts.row_b + 1;
  if (F.gouraud && lean && s.rgb) ps.k = kernel::triangle_565;
  else if (F.flat && lean && pr.mode == shading::flat) ps.k = kernel::triangle_565_flat;
  else ps.k = kernel::triangle;
}

namespace detail {

// A Phong triangle on the plane kernel moves to the fast one when its bound
// holds (only in builds with the fast_phong feature).
template <features F>
inline void phong_fast_hook(polygon_setup_of<F>& ps, const polygon_record& pr, const scene& sc, const polygon_corners& base,
                            const std::uint8_t* order) {
  if constexpr (F.fast_phong && F.phong) {
    if (ps.k != kernel::triangle || pr.mode != shading::phong || !pr.lit || ps.attributes.count != 4 ||
        sc.fast_phong_tolerance_q16 <= 0)
      return;
    fast_phong_terms q{};
    const triangle_setup_of<F>& t = ps.tri;
    // (the normals' planes: attributes 1..3)
    constexpr int n1 = 1 - first_plane_of(F);
    if (!setup_phong_fast<F>(q, t.c + n1, t.gx + n1, t.gy + n1, pr, sc, base[order[0]], base[order[1]], base[order[2]])) return;
    const triangle_setup_of<F> copy = t;
    ps.fast.tri = copy;
    ps.fast.terms = q;
    ps.k = kernel::triangle_phong_fast;
  }
}

}  // namespace detail

// Sets up one polygon record: vertices that repeat their predecessor are
// dropped, a polygon without area draws nothing, a convex one gets its
// kernel, one that snapping made concave is cut into ears when drawn.
template <features F>
inline void setup_polygon(polygon_setup_of<F>& ps, const polygon_record& pr, const scene& sc, const polygon_corners& base) {
  ps.k = kernel::none;
  if (!draws(F, pr)) return;  // the vertex stage drops these; nothing in this build draws them
  ps.attributes = attributes_for(pr, sc, F);
  const bool lean = lean_565<F>(sc);
  if (pr.count == 3) {
    // a triangle is convex; repeated vertices leave it without area
    const std::uint8_t order[3] = {0, 1, 2};
    const std::int64_t a2 = cross3(base[0], base[1], base[2]);
    if (a2 != 0) setup_triangle<F>(ps, pr, base, order, a2, lean);
    detail::phong_fast_hook<F>(ps, pr, sc, base, order);
    return;
  }
  // more than three vertices: only a set with polygons (or a clipper) has this code
  if constexpr (F.polygon_vertices > 3) {
    std::uint8_t order[max_polygon_vertices] = {};  // (GCC cannot see that n bounds the reads)
    std::uint32_t n = 0;
    for (std::uint32_t i = 0; i < pr.count && n < max_polygon_vertices; ++i) {
      const screen_vertex& p = base[i];
      if (n > 0 && p.x == base[order[n - 1]].x && p.y == base[order[n - 1]].y) continue;
      order[n++] = static_cast<std::uint8_t>(i);
    }
    while (n > 1 && base[order[0]].x == base[order[n - 1]].x && base[order[0]].y == base[order[n - 1]].y) --n;
    if (n < 3) return;
    std::int64_t area2 = 0;
    for (std::uint32_t i = 0, j = n - 1; i < n; j = i++) {
      const screen_vertex& p = base[order[j]];
      const screen_vertex& q = base[order[i]];
      area2 += std::int64_t{p.x} * q.y - std::int64_t{q.x} * p.y;
    }
    if (area2 == 0) return;
    bool convex = true;
    for (std::uint32_t i = 0; i < n && convex; ++i) {
      const std::uint32_t i1 = i + 1 < n ? i + 1 : i + 1 - n, i2 = i + 2 < n ? i + 2 : i + 2 - n;
      const std::int64_t c = cross3(base[order[i]], base[order[i1]], base[order[i2]]);
      if ((area2 > 0 && c < 0) || (area2 < 0 && c > 0)) convex = false;
    }
    if (!convex) {
      ps.k = kernel::concave;
      return;
    }
    if (n == 3) {
      setup_triangle<F>(ps, pr, base, order, area2, lean);
      detail::phong_fast_hook<F>(ps, pr, sc, base, order);
    } else {
      detail::setup_convex(ps, base, order, n, area2, lean);
    }
  }
}

// A record whose corners are its own, screen_vertices sv[first_vertex ..].
template <features F>
inline void setup_polygon(polygon_setup_of<F>& ps, const polygon_record& pr, const scene& sc, const screen_vertex* sv) {
  setup_polygon<F>(ps, pr, sc, polygon_corners{sv + pr.first_vertex, nullptr, nullptr});
}

}  // namespace scanshade::core
