// Fast Phong, in one of two forms chosen per triangle at set-up.
//
// Whole triangle (fast_phong_quad, the first choice): Bishop and Weimer's
// per-triangle expansion, here the second-order Taylor expansion of the
// diffuse sum and of each light's S in screen x and y about the triangle's
// centroid (quadratic_basis below says how and bounds it). Per row: each
// lane's quadratic and its differences at the span's first pixel (a few
// 64 x 32 products); per pixel: the same additions and look-up as the
// per-span form. Its bound is E_q + d3 R^3 / 6 (R the normals' spread about
// the centroid's normal); a triangle where that exceeds the tolerance (the
// heart of a highlight) takes the per-span form, and one where that fails
// too the exact path.
//
// Per span: per span segment, a quadratic in screen x through the exact
// values of the diffuse sum and of each light's specular term S (N.H, or
// R.V) at the segment's two ends and its middle, evaluated by forward
// differences (after Bishop and Weimer, "Fast Phong Shading", SIGGRAPH 1986,
// who expand in a Taylor series per triangle instead). Per pixel: two vector
// additions (the three channels and the first light's S, stepped together),
// two more per further specular light, a table look-up and three multiplies
// for the specular power. Per segment: two normal evaluations (a 1/sqrt
// each; three on a span's first segment) and one division. No per-pixel
// division, no per-pixel 1/sqrt.
//
// Error bound (set-up, per triangle, integers only). The normals interpolated
// over the triangle, scaled by k0 = 1/|n0| (n0 the normal at the centroid,
// to 1/16 px), lie on one affine plane of normal space, inside the
// ball of radius R = max_i |k0 N_i - n0'| about the unit n0'. phi(n) =
// n.V/|n| along a unit-speed line in that plane has (r = |n|, c = n.u/r,
// beta = |u.V| <= |V x k|)
//
//   phi''' = r^-3 [phi (9c - 15c^3) + 3 beta (3c^2 - 1)]
//
// with r >= h = |n0'.k| (k the plane's unit normal) and |c| <= (c0 + R)/h
// (c0 = |n0' x k|): bounds_of gives bounds of |phi'|, |phi''|, |phi'''| on
// the ball. R.V = 2 (N.L)(N.V) - L.V is a product: its third derivative is
// bounded with the first three of both factors (Leibniz). A quadratic through
// a function's values at 0, w/2 and w differs from it inside [0, w] by at most
//
//   sup |f'''| / 6 * max |t (t - w/2) (t - w)| = sup |f'''| w^3 / (72 sqrt 3),
//
// w the segment's length along the line: |a'| per pixel, a' the scaled
// normal's step along a row. The specular power is the material's table: its
// slope at the top of the triangle's S range (the table is convex, so that
// is its largest) times the error of S bounds the specular error. Per
// channel the bound is E0 + C L^3, L = |a'| w,
//
//   C = (sum_l kd Od Il X'''_l + ks 255 Il slope_l S'''_l) / (72 sqrt 3),
//
// E0 the node values' own error (their 1/sqrt and dot products, 2^-27 of each
// weight, times 5/4, the interpolation's Lebesgue constant: 2^-25 taken),
// the coefficients' rounding and what the pixels' 32-bit steps lose
// (fast_pixels: fast_block_error units of a lane's format, Q16 LSB of a
// channel, 2^-30 of S times its slope). Set-up solves E0 + C L^3 <= the tolerance less
// 0.5 LSB (the final rounding) and 0.05 LSB (the exact path's own error: the
// table, 1/sqrt) for the longest segment in pixels; every span is cut into
// segments no longer, so the tolerance holds at every pixel against
// per-pixel Phong in double precision. N.L has the sign of the linearly
// interpolated n.L, so its sign over the triangle is read at the vertices: a
// light whose N.L changes sign on the triangle (the gate of the specular
// term) sends it to the exact path; one dark everywhere contributes nothing.
// A triangle whose longest segment would be shorter than 2 pixels takes the
// exact path too.
#pragma once

#include <cstdint>

#include "scanshade/core/features.hpp"
#include "scanshade/core/frame.hpp"
#include "scanshade/core/illumination.hpp"
#include "scanshade/core/lanes_avx2.hpp"
#include "scanshade/core/math.hpp"
#include "scanshade/core/pixel.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/core/wide.hpp"

namespace scanshade::core {

inline constexpr int fast_plane_extra_bits = 16;  // the planes' bits below their attribute's format (setup.hpp: edge_extra_bits)

inline constexpr std::uint32_t fast_phong_max_lights = 4;    // lit lights on the fast path
inline constexpr std::uint32_t fast_phong_max_specular = 2;  // of them with a specular term
inline constexpr int fast_node_bits = 24;                    // the channels at the nodes: Q24 LSB
inline constexpr int fast_step_bits = 16;                    // the forward differences' bits below the nodes' format
inline constexpr std::int32_t fast_phong_max_segment = 1024; // pixels (a longer span is cut)
inline constexpr int fast_block = 8;                         // pixels stepped in 32 bits from one exact start (fast_pixels)
// what the 32-bit steps of a block may lose, in units of a lane's format (fast_pixels: 1 + i + i (i - 1) / 2, i < fast_block)
inline constexpr std::int64_t fast_block_error = fast_block + (fast_block - 1) * (fast_block - 2) / 2;
// What the tolerance must leave for the final rounding (0.5) and the exact
// path's own error (table and 1/sqrt, below 0.05 at any shininess), Q16 LSB.
inline constexpr std::int64_t fast_phong_margin_q16 = (std::int64_t{55} << 16) / 100;

struct fast_phong_light {
  std::int32_t l[3];          // towards the light, Q30 (plain arrays: polygon_setup is a union of trivial types)
  std::int32_t h[3];          // the half vector (Blinn), Q30
  std::int32_t diffuse[3];    // kd Od Il_c, Q16 LSB
};

// The per-span form's terms (a triangle the whole-triangle expansion does not fit).
struct fast_phong_segments {
  std::int64_t ambient[3];    // Q24 LSB
  std::uint8_t lights;        // lit lights (the first `specular` of them with a specular term)
  bool blinn;
  std::int8_t sign;           // -1: a back face (normals flipped)
  std::int32_t view_l[fast_phong_max_specular];  // L.V, Q30 (R.V)
  std::int32_t max_segment;   // pixels: the longest segment the bound allows
  fast_phong_light light[fast_phong_max_lights];
};

// The whole-triangle form: per lane (0..2 the channels, Q40 LSB; 3 and 4
// the specular lights' S, Q46) the quadratic
//   a + bx dx + by dy + cxx dx^2 + cxy dx dy + cyy dy^2
// in the pixel offsets dx, dy from pixel (xc, yc).
struct fast_phong_quad {
  std::int64_t a[5], bx[5], by[5], cxx[5], cxy[5], cyy[5];
  std::int32_t xc, yc;
};

struct fast_phong_terms {
  union {
    fast_phong_segments seg;  // whole == false
    fast_phong_quad quad;     // whole == true
  };
  bool whole;                 // one expansion for the whole triangle
  std::uint8_t specular;      // specular lights
  std::int32_t weight[fast_phong_max_specular][3];  // ks 255 Il_c, Q16 LSB
  const specular_table* table;
  std::int64_t bound_q16;     // the bound (for tests): the whole-triangle one, or at max_segment
};

namespace detail {

// a b for a and b inside int32: the exact 32 x 32 -> 64 product (wide.hpp:
// four 16-bit pieces inline on ARMv6-M, where a 64-bit product is a
// __aeabi_lmul call; the plain product elsewhere)
SCANSHADE_WIDE_INLINE constexpr std::int64_t mul32(std::int64_t a, std::int64_t b) {
  return mul_i32_wide(static_cast<std::int32_t>(a), static_cast<std::int32_t>(b));
}
constexpr bool fits_i32(std::int64_t v) { return v >= INT32_MIN && v <= INT32_MAX; }
constexpr std::int32_t clamp_s_q30(std::int32_t s) { return s < -q30_one ? -q30_one : (s > q30_one ? q30_one : s); }
// Products of operands inside int32 take the 32 x 32 product first where a
// 64-bit multiply is a call (ARMv6-M) or where mul_shift_round has no native
// 128-bit product (32-bit targets: its portable pieces cost far more)
inline constexpr bool narrow_first = true;

// round(a b / 2^s), ties away from zero (mul_shift_round); where
// narrow_first, two operands inside int32 take their exact 32 x 32 product and the rounding
// mul_shift_round applies to it (its 128-bit product and 64-bit shift calls
// cost about 150 instructions): the same integer; m30 is s = 30
constexpr std::int64_t mul_round(std::int64_t a, std::int64_t b, int s) {
  if constexpr (narrow_first) {
    if (fits_i32(a) && fits_i32(b)) return shift_right_round(mul32(a, b), s);
  }
  return mul_shift_round(a, b, s);
}
// (m30 keeps its own body: a shift by a constant 30 is inline at -Os on
// ARMv6-M, where mul_round's run-time shift was a call: +2.7% fast Phong.)
// Of the set-up's products that do not fit 32 x 32 bits (a third-derivative
// bound of 2^33..2^35 times a weight, a reciprocal of 2^31 or more), nearly
// all have one operand below 2^32 in magnitude: where there are no 128-bit
// integers (32-bit targets), that one takes mul_shift_round's narrow road,
// two 32 x 32 pieces instead of four and a 128-bit shift; the same integer.
constexpr std::int64_t m30(std::int64_t a, std::int64_t b) {
  if constexpr (narrow_first) {
    if (fits_i32(a) && fits_i32(b)) return shift_right_round(mul32(a, b), 30);
  }
#if !defined(__SIZEOF_INT128__)
  const std::uint64_t ma = a < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(a) : static_cast<std::uint64_t>(a);
  return (ma >> 32) == 0 ? mul_shift_round<30, true>(b, a) : mul_shift_round<30, true>(a, b);
#else
  return mul_shift_round(a, b, 30);
#endif
}
constexpr std::int64_t abs64(std::int64_t v) { return v < 0 ? -v : v; }
// k v for a small constant k (below 2^16): mul_i64_u16, on a Cortex-M0+ two
// 16-bit pieces and a 32-bit product (GCC at -Os makes 3 v, even -2 v, an
// __aeabi_lmul call); the same integer modulo 2^64
constexpr std::int64_t times_small(std::int64_t v, std::uint32_t k) { return mul_i64_u16(v, k); }

// Derivative bounds of phi = n.V/|n| along unit-speed lines of the plane
// (Q30): d1, d2, d3.
struct dot_bounds {
  std::int64_t d1, d2, d3;
};

// beta: |V x k|; c0, R as above, ih = 1/h (Q30).
constexpr dot_bounds bounds_of(std::int64_t beta, std::int64_t c0, std::int64_t r, std::int64_t ih) {
  constexpr std::int64_t one = q30_one;
  const std::int64_t ih2 = m30(ih, ih), ih3 = m30(ih2, ih);
  std::int64_t cm = m30(c0 + r, ih);
  if (cm > one) cm = one;
  const std::int64_t f2 = cm <= (one / 5) * 4 ? one : 2 * one;
  dot_bounds d{};
  d.d1 = m30(beta + cm, ih) + 1;
  d.d2 = m30(f2 + 2 * m30(beta, cm), ih2) + 1;
  d.d3 = m30(times_small(cm, 9) + times_small(m30(beta, f2), 3), ih3) + 1;
  return d;
}

// The table's slope (Q30 per unit of S) in the segment holding S (Q30).
constexpr std::int64_t table_slope_q30(const specular_table& t, std::int64_t s) {
  if (s <= t.s_min) return 0;
  if (s > q30_one) s = q30_one;
  const std::int64_t u = mul_shift_round(s - t.s_min, t.index_scale, 30) >> 16;
  std::uint32_t i = u < 0 ? 0 : static_cast<std::uint32_t>(u);
  if (i >= t.entries) i = t.entries - 1;
  return mul_shift_round(std::int64_t{t.g[i + 1]} - t.g[i], t.index_scale, 16) + 1;
}

// |v| of a Q30 vector, Q30. Where the components fit int32 (a unit
// vector's cross product or step: always), sum_squares_i32 (on a Cortex-M0+
// three 32 x 32 squares inline, not three 64 x 64 __aeabi_lmul calls); the
// same sum.
constexpr std::int64_t vlen_q30(std::int64_t x, std::int64_t y, std::int64_t z) {
  if (fits_i32(x) && fits_i32(y) && fits_i32(z))
    return static_cast<std::int64_t>(isqrt_u64(
        sum_squares_i32(static_cast<std::int32_t>(x), static_cast<std::int32_t>(y), static_cast<std::int32_t>(z))));
  return static_cast<std::int64_t>(isqrt_u64(static_cast<std::uint64_t>(x * x + y * y + z * z)));
}

// (step w)^3 (step Q30 per pixel, the result Q30), rounded up; 2^62 when step
// w >= 2. (step >= 1, w in [1, fast_phong_max_segment + 1]: l = step w, and
// below 2^31 cube_q30_up's 32 x 32 products; the same integers.)
constexpr std::int64_t segment_cube_q30(std::int64_t step, std::int64_t w) {
  const std::int64_t l = times_small(step, static_cast<std::uint32_t>(w));
  if (l >= (std::int64_t{1} << 31)) return std::int64_t{1} << 62;
  return cube_q30_up(static_cast<std::uint32_t>(l));
}

// The longest segment w in [1, fast_phong_max_segment] with (step w)^3 <= t, by bisection (0 when none).
constexpr std::int64_t longest_segment(std::int64_t step, std::int64_t t) {
  if (segment_cube_q30(step, 1) > t) return 0;
  std::int64_t lo = 1, hi = fast_phong_max_segment + 1;  // lo fits, hi does not (or is past the cap)
  while (hi - lo > 1) {
    const std::int64_t mid = (lo + hi) / 2;
    if (segment_cube_q30(step, mid) <= t) lo = mid; else hi = mid;
  }
  return lo;
}


// ---- The whole-triangle form (Bishop and Weimer's per-triangle expansion,
// taken to second order by Taylor at one pixel). With the normals scaled by
// k0, the triangle's normal is p(dx, dy) = u + a dx + b dy (u the unit normal
// at pixel (xc, yc), a and b its steps per 2^m pixels, at most 1/2 a
// component), and phi(p) = p.X / |p| (X = L, or H) has at u
//   phi_x  = a.X - (u.X)(u.a)
//   phi_xx = -2 (a.X)(u.a) - (u.X)(a.a) + 3 (u.X)(u.a)^2
//   phi_xy = -(a.X)(u.b) - (b.X)(u.a) - (u.X)(a.b) + 3 (u.X)(u.a)(u.b)
// (the Hessian of p.X/|p| at a unit p is -(X u^T + u X^T) - (u.X) I
// + 3 (u.X) u u^T), and y alike. R.V = 2 (N.L)(N.V) - L.V by the product
// rule. Error of the coefficients, each a sum of at most four rounded
// products of at most three rounded Q30 factors of magnitude at most 1 (the
// dot products exact in Q60, then rounded; a, b and u within 2 units of
// their values, |u| within 2^-28 of 1): below 2^-23 of a unit for N.L and N.H,
// below 2^-17.5 for R.V (products of two such expansions); 2^-22 and 2^-17
// are taken. Over offsets of at most E_s = E / 2^m <= 4 units (checked) the
// powers of the offsets multiply that by at most 1 + 2 E_s + 2 E_s^2. The
// remainder of the expansion at a pixel x is at most sup |phi'''| |p(x) - u|^3
// / 6 <= d3 R^3 / 6 (the segment from u to p(x) stays in the ball of radius
// R about u that bounds_of's bounds hold on).
struct quadratic_basis {
  vec3_q30 u;
  std::int64_t a[3], b[3];
  std::int64_t ua, ub, aa, ab, bb;  // Q30
};
struct taylor2 {
  std::int64_t v, x, y, xx, xy, yy;  // the value and the derivatives in scaled offsets, Q30
};

constexpr std::int64_t dot3_q30(const std::int64_t* p, const std::int64_t* q) {
  return shift_right_round(mul32(p[0], q[0]) + mul32(p[1], q[1]) + mul32(p[2], q[2]), 30);
}

constexpr quadratic_basis basis_of(const vec3_q30& u, const std::int64_t* a, const std::int64_t* b) {
  quadratic_basis q{};
  q.u = u;
  for (int k = 0; k < 3; ++k) {
    q.a[k] = a[k];
    q.b[k] = b[k];
  }
  const std::int64_t uu[3] = {u.x, u.y, u.z};
  q.ua = dot3_q30(uu, a);
  q.ub = dot3_q30(uu, b);
  q.aa = dot3_q30(a, a);
  q.ab = dot3_q30(a, b);
  q.bb = dot3_q30(b, b);
  return q;
}

constexpr taylor2 taylor_of(const quadratic_basis& q, const vec3_q30& x) {
  const std::int64_t xx[3] = {x.x, x.y, x.z}, uu[3] = {q.u.x, q.u.y, q.u.z};
  const std::int64_t ux = dot3_q30(uu, xx), ax = dot3_q30(q.a, xx), bx = dot3_q30(q.b, xx);
  taylor2 t{};
  t.v = ux;
  t.x = ax - m30(ux, q.ua);
  t.y = bx - m30(ux, q.ub);
  t.xx = -times_small(m30(ax, q.ua), 2) - m30(ux, q.aa) + times_small(m30(ux, m30(q.ua, q.ua)), 3);
  t.xy = -m30(ax, q.ub) - m30(bx, q.ua) - m30(ux, q.ab) + times_small(m30(ux, m30(q.ua, q.ub)), 3);
  t.yy = -times_small(m30(bx, q.ub), 2) - m30(ux, q.bb) + times_small(m30(ux, m30(q.ub, q.ub)), 3);
  return t;
}

// R.V = 2 (N.L)(N.V) - L.V from the expansions of N.L and N.V
constexpr taylor2 taylor_rv(const taylor2& l, const taylor2& v, std::int64_t lv) {
  taylor2 t{};
  t.v = 2 * m30(l.v, v.v) - lv;
  t.x = 2 * (m30(l.x, v.v) + m30(l.v, v.x));
  t.y = 2 * (m30(l.y, v.v) + m30(l.v, v.y));
  t.xx = 2 * (m30(l.xx, v.v) + 2 * m30(l.x, v.x) + m30(l.v, v.xx));
  t.xy = 2 * (m30(l.xy, v.v) + m30(l.x, v.y) + m30(l.y, v.x) + m30(l.v, v.xy));
  t.yy = 2 * (m30(l.yy, v.v) + 2 * m30(l.y, v.y) + m30(l.v, v.yy));
  return t;
}

// The expansion t about c moved to about pixel (xc, yc), c - (xc, yc) = (fx, fy)
// in scaled units: the same quadratic, its terms in the offsets from the pixel
constexpr taylor2 recentred(const taylor2& t, std::int64_t fx, std::int64_t fy) {
  taylor2 r = t;
  r.x = t.x - m30(t.xx, fx) - m30(t.xy, fy);
  r.y = t.y - m30(t.yy, fy) - m30(t.xy, fx);
  r.v = t.v - m30(t.x, fx) - m30(t.y, fy) + m30(m30(t.xx, fx), fx) / 2 + m30(m30(t.xy, fx), fy) + m30(m30(t.yy, fy), fy) / 2;
  return r;
}


// Channel c (Q40 LSB) gains weight w (Q16 LSB) times t: per pixel, the
// first derivatives over 2^m, the second over 2^2m, a square's coefficient
// half its derivative.
constexpr void add_weighted(fast_phong_quad& p, int c, std::int64_t w, const taylor2& t, int m) {
  constexpr int down = 30 + 16 - (fast_node_bits + fast_step_bits);  // Q16 LSB * Q30 -> Q40 LSB
  p.a[c] += mul_round(w, t.v, down);
  p.bx[c] += mul_round(w, t.x, down + m);
  p.by[c] += mul_round(w, t.y, down + m);
  p.cxx[c] += mul_round(w, t.xx, down + 1 + 2 * m);
  p.cxy[c] += mul_round(w, t.xy, down + 2 * m);
  p.cyy[c] += mul_round(w, t.yy, down + 1 + 2 * m);
}

// Lane k holds S (Q30 -> Q46), per pixel as add_weighted
constexpr void add_s(fast_phong_quad& p, int k, const taylor2& t, int m) {
  p.a[k] = t.v * (std::int64_t{1} << fast_step_bits);
  p.bx[k] = scanshade::detail::shift_signed_round(t.x, m - fast_step_bits);
  p.by[k] = scanshade::detail::shift_signed_round(t.y, m - fast_step_bits);
  p.cxx[k] = scanshade::detail::shift_signed_round(t.xx, 1 + 2 * m - fast_step_bits);
  p.cxy[k] = scanshade::detail::shift_signed_round(t.xy, 2 * m - fast_step_bits);
  p.cyy[k] = scanshade::detail::shift_signed_round(t.yy, 1 + 2 * m - fast_step_bits);
}
}  // namespace detail

// Tries the fast path for a Phong triangle set up for the exact one: its
// normal's planes c, gx, gy (attributes 1..3: pc[0..2], ...) and vertices
// (any order). Fills `out` and returns true when the bound allows segments of 2
// pixels or more.
template <features F>
inline bool setup_phong_fast(fast_phong_terms& out, const std::int64_t* pc, const std::int64_t* pgx, const std::int64_t* pgy,
                             const polygon_record& pr, const scene& sc, const screen_vertex& va, const screen_vertex& vb,
                             const screen_vertex& vc) {
  using namespace detail;
  constexpr std::int64_t one = q30_one;
  if (sc.fast_phong_tolerance_q16 <= fast_phong_margin_q16) return false;
  if constexpr (F.local_viewer) {
    if (sc.cam.local_viewer) return false;
  }
  const bool poly = pr.object >= sc.object_count;
  const light* lights = poly ? sc.polygon_lights : sc.lights;
  for (std::uint32_t i = 0; i < sc.light_count; ++i)
    if (lights[i].kind != light_kind::directional) return false;
  const material& mat = sc.materials[pr.material];
  const std::int64_t sign = pr.back_face ? -1 : 1;

  // the normal at c, the centroid to 1/16 px: pixel (xc, yc) (the one whose
  // square holds the centroid) plus (fx, fy) / 16 px, |fx|, |fy| <= 8 (Q46
  // planes -> Q30), its length
  const std::int64_t sx = std::int64_t{va.x} + vb.x + vc.x, sy = std::int64_t{va.y} + vb.y + vc.y;  // 3 x the centroid
  const std::int64_t xc = div_floor(sx, 3 * subpixel_one), yc = div_floor(sy, 3 * subpixel_one);
  // the offset from the sample point, (3 x the centroid - 3 (16 xc + 8)) / 3, rounded (below 2^5: 32-bit)
  // (v + 49 > 0: an unsigned division, as div_floor's; the core links no signed division routine)
  const auto third = [](std::int64_t v) { return static_cast<std::int64_t>(static_cast<std::uint32_t>(v + 1 + 48) / 3u) - 16; };
  const std::int64_t fx = third(sx - 3 * (subpixel_one * xc + sample_offset)), fy = third(sy - 3 * (subpixel_one * yc + sample_offset));
  std::int64_t n0[3];
  for (int k = 0; k < 3; ++k) {
    // (the pixel coordinates and offsets fit 32 bits: 64 x 32 products)
    const std::int64_t at = pc[k] + mul_i64_i32(pgx[k], static_cast<std::int32_t>(xc)) + mul_i64_i32(pgy[k], static_cast<std::int32_t>(yc)) +
                            shift_right_round(mul_i64_i32(pgx[k], static_cast<std::int32_t>(fx)) + mul_i64_i32(pgy[k], static_cast<std::int32_t>(fy)),
                                              subpixel_bits);
    n0[k] = times_sign(shift_right_round(at, fast_plane_extra_bits), sign);
    if (abs64(n0[k]) > 2 * one) return false;
  }
  // Q60: |n0| <= 2^31 each, so sum_squares_i32 of them as int32 (2^31 becomes
  // INT32_MIN, whose magnitude it takes as 2^31): the same squares
  const auto l2 = static_cast<std::int64_t>(
      sum_squares_i32(static_cast<std::int32_t>(n0[0]), static_cast<std::int32_t>(n0[1]), static_cast<std::int32_t>(n0[2])));
  if (l2 < (std::int64_t{1} << 58)) return false;  // |n0| < 1/2: the normals spread too far
  const std::int64_t k0 = rsqrt_fixed<60, 30>(static_cast<std::uint64_t>(l2));
  const vec3_q30 u0{static_cast<std::int32_t>(m30(n0[0], k0)), static_cast<std::int32_t>(m30(n0[1], k0)),
                    static_cast<std::int32_t>(m30(n0[2], k0))};
  // |a'|: the scaled normal's step per pixel along a row (Q46 gradient times k0 -> Q30)
  const std::int64_t step = vlen_q30(mul_shift_round(pgx[0], k0, 46), mul_shift_round(pgx[1], k0, 46),
                                     mul_shift_round(pgx[2], k0, 46)) + 1;

  // ---- the geometry of the bound (Q30)
  std::int64_t r2 = 0;
  std::int64_t nv[3][3];
  const screen_vertex* vs[3] = {&va, &vb, &vc};
  for (int i = 0; i < 3; ++i) {
    nv[i][0] = times_sign(m30(vs[i]->n.x, k0), sign);
    nv[i][1] = times_sign(m30(vs[i]->n.y, k0), sign);
    nv[i][2] = times_sign(m30(vs[i]->n.z, k0), sign);
    const std::int64_t dx = nv[i][0] - u0.x, dy = nv[i][1] - u0.y, dz = nv[i][2] - u0.z;
    if (abs64(dx) >= one || abs64(dy) >= one || abs64(dz) >= one) return false;
    const std::int64_t d2 = mul32(dx, dx) + mul32(dy, dy) + mul32(dz, dz);  // |dx|, |dy|, |dz| < 2^30
    r2 = d2 > r2 ? d2 : r2;
  }
  const std::int64_t rr = static_cast<std::int64_t>(isqrt_u64(static_cast<std::uint64_t>(r2))) + 2;  // R, Q30
  if (rr > one / 2) return false;
  // the plane's unit normal k (scale-free: the cross product of two edges)
  const std::int64_t e1[3] = {nv[1][0] - nv[0][0], nv[1][1] - nv[0][1], nv[1][2] - nv[0][2]};
  const std::int64_t e2[3] = {nv[2][0] - nv[0][0], nv[2][1] - nv[0][1], nv[2][2] - nv[0][2]};
  // (|e| < 2^31: each component is within one of u0's in both normals, so the
  // products are 32 x 32 ones, cross_i32)
  auto cross_of = [&](int i, int j) {
    return cross_i32(static_cast<std::int32_t>(e1[i]), static_cast<std::int32_t>(e2[j]), static_cast<std::int32_t>(e1[j]),
                     static_cast<std::int32_t>(e2[i])) >> 17;
  };
  const std::int64_t cr[3] = {cross_of(1, 2), cross_of(2, 0), cross_of(0, 1)};
  std::int64_t h = one - rr, c0 = one;  // without a plane: |n| >= 1 - R, |c| <= 1
  bool have_k = false;
  vec3_q30 kk{};
  if (abs64(cr[0]) + abs64(cr[1]) + abs64(cr[2]) >= (std::int64_t{1} << 20)) {
    kk = normalise_q24<2>(cr).unit;
    have_k = true;
    const std::int64_t hk = abs64(dot_q30(u0, kk));
    const std::int64_t px = m30(u0.y, kk.z) - m30(u0.z, kk.y), py = m30(u0.z, kk.x) - m30(u0.x, kk.z),
                       pz = m30(u0.x, kk.y) - m30(u0.y, kk.x);
    // margins for the rounding of k (its 17 dropped bits and the 1/sqrt): 2^-14
    h = hk - (one >> 14);
    c0 = vlen_q30(px, py, pz) + (one >> 14);
    if (one - rr > h) h = one - rr;  // both bound |n| from below: the larger one
  }
  if (h < one / 2) return false;
  std::int64_t ih = reciprocal_fixed<30, 30>(static_cast<std::uint64_t>(h));  // 1/h, relative error below 2^-29
  ih += (ih >> 20) + 1;                                                       // rounded up
  auto beta_of = [&](const vec3_q30& v) -> std::int64_t {
    if (!have_k) return one;
    const std::int64_t x = m30(v.y, kk.z) - m30(v.z, kk.y), y = m30(v.z, kk.x) - m30(v.x, kk.z), z = m30(v.x, kk.y) - m30(v.y, kk.x);
    const std::int64_t b = vlen_q30(x, y, z) + (one >> 14);
    return b > one ? one : b;
  };
  const vec3_q30 view{0, 0, q30_one};
  const dot_bounds bz = bounds_of(beta_of(view), c0, rr, ih);

  // ---- the whole-triangle expansion's geometry: the scaled normal's steps
  // per pixel (Q46), the per-triangle scale 2^m px that brings them to at
  // most 1/2 in Q30 (basis_of), and the offsets' range E in pixels
  std::int64_t a16[3], b16[3], g16 = 0;
  for (int k = 0; k < 3; ++k) {
    a16[k] = times_sign(mul_shift_round(pgx[k], k0, 30), sign);
    b16[k] = times_sign(mul_shift_round(pgy[k], k0, 30), sign);
    g16 = abs64(a16[k]) > g16 ? abs64(a16[k]) : g16;
    g16 = abs64(b16[k]) > g16 ? abs64(b16[k]) : g16;
  }
  // (the largest m with g16 >> (16 - m) at most one / 2, that is g16 below
  // lim 2^(16-m): lim doubled a step, no 64-bit shift by a variable count,
  // on a Cortex-M0+ an __aeabi_lasr call a step)
  int m = 16;
  for (std::int64_t lim = (one >> 1) + 1; m > 0 && g16 >= lim; lim *= 2) --m;
  std::int64_t ext = 0;
  for (int i = 0; i < 3; ++i) {
    const std::int64_t ex = abs64(div_floor(vs[i]->x, subpixel_one) - xc), ey = abs64(div_floor(vs[i]->y, subpixel_one) - yc);
    ext = ex > ext ? ex : ext;
    ext = ey > ext ? ey : ext;
  }
  ext += 1;
  bool quad = (g16 >> 16) <= (one >> 1) && ext <= fast_phong_max_segment && ext <= (std::int64_t{4} << m);
  // the offsets' powers over the triangle: 1 + |dx| + |dy| + dx^2 / 2 + |dx dy| + dy^2 / 2
  // <= 1 + 2 E_s + 2 E_s^2, E_s = E / 2^m <= 4 (Q30)
  const std::int64_t e_s = quad ? ext << (30 - m) : 0;
  const std::int64_t powers = one + 2 * e_s + 2 * m30(e_s, e_s) + 1;
  // the stored S coefficients' rounding over the triangle: 2^-47 (1 + 2E + 3E^2), Q30 (rounded up)
  // (ext is below 2^16 on the plane kernel, whose corners are inside
  // plane_coordinate_bits: a 64 x 16 product)
  const std::int64_t ext2_3 = ext < (std::int64_t{1} << 16) ? times_small(times_small(ext, 3), static_cast<std::uint32_t>(ext))
                                                            : 3 * ext * ext;
  const std::int64_t s_round = ((1 + 2 * ext + ext2_3) >> 17) + 1;

  // ---- the terms and the bound's coefficients per channel (Q16 LSB)
  constexpr int channels = F.color ? 3 : 1;
  std::int64_t kc[3] = {0, 0, 0};      // sum of weight times third-derivative bound (Q16 LSB per unit^3)
  std::int64_t kq[3] = {0, 0, 0};      // the same with the whole-triangle form's table slope
  // the node values' and coefficients' own error (2^-10 LSB of roundings), and
  // what the pixels' 32-bit steps lose (fast_pixels: fast_block_error units of Q16 LSB)
  std::int64_t e0[3] = {64 + fast_block_error, 64 + fast_block_error, 64 + fast_block_error};
  std::int64_t eq[3] = {64 + fast_block_error, 64 + fast_block_error, 64 + fast_block_error};  // the whole-triangle form's
  std::int64_t wsum[3] = {0, 0, 0};    // the diffuse weights' sum
  std::int64_t wspec[3] = {0, 0, 0};   // the specular weights' sum
  std::int64_t kq_s[3] = {0, 0, 0}, eq_s[3] = {0, 0, 0};  // kq's and eq's specular parts
  fast_phong_segments sg{};
  std::int64_t amb_q24[3];
  for (int c = 0; c < 3; ++c) {
    const std::int64_t amb = mat.ambient[c < channels ? c : 0] > intensity_max_raw ? intensity_max_raw : mat.ambient[c < channels ? c : 0];
    amb_q24[c] = amb << (fast_node_bits - intensity_bits);
    sg.ambient[c] = amb_q24[c];
  }
  std::uint32_t nl = 0;
  std::uint8_t lit_index[fast_phong_max_lights] = {};
  std::int32_t diffuse_w[fast_phong_max_lights][3] = {};
  const bool spec = F.specular && mat.model != specular_model::none;
  bool any_specular = false;  // some light's S may pass the table's s_min somewhere on the triangle
  std::int64_t s3_max = 0;     // the largest |S'''| bound of the specular lights (the per-span form's S range)
  bool blinn = false;
  if constexpr (F.blinn && F.phong_specular) blinn = mat.model == specular_model::blinn;
  else blinn = F.blinn;
  // the whole-triangle coefficients' error (basis_of): 2^-22 of a unit (N.L,
  // N.H) or 2^-17 (R.V), times the offsets' powers, Q30
  const std::int64_t d_phi = m30(std::int64_t{1} << 8, powers) + 1;
  const std::int64_t d_s = m30(std::int64_t{1} << (blinn ? 8 : 13), powers) + 1;
  const std::int64_t r3 = m30(m30(rr, rr), rr) + 1;  // R^3, Q30
  for (std::uint32_t li = 0; li < sc.light_count; ++li) {
    const light& lt = lights[li];
    // N.L has the sign of n.L, linear over the triangle: its extremes are at the vertices
    int lit = 0;
    for (int i = 0; i < 3; ++i) {
      const std::int64_t d = mul_i64_i32(nv[i][0], lt.direction.x) + mul_i64_i32(nv[i][1], lt.direction.y) +
                             mul_i64_i32(nv[i][2], lt.direction.z);  // Q60
      lit += d > (std::int64_t{1} << 40) ? 1 : (d < -(std::int64_t{1} << 40) ? -1 : 0);
    }
    if (lit == -3) continue;     // dark on the whole triangle (as the exact path sees it)
    if (lit != 3) return false;  // the gate N.L > 0 changes inside (or nearly)
    if (nl == fast_phong_max_lights || (spec && nl == fast_phong_max_specular)) return false;
    lit_index[nl] = static_cast<std::uint8_t>(li);
    fast_phong_light& fl = sg.light[nl];
    fl.l[0] = lt.direction.x; fl.l[1] = lt.direction.y; fl.l[2] = lt.direction.z;
    fl.h[0] = lt.half_vector.x; fl.h[1] = lt.half_vector.y; fl.h[2] = lt.half_vector.z;
    const dot_bounds bx = bounds_of(beta_of(lt.direction), c0, rr, ih);
    for (int c = 0; c < 3; ++c) {
      const int cc = c < channels ? c : 0;
      const std::int64_t w = shift_right_round(mul_i32_wide_call(mat.diffuse[cc], lt.intensity[cc]), 16);  // Q16 LSB
      fl.diffuse[c] = static_cast<std::int32_t>(w);
      diffuse_w[nl][c] = static_cast<std::int32_t>(w);
      const std::int64_t kd = m30(w, bx.d3) + 1;  // the diffuse part, the same in both forms
      kc[c] += kd;
      kq[c] += kd;
      e0[c] += (w >> 25) + 1;
      eq[c] += m30(w, d_phi) + 1;
      wsum[c] += w;
    }
    if (spec) {
      std::int64_t s0 = 0, s1 = 0, s3 = 0;  // S at n0', bounds of |S'| and |S'''|
      if (blinn) {
        const dot_bounds bh = bounds_of(beta_of(lt.half_vector), c0, rr, ih);
        s0 = dot_q30(u0, lt.half_vector);
        s1 = bh.d1;
        s3 = bh.d3;
      } else {
        s0 = shift_right_round(times_small(mul_i32_wide_call(dot_q30(u0, lt.direction), u0.z), 2), 30) - lt.direction.z;
        s1 = 2 * (bx.d1 + bz.d1);
        s3 = times_small(bx.d3 + times_small(m30(bx.d2, bz.d1), 3) + times_small(m30(bx.d1, bz.d2), 3) + bz.d3, 2);
      }
      const std::int64_t s_hi = s0 + m30(s1, rr) + (one >> 20);
      s3_max = s3 > s3_max ? s3 : s3_max;
      const std::int64_t slope = table_slope_q30(mat.table, s_hi);
      any_specular = any_specular || s_hi > mat.table.s_min;
      // the whole-triangle form's S exceeds the true S by at most its error:
      // its slope is the table's at s_hi + that error (the table is convex:
      // the largest up to there)
      const std::int64_t s_err = m30(div_nonneg(s3, 6) + 1, r3) + d_s + s_round;
      const std::int64_t slope_q = table_slope_q30(mat.table, s_hi + (s_err < one ? s_err : one));
      // the pixels read S in 32 bits, Q30: the expansion must stay inside |S| < 3/2
      if (s_err >= one / 2) quad = false;
      for (int c = 0; c < 3; ++c) {
        const int cc = c < channels ? c : 0;
        const std::int64_t w = shift_right_round(mul_i32_wide_call(mat.specular, lt.intensity[cc]), 16);  // Q16 LSB
        out.weight[nl][c] = static_cast<std::int32_t>(w);
        wspec[c] += w;
        const std::int64_t ws = m30(w, slope) + 1;  // LSB per unit of S
        kc[c] += m30(ws, s3) + 1;
        e0[c] += (ws >> 25) + 1 + m30(ws, fast_block_error) + 1;  // (the 32-bit steps: units of 2^-30 of S)
        const std::int64_t wq = m30(w, slope_q) + 1;
        kq_s[c] += m30(wq, s3) + 1;
        eq_s[c] += m30(wq, d_s + s_round + fast_block_error) + 1;
      }
      sg.view_l[nl] = lt.direction.z;
    }
    ++nl;
  }
  // the pixels' channel sums in 32 bits (fast_pixels): the specular terms below 2^30 together
  for (int c = 0; c < 3; ++c)
    if (wspec[c] > (std::int64_t{1} << 30)) return false;
  // no S above s_min anywhere: the factor is 0 at every pixel, as on the exact path
  out.specular = static_cast<std::uint8_t>(spec && any_specular ? nl : 0);
  out.table = &mat.table;
  const std::int64_t budget = sc.fast_phong_tolerance_q16 - fast_phong_margin_q16;

  // ---- the whole triangle in one expansion where its bound E_q + C_q R^3,
  // C_q = kq / 6 (Taylor's remainder: sup |f'''| |x - c|^3 / 6), holds (the
  // specular terms only where some S passes s_min: else none is evaluated)
  std::int64_t worst_q = 0;
  for (int c = 0; c < 3 && quad; ++c) {
    const std::int64_t ks = out.specular > 0 ? kq_s[c] : 0, es = out.specular > 0 ? eq_s[c] : 0;
    const std::int64_t e = eq[c] + es + m30(div_nonneg(kq[c] + ks, 6) + 1, r3);
    worst_q = e > worst_q ? e : worst_q;
    quad = wsum[c] <= (std::int64_t{1} << 29) && e <= budget;
  }
  if (quad) {
    out.whole = true;
    fast_phong_quad& p = out.quad;
    p = fast_phong_quad{};
    p.xc = static_cast<std::int32_t>(xc);
    p.yc = static_cast<std::int32_t>(yc);
    std::int64_t a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = scanshade::detail::shift_signed_round(a16[k], 16 - m);
      b[k] = scanshade::detail::shift_signed_round(b16[k], 16 - m);
    }
    const quadratic_basis qb = basis_of(u0, a, b);
    // c is (fx, fy) / 16 px from pixel (xc, yc): in scaled units, Q30 (exact)
    const std::int64_t fxs = fx * (std::int64_t{1} << (26 - m)), fys = fy * (std::int64_t{1} << (26 - m));
    for (int c = 0; c < 3; ++c) p.a[c] = amb_q24[c] << fast_step_bits;
    for (std::uint32_t i = 0; i < nl; ++i) {
      const light& lt = lights[lit_index[i]];
      const taylor2 nlq = recentred(taylor_of(qb, lt.direction), fxs, fys);
      for (int c = 0; c < 3; ++c) add_weighted(p, c, diffuse_w[i][c], nlq, m);
      if (i < out.specular) {
        const taylor2 s = recentred(blinn ? taylor_of(qb, lt.half_vector)
                                          : taylor_rv(taylor_of(qb, lt.direction), taylor_of(qb, vec3_q30{0, 0, q30_one}), lt.direction.z),
                                    fxs, fys);
        add_s(p, 3 + static_cast<int>(i), s, m);
      }
    }
    out.bound_q16 = worst_q + fast_phong_margin_q16;
    return true;
  }

  // ---- else per span: the longest segment, E0 + C L^3 within the budget in
  // every channel, C = kc / (72 sqrt 3) (124.7; 124 taken)
  std::int64_t l3 = std::int64_t{1} << 62;  // L^3, Q30
  for (int c = 0; c < 3; ++c) {
    const std::int64_t room = budget - e0[c];
    // (the pixels read the channels in 32 bits, Q16 LSB: below 2^15 LSB, as the whole-triangle form's)
    if (room <= 0 || wsum[c] > (std::int64_t{1} << 29)) return false;
    const std::int64_t cc = div_nonneg(kc[c], 124) + 1;  // kc >= 0: a sum of bounds
    const std::int64_t t = mul_div_round(room, one, cc);
    l3 = t < l3 ? t : l3;
  }
  const std::int64_t seg = longest_segment(step, l3);
  if (seg < 2) return false;
  sg.max_segment = static_cast<std::int32_t>(seg);
  std::int64_t worst = 0;
  {
    const std::int64_t len3 = segment_cube_q30(step, sg.max_segment);
    for (int c = 0; c < 3; ++c) {
      const std::int64_t e = e0[c] + m30(div_nonneg(kc[c], 124) + 1, len3);
      worst = e > worst ? e : worst;
    }
    // the pixels read S in 32 bits, Q30: its quadratics must stay inside |S| < 3/2
    if (out.specular > 0 && m30(div_nonneg(s3_max, 124) + 1, len3) >= one / 2) return false;
  }
  sg.lights = static_cast<std::uint8_t>(nl);
  sg.blinn = blinn;
  sg.sign = static_cast<std::int8_t>(sign);
  out.whole = false;
  out.seg = sg;
  out.bound_q16 = worst + fast_phong_margin_q16;
  return true;
}

namespace detail {

// The channels (Q24 LSB) and each specular light's S (Q30) at one normal
// (Q30, as interpolated: not unit, not yet flipped for a back face).
struct fast_node {
  std::int64_t v[3 + fast_phong_max_specular];  // 0..2 the channels, 3.. the lights' S (a span's lanes, in order)
};

// P: the product of two values (plain, or mul32 where both fit int32).
template <features F, typename P>
SCANSHADE_HOT inline void fast_node_with(fast_node& out, const fast_phong_terms& q, std::int64_t mx, std::int64_t my,
                                         std::int64_t mz, std::int64_t inv, P prod) {
  const std::int64_t ux = prod(mx, inv) >> 30, uy = prod(my, inv) >> 30, uz = prod(mz, inv) >> 30;  // Q30 unit normal
  for (std::uint32_t i = 0; i < fast_phong_max_specular; ++i) out.v[3 + i] = 0;  // every field written (the span's nodes are not zero-filled)
  out.v[0] = q.seg.ambient[0];
  out.v[1] = q.seg.ambient[1];
  out.v[2] = q.seg.ambient[2];
  constexpr int down = 30 + 16 - fast_node_bits;  // Q16 LSB * Q30 -> Q24 LSB
  for (std::uint32_t i = 0; i < q.seg.lights; ++i) {
    const fast_phong_light& fl = q.seg.light[i];
    const std::int64_t x = (prod(ux, fl.l[0]) + prod(uy, fl.l[1]) + prod(uz, fl.l[2])) >> 30;  // N.L, Q30
    out.v[0] += prod(fl.diffuse[0], x) >> down;
    out.v[1] += prod(fl.diffuse[1], x) >> down;
    out.v[2] += prod(fl.diffuse[2], x) >> down;
    if constexpr (F.specular) {
      if (i < q.specular) {
        if (q.seg.blinn) out.v[3 + i] = (prod(ux, fl.h[0]) + prod(uy, fl.h[1]) + prod(uz, fl.h[2])) >> 30;
        else out.v[3 + i] = ((2 * prod(x, uz)) >> 30) - q.seg.view_l[i];
      }
    }
  }
}

template <features F>
SCANSHADE_HOT inline void fast_node_at(fast_node& out, const fast_phong_terms& q, std::int64_t mx, std::int64_t my,
                                       std::int64_t mz) {
  auto plain = [](std::int64_t a, std::int64_t b) SCANSHADE_HOT_LAMBDA { return a * b; };
  if constexpr (wide_mul16) {
    // The interpolated normal's components, 1/|n| and so the unit normal's
    // components and N.L, N.H are inside int32 (|n| about 1 in Q30; the
    // weights are int32): each product is then a 32 x 32 one, the same
    // integer. Any operand outside (checked: the normal and 1/|n|) takes the
    // plain products.
    if (fits_i32(mx) && fits_i32(my) && fits_i32(mz)) {
      const std::int64_t l2 = mul32(mx, mx) + mul32(my, my) + mul32(mz, mz);  // Q60, below 2^61 (interpolated unit normals)
      const std::int64_t inv = times_sign(rsqrt_fixed<60, 30>(static_cast<std::uint64_t>(l2)), q.seg.sign);
      // |inv| < 2^31 - 2^30 (so |n| > 2/3): the unit normal's components then stay inside int32
      if (inv < (std::int64_t{3} << 29) && inv > -(std::int64_t{3} << 29)) {
        fast_node_with<F>(out, q, mx, my, mz, inv, [](std::int64_t a, std::int64_t b) SCANSHADE_HOT_LAMBDA { return mul32(a, b); });
        return;
      }
      fast_node_with<F>(out, q, mx, my, mz, inv, plain);
      return;
    }
  }
  const std::int64_t l2 = mx * mx + my * my + mz * mz;  // Q60, below 2^61 (interpolated unit normals)
  const std::int64_t inv = times_sign(rsqrt_fixed<60, 30>(static_cast<std::uint64_t>(l2)), q.seg.sign);
  fast_node_with<F>(out, q, mx, my, mz, inv, plain);
}

// A segment's quadratics at its first pixel: each lane's value v and its
// first and second forward differences d, dd, exact (lanes 0..2 the
// channels, Q40 LSB; 3 and 4 the specular lights' S, Q46).
struct fast_quadratics {
  std::int64_t v[5], d[5], dd[5];
};

// The four 32-bit lanes stepped together inside a block (the channels and
// the first light's S): one SIMD register where the target has them, four
// plain words elsewhere (GCC lowers a vector type on a target without SIMD
// through copies on the stack). The same integers either way.
typedef std::uint32_t fast_u32x4 __attribute__((vector_size(16)));
struct fast_words4 {
  std::uint32_t e0, e1, e2, e3;
  [[gnu::always_inline]] constexpr std::uint32_t operator[](int k) const { return k == 0 ? e0 : k == 1 ? e1 : k == 2 ? e2 : e3; }
  [[gnu::always_inline]] constexpr fast_words4& operator+=(const fast_words4& o) {
    e0 += o.e0; e1 += o.e1; e2 += o.e2; e3 += o.e3;
    return *this;
  }
};
template <features F>
using fast_lanes32 = std::conditional_t<(F.span_lanes > 1), fast_u32x4, fast_words4>;

// A set whose fast Phong blocks go eight pixels at a time (x86-64 with AVX2,
// RGB565 without dither; span_phong_lanes.hpp says why these conditions)
template <features F>
inline constexpr bool fast_phong_blocks = lanes::phong_lanes_isa && F.span_lanes > 1 && is_rgb565(F.format) && !F.dither && F.color;

#if defined(__AVX2__)
// One block of fast_pixels, eight lanes: pixels x..x+count-1 (count 1..8, x + 8
// within the row). Lane i holds c + i dc + i (i - 1) / 2 ddc, which is what
// the scalar loop's i steps give (modulo 2^32), then the scalar pixel's
// integers: the specular factor (lanes::specular_lanes: the table's index
// scale below 2^31), the weighted terms' floor (both operands non-negative:
// the unsigned product), the rounding, clamping and packing, and the depth
// test on z32, the depth at x with its rounding half (inside 0..2^31 on the
// span: no clamp). Returns the pixels written.
template <features F, int DepthBits, int NS>
[[gnu::always_inline]] inline int fast_block_lanes(std::uint16_t* crow, [[maybe_unused]] std::uint16_t* zrow, int x, int count,
                                                   const fast_phong_terms& q, const std::uint32_t* c, const std::uint32_t* dc,
                                                   const std::uint32_t* ddc, [[maybe_unused]] std::uint32_t z32,
                                                   [[maybe_unused]] std::uint32_t dz32) {
  using lanes::i32x8;
  using lanes::u32x8;
  const u32x8 iv = {0, 1, 2, 3, 4, 5, 6, 7}, tv = {0, 0, 1, 3, 6, 10, 15, 21};
  auto lane = [&](int k) { return reinterpret_cast<i32x8>(u32x8{} + c[k] + iv * dc[k] + tv * ddc[k]); };
  i32x8 ch[3] = {lane(0), lane(1), lane(2)};  // Q16 LSB
  if constexpr (F.specular && NS > 0) {
    for (int l = 0; l < NS; ++l) {
      i32x8 sv = lane(3 + l);
      sv = sv < -q30_one ? i32x8{} - q30_one : sv;
      sv = sv > q30_one ? i32x8{} + q30_one : sv;
      const auto f = reinterpret_cast<__m256i>(lanes::specular_lanes(*q.table, sv));
      const __m256i fo = _mm256_srli_epi64(f, 32);
      for (int k = 0; k < 3; ++k) {
        const __m256i w = _mm256_set1_epi64x(q.weight[l][k]);
        ch[k] += lanes::join(_mm256_srli_epi64(_mm256_mul_epu32(f, w), 30), _mm256_srli_epi64(_mm256_mul_epu32(fo, w), 30));
      }
    }
  }
  constexpr bool swap = F.format == pixel_format::rgb565_be && std::endian::native == std::endian::little;
  lanes::u16x8 zn{};
  if constexpr (F.depth_test) zn = __builtin_convertvector((u32x8{} + z32 + iv * dz32) >> DepthBits, lanes::u16x8);
  return lanes::store_block<swap, F.depth_test>(crow, zrow, x, count, ch, zn);
}
#endif

// The pixels xs..last of one segment, from its quadratics at xs (z stepped
// past them). The pixels go in blocks of fast_block: at a block's first
// pixel each lane's value and differences are cut to 32 bits in the formats
// the pixel reads (the channels Q16 LSB, S Q30: floor, modulo 2^32) and
// stepped by 32-bit additions inside the block; the exact 64-bit values move
// on to the next block (v + 8 d + 28 dd, d + 8 dd: no drift from block to
// block). Inside a block the i-th pixel's value is
// below the exact quadratic's by less than 1 + i + i (i - 1) / 2 <= 29 units
// of its format (the three cut fractions, summed over the steps):
// fast_block_error, in the set-up's E0; setup_phong_fast keeps every value
// inside its 32-bit format (the channels below 2^15 LSB, |S| below 3/2).
// (On a Cortex-M0+ the 64-bit forward differences of every pixel were a
// third of a fast Phong frame.)
template <features F, int DepthBits, int NS, bool Clamp>
SCANSHADE_HOT inline std::uint64_t fast_pixels(const band_target& t, const fast_phong_terms& q, bool dither, int row, int xs, int last,
                                               std::int64_t& z, std::int64_t dz, const fast_quadratics& in) {
  [[maybe_unused]] std::uint16_t* zrow = depth_row<F>(t, row);
  [[maybe_unused]] std::uint16_t* const crow =
      is_rgb565(F.format) ? static_cast<std::uint16_t*>(t.color) + static_cast<std::ptrdiff_t>(row) * t.stride : nullptr;
  [[maybe_unused]] const specular_table& table = *q.table;
  constexpr int lanes = 3 + NS;
  constexpr int cdown = fast_node_bits + fast_step_bits - 16;  // Q40 LSB -> Q16 LSB
  constexpr int sdown = fast_step_bits;                        // Q46 -> Q30
  static_assert(fast_block == 8, "the block's steps below: 8 d + 28 dd, 8 dd, 64 dd");
  [[maybe_unused]] const std::int64_t w00 = q.weight[0][0], w01 = q.weight[0][1], w02 = q.weight[0][2];
  [[maybe_unused]] const std::int64_t w10 = q.weight[1][0], w11 = q.weight[1][1], w12 = q.weight[1][2];
  // the exact values at the block's first pixel and their first difference (modulo 2^64)
  std::uint64_t v[lanes], d[lanes];
  for (int k = 0; k < lanes; ++k) {
    v[k] = static_cast<std::uint64_t>(in.v[k]);
    d[k] = static_cast<std::uint64_t>(in.d[k]);
  }
  auto cut = []<int down>(std::uint64_t a) SCANSHADE_HOT_LAMBDA {
    return static_cast<std::uint32_t>(static_cast<std::uint64_t>(static_cast<std::int64_t>(a) >> down));
  };
  auto cc = [&](std::uint64_t a) SCANSHADE_HOT_LAMBDA { return cut.template operator()<cdown>(a); };
  auto cs = [&](std::uint64_t a) SCANSHADE_HOT_LAMBDA { return cut.template operator()<sdown>(a); };
  std::uint64_t written = 0;
  // eight lanes a block where the set has them and the span's values allow
  // (else, and at a row's end, the scalar loop below: the same integers)
  [[maybe_unused]] bool blocks = false;
  [[maybe_unused]] std::uint32_t z32 = 0, dz32 = 0;
  if constexpr (fast_phong_blocks<F>) {
    blocks = NS == 0 || table.index_scale < (std::int64_t{1} << 31);
    if constexpr (F.depth_test) {
      static_assert(DepthBits <= 16, "a depth inside 0..65535 with its rounding half in 32 bits");
      blocks = blocks && !Clamp && fits_i32(dz);
      z32 = static_cast<std::uint32_t>(z + (1 << (DepthBits - 1)));
      dz32 = static_cast<std::uint32_t>(dz);
    }
  }
  // the exact values at the next block's first pixel
  auto next_block = [&]() __attribute__((always_inline)) {
    for (int k = 0; k < lanes; ++k) {  // v + 8 d + 28 dd, d + 8 dd (shifts: no multiply call at -Os)
      const auto ddk = static_cast<std::uint64_t>(in.dd[k]);
      v[k] += (d[k] << 3) + (ddk << 5) - (ddk << 2);
      d[k] += ddk << 3;
    }
  };
  for (int x = xs; x <= last;) {
    const int end = last - x >= fast_block ? x + fast_block - 1 : last;  // the block's last pixel
#if defined(__AVX2__)
    if constexpr (fast_phong_blocks<F>) {
      if (blocks && x + lanes::width <= t.width) {
        // (the lanes cut straight from the 64-bit values: a span of the
        // sphere's whole-triangle form is often one block)
        std::uint32_t cl[lanes], dcl[lanes], ddcl[lanes];
        for (int k = 0; k < lanes; ++k) {
          const auto ddk = static_cast<std::uint64_t>(in.dd[k]);
          cl[k] = k < 3 ? cc(v[k]) : cs(v[k]);
          dcl[k] = k < 3 ? cc(d[k]) : cs(d[k]);
          ddcl[k] = k < 3 ? cc(ddk) : cs(ddk);
        }
        const int count = end - x + 1;
        written += static_cast<std::uint64_t>(fast_block_lanes<F, DepthBits, NS>(crow, zrow, x, count, q, cl, dcl, ddcl,
                                                                                 z32 + static_cast<std::uint32_t>(x - xs) * dz32, dz32));
        z += dz * count;
        x = end + 1;
        if (x <= last) next_block();
        continue;
      }
    }
#endif
    constexpr int s0 = NS > 0 ? 3 : 0;  // (the lane read where NS > 0)
    fast_lanes32<F> c{cc(v[0]), cc(v[1]), cc(v[2]), NS > 0 ? cs(v[s0]) : 0u};
    fast_lanes32<F> dc{cc(d[0]), cc(d[1]), cc(d[2]), NS > 0 ? cs(d[s0]) : 0u};
    const fast_lanes32<F> ddc{cc(static_cast<std::uint64_t>(in.dd[0])), cc(static_cast<std::uint64_t>(in.dd[1])),
                              cc(static_cast<std::uint64_t>(in.dd[2])), NS > 0 ? cs(static_cast<std::uint64_t>(in.dd[s0])) : 0u};
    [[maybe_unused]] std::uint32_t c4 = 0, dc4 = 0, ddc4 = 0;  // the second specular light's S
    if constexpr (NS > 1) {
      c4 = cs(v[4]);
      dc4 = cs(d[4]);
      ddc4 = cs(static_cast<std::uint64_t>(in.dd[4]));
    }
    for (; x <= end; ++x, z += dz, c += dc, dc += ddc, c4 += dc4, dc4 += ddc4) {
      if constexpr (F.depth_test) {
        const std::int64_t zr = (z + (1 << (DepthBits - 1))) >> DepthBits;
        const auto z16 = static_cast<int>(Clamp ? clamp_i64(zr, 0, 65535) : zr);
        if (z16 >= zrow[x]) continue;
        zrow[x] = static_cast<std::uint16_t>(z16);
      }
      // Q16 LSB, in 32 bits: the channels below 2^30 (set-up: 2^14 LSB), each
      // specular term below its weight (2^30: 64 x 255 LSB), the sum below 2^31
      std::int32_t r = static_cast<std::int32_t>(c[0]), g = static_cast<std::int32_t>(c[1]), b = static_cast<std::int32_t>(c[2]);
      if constexpr (F.specular && NS > 0) {
        const std::int64_t f = specular_factor_q30(table, clamp_s_q30(static_cast<std::int32_t>(c[3])));
        // the weights are int32 and the factor is in [0, 2^30]: 32 x 32 products
        r += static_cast<std::int32_t>(mul32(w00, f) >> 30);
        g += static_cast<std::int32_t>(mul32(w01, f) >> 30);
        b += static_cast<std::int32_t>(mul32(w02, f) >> 30);
        if constexpr (NS > 1) {
          const std::int64_t f1s = specular_factor_q30(table, clamp_s_q30(static_cast<std::int32_t>(c4)));
          r += static_cast<std::int32_t>(mul32(w10, f1s) >> 30);
          g += static_cast<std::int32_t>(mul32(w11, f1s) >> 30);
          b += static_cast<std::int32_t>(mul32(w12, f1s) >> 30);
        }
      }
      const auto ri = static_cast<int>((r + (1 << 15)) >> 16), gi = static_cast<int>((g + (1 << 15)) >> 16),
                 bi = static_cast<int>((b + (1 << 15)) >> 16);
      // one test for the common case: all three inside 0..255 (no clamping)
      if constexpr (is_rgb565(F.format) && !F.dither) {
        // (store_pixel's RGB565 pixel without dither, into the row taken once:
        // on a Cortex-M0+ the call and its row product were a tenth of a pixel)
        if (((ri | gi | bi) & ~0xff) == 0) crow[x] = target_order<F>(pack_rgb565(ri, gi, bi));
        else crow[x] = target_order<F>(pack_rgb565(clamp_u8(ri), clamp_u8(gi), clamp_u8(bi)));
      } else {
        if (((ri | gi | bi) & ~0xff) == 0) store_pixel<F>(t, x, row, ri, gi, bi, dither);
        else store_pixel<F>(t, x, row, clamp_u8(ri), clamp_u8(gi), clamp_u8(bi), dither);
      }
      ++written;
    }
    if (x <= last) next_block();
  }
  return written;
}

// One span of a fast Phong triangle, pixels xa..xb of a row: n_first the
// normal plane's values at xa (Q46), n_step its step per pixel. The span is
// cut into at most q.seg.max_segment-pixel segments; each one's quadratics go
// through the exact values at its ends and middle and are stepped by
// forward differences (fast_pixels: exact in 64 bits from block to block, no
// drift beyond the coefficients' truncation, one unit of 2^-16 of a node
// unit per step and difference: below 2^-27 of S and 2^-21 LSB over 1024
// pixels, inside E0; in 32 bits inside a block, fast_block_error).
// NS: the specular lights; Clamp: depth may leave 0..65535 on the span.
template <features F, int DepthBits, int NS, bool Clamp>
inline std::uint64_t phong_fast_span_of(const band_target& t, const fast_phong_terms& q, bool dither, int row, int xa, int xb,
                                        std::int64_t z, std::int64_t dz, const std::int64_t* n_first, const std::int64_t* n_step) {
  [[maybe_unused]] const specular_table& table = *q.table;
  // the node at pixel xa + t2 / 2 (t2 may be odd: a segment's middle)
  auto node = [&](std::int64_t t2, fast_node& nd) SCANSHADE_HOT_LAMBDA {
    constexpr int down = fast_plane_extra_bits + 1;
    // t2 is below 2^12 (twice a span's length): 64 x 32 products (wide.hpp), the plain ones' integers
    const auto t2n = static_cast<std::int32_t>(t2);
    fast_node_at<F>(nd, q, shift_right_round(2 * n_first[0] + mul_i64_i32(n_step[0], t2n), down),
                    shift_right_round(2 * n_first[1] + mul_i64_i32(n_step[1], t2n), down),
                    shift_right_round(2 * n_first[2] + mul_i64_i32(n_step[2], t2n), down));
  };
  constexpr std::int64_t up = std::int64_t{1} << fast_step_bits;
  std::uint64_t written = 0;
  // (not zero-filled: node() writes every field; on ARMv6-M the three
  // fills were a memset call each a span)
  fast_node f0, fm, f1;
  node(0, f0);
  const int n = xb - xa;
  // most spans are one segment: no division for them (the same segments)
  int segments = 1, base = n, extra = 0;
  if (n > q.seg.max_segment) {
    // positive operands, divided unsigned (div_floor says why)
    const auto un = static_cast<unsigned>(n), um = static_cast<unsigned>(q.seg.max_segment);
    segments = static_cast<int>((un + um - 1) / um);
    base = static_cast<int>(un / static_cast<unsigned>(segments));
    extra = static_cast<int>(un % static_cast<unsigned>(segments));
  }
  int xs = xa;
  for (int j = 0; j < segments; ++j) {
    const int w = base + (j < extra ? 1 : 0);
    const int xe = xs + w;
    // (lanes 3 + NS on: the others are not read)
    fast_quadratics qd;
    auto lane_of = [](const fast_node& nd, int k) { return nd.v[k]; };
    constexpr int lanes = 3 + NS;
    for (int k = 0; k < lanes; ++k) {
      qd.v[k] = lane_of(f0, k) * up;
      qd.d[k] = qd.dd[k] = 0;
    }
    if (w == 1) {
      node(2 * (xe - xa), f1);
      for (int k = 0; k < lanes; ++k) qd.d[k] = (lane_of(f1, k) - lane_of(f0, k)) * up;
    } else if (w > 1) {
      node(2 * (xe - xa), f1);
      node(2 * (xs - xa) + w, fm);
      // p(t) = f0 + A t + B t^2: A = (4 fm - 3 f0 - f1) / w, B = 2 (f0 - 2 fm + f1) / w^2;
      // first difference A + B, second 2 B, in 64 bits (node differences below 2^35,
      // w at most 2^10: the numerators stay below 2^62), truncated
      // w^2 at most 2^20: one reciprocal for the segment's divisions (wide.hpp: div_by, the
      // same truncated quotients; the division itself where a 64-bit divide is cheap)
      const divisor_u32 w2 = divisor_of(static_cast<std::uint32_t>(w) * static_cast<std::uint32_t>(w));
      for (int k = 0; k < lanes; ++k) {
        const std::int64_t a0 = lane_of(f0, k), am = lane_of(fm, k), a1 = lane_of(f1, k);
        const std::int64_t s2 = a0 - 2 * am + a1, sa = 4 * am - 3 * a0 - a1;
        qd.d[k] = div_by((mul_i64_i32(sa, w) + 2 * s2) * up, w2);
        qd.dd[k] = div_by(4 * s2 * up, w2);
      }
    }
    const int last = j + 1 == segments ? xe : xe - 1;
    // a segment whose S stays at or below s_min (the quadratic is within |f0 - 2 fm + f1| / 2 of
    // the chord) has a specular factor of 0 at every pixel: the loop without it writes the same pixels
    bool lit = NS > 0;
    if constexpr (NS > 0) {
      const std::int64_t smin = table.s_min;
      auto below = [&](std::int64_t a0, std::int64_t am, std::int64_t a1) {
        const std::int64_t s2 = a0 - 2 * am + a1;
        return (a0 > a1 ? a0 : a1) + ((s2 < 0 ? -s2 : s2) + 1) / 2 <= smin;
      };
      const bool quiet0 = w > 1 ? below(f0.v[3], fm.v[3], f1.v[3]) : (f0.v[3] <= smin && (w == 0 || f1.v[3] <= smin));
      bool quiet1 = true;
      if constexpr (NS > 1) quiet1 = w > 1 ? below(f0.v[4], fm.v[4], f1.v[4]) : (f0.v[4] <= smin && (w == 0 || f1.v[4] <= smin));
      lit = !(quiet0 && quiet1);
    }
    if (lit) written += fast_pixels<F, DepthBits, NS, Clamp>(t, q, dither, row, xs, last, z, dz, qd);
    else written += fast_pixels<F, DepthBits, 0, Clamp>(t, q, dither, row, xs, last, z, dz, qd);
    if (j + 1 < segments) f0 = f1;
    xs = xe;
  }
  return written;
}

// A whole-triangle form's quadratics along its rows, dy rows below the
// expansion's pixel: per lane A = a + by dy + cyy dy^2, B = bx + cxy dy and
// A's step to the next row, by + cyy (2 dy + 1). The caller keeps one a
// triangle's rows (draw_triangle, once a band); the next row's are the
// previous row's stepped (the same integers, modulo 2^64), so a span takes
// three 64 x 32 products a lane (B dx, cxx dx^2, cxx (2 dx + 1)), not six.
struct fast_quad_rows {
  std::int64_t a[5] = {}, b[5] = {}, da[5] = {};  // (zero: a triangle's lanes are set before they are read)
  std::int32_t dy = 0;
  bool set = false;
};

// One span of a whole-triangle fast Phong triangle, pixels xa..xb of a row
// dy rows below the expansion's pixel: each lane's quadratic and its first
// and second differences at xa, exact integers (fast_pixels steps them).
template <features F, int DepthBits, int NS, bool Clamp>
SCANSHADE_HOT inline std::uint64_t phong_quad_span_of(const band_target& t, const fast_phong_terms& q, bool dither, int row, std::int32_t dy,
                                        int xa, int xb, std::int64_t z, std::int64_t dz, fast_quad_rows& rows) {
  const fast_phong_quad& p = q.quad;
  constexpr int lanes = 3 + NS;  // (lanes 3 + NS set: the others are not read)
  if (rows.set && dy == rows.dy + 1) {
    for (int k = 0; k < lanes; ++k) {
      rows.a[k] += rows.da[k];
      rows.da[k] += 2 * p.cyy[k];
      rows.b[k] += p.cxy[k];
    }
  } else if (!rows.set || dy != rows.dy) {
    const std::int32_t dy2 = dy * dy, dy21 = 2 * dy + 1;
    for (int k = 0; k < lanes; ++k) {
      rows.a[k] = p.a[k] + mul_i64_i32(p.by[k], dy) + mul_i64_i32(p.cyy[k], dy2);
      rows.b[k] = p.bx[k] + mul_i64_i32(p.cxy[k], dy);
      rows.da[k] = p.by[k] + mul_i64_i32(p.cyy[k], dy21);
    }
  }
  rows.dy = dy;
  rows.set = true;
  const std::int32_t dx = xa - p.xc, dx2 = dx * dx, dx21 = 2 * dx + 1;
  fast_quadratics qd;
  for (int k = 0; k < lanes; ++k) {
    qd.v[k] = rows.a[k] + mul_i64_i32(rows.b[k], dx) + mul_i64_i32(p.cxx[k], dx2);
    qd.d[k] = rows.b[k] + mul_i64_i32(p.cxx[k], dx21);
    qd.dd[k] = 2 * p.cxx[k];
  }
  return fast_pixels<F, DepthBits, NS, Clamp>(t, q, dither, row, xa, xb, z, dz, qd);
}

template <features F, int DepthBits, int NS, bool Clamp>
inline std::uint64_t phong_fast_span_ns(const band_target& t, const fast_phong_terms& q, bool dither, int row, std::int64_t frame_row,
                                        int xa, int xb, std::int64_t z, std::int64_t dz, const std::int64_t* n_first,
                                        const std::int64_t* n_step, fast_quad_rows& rows) {
  if (q.whole)
    return phong_quad_span_of<F, DepthBits, NS, Clamp>(t, q, dither, row, static_cast<std::int32_t>(frame_row - q.quad.yc), xa, xb,
                                                       z, dz, rows);
  return phong_fast_span_of<F, DepthBits, NS, Clamp>(t, q, dither, row, xa, xb, z, dz, n_first, n_step);
}

template <features F, int DepthBits>
inline std::uint64_t phong_fast_span(const band_target& t, const fast_phong_terms& q, bool dither, int row, std::int64_t frame_row,
                                     int xa, int xb, std::int64_t z, std::int64_t dz, const std::int64_t* n_first,
                                     const std::int64_t* n_step, fast_quad_rows& rows) {
  // depth inside 0..65535 at both ends: inside on the whole span (linear), no clamping
  const std::int64_t ze = z + mul_i64_i32(dz, xb - xa);
  constexpr std::int64_t zhi = (std::int64_t{65535} << DepthBits) + (1 << (DepthBits - 1)) - 1;
  const bool clamp = !(z >= 0 && ze >= 0 && z <= zhi && ze <= zhi);
  const std::uint32_t ns = F.specular ? q.specular : 0;
  if (clamp) {
    if (ns == 0) return phong_fast_span_ns<F, DepthBits, 0, true>(t, q, dither, row, frame_row, xa, xb, z, dz, n_first, n_step, rows);
    if constexpr (F.specular) {
      if (ns == 1) return phong_fast_span_ns<F, DepthBits, 1, true>(t, q, dither, row, frame_row, xa, xb, z, dz, n_first, n_step, rows);
      return phong_fast_span_ns<F, DepthBits, 2, true>(t, q, dither, row, frame_row, xa, xb, z, dz, n_first, n_step, rows);
    }
  } else {
    if (ns == 0) return phong_fast_span_ns<F, DepthBits, 0, false>(t, q, dither, row, frame_row, xa, xb, z, dz, n_first, n_step, rows);
    if constexpr (F.specular) {
      if (ns == 1) return phong_fast_span_ns<F, DepthBits, 1, false>(t, q, dither, row, frame_row, xa, xb, z, dz, n_first, n_step, rows);
      return phong_fast_span_ns<F, DepthBits, 2, false>(t, q, dither, row, frame_row, xa, xb, z, dz, n_first, n_step, rows);
    }
  }
  return 0;
}

}  // namespace detail

}  // namespace scanshade::core
