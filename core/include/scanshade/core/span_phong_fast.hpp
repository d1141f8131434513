// Fast Phong (after Bishop and Weimer, "Fast Phong Shading", SIGGRAPH 1986):
// per triangle, a second-order Taylor expansion in screen x and y of each
// light's diffuse term N.L and specular term S (N.H, or R.V) about a pixel
// near the centroid, evaluated by forward differences: per pixel two
// additions per colour channel (ambient plus every light's diffuse, summed
// into one quadratic per channel), two per specular light, a table look-up
// and one multiply per channel for the specular power. No per-pixel
// division, no 1/sqrt.
//
// Error bound (set-up, per triangle, integers only). The normals interpolated
// over the triangle, scaled by k0 = 1/|n0| (n0 the normal at the expansion
// pixel), lie on one affine plane of normal space, inside the ball of radius
// R = max_i |k0 N_i - n0'| about the unit n0'. phi(n) = n.V/|n| along a unit-
// speed line in that plane has (r = |n|, c = n.u/r, beta = |u.V| <= |V x k|)
//
//   phi''' = r^-3 [phi (9c - 15c^3) + 3 beta (3c^2 - 1)]
//
// and r >= h = |n0'.k| (k the plane's unit normal), |c| <= (c0 + s)/h at
// distance s from n0' (c0 = |n0' x k|). The Taylor remainder along the ray,
// int_0^R phi'''(s) (R - s)^2 / 2 ds, is then at most
//
//   dX <= [9 (c0 R^3/6 + R^4/24) / h + beta f2 R^3 / 2] / h^3,  f2 = 1 (c <= 0.8) else 2.
//
// R.V = 2 (N.L)(N.V) - L.V is a product: its remainder is bounded with the
// first three derivative bounds of both factors (Leibniz). N.L has the sign
// of the linearly interpolated n.L, so its sign over the triangle is read at
// the vertices: a light whose N.L changes sign on the triangle (the gate of
// the specular term) sends it to the exact path; one dark everywhere
// contributes nothing. The
// specular power is the material's table: its slope at the top of the
// triangle's S range (the table is convex, so that is its largest) times dS
// bounds the specular error. With the fixed-point margin (the coefficients'
// rounding, 2^-48 per term, times the squared extent) the bound per channel,
//
//   sum_l kd Od Il dX_l + ks 255 Il slope_l dS_l,
//
// must stay inside the budget, the tolerance less 0.5 LSB (the final
// rounding) and 0.05 LSB (the exact path's own error: the table, 1/sqrt):
// then the fast triangle is within the tolerance of per-pixel Phong in
// double precision. Otherwise the triangle takes the exact path.
#pragma once

#include <cstdint>

#include "scanshade/core/features.hpp"
#include "scanshade/core/frame.hpp"
#include "scanshade/core/illumination.hpp"
#include "scanshade/core/math.hpp"
#include "scanshade/core/pixel.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/core/wide.hpp"

namespace scanshade::core {

inline constexpr int fast_plane_extra_bits = 16;  // the planes' bits below their attribute's format (setup.hpp: edge_extra_bits)

inline constexpr int fast_phong_bits = 48;        // fraction bits of the expansions of N.L and S
inline constexpr int fast_phong_lsb_bits = 40;    // fraction bits of the per-channel intensity expansions (LSB)
inline constexpr std::uint32_t fast_phong_max_specular = 2;  // specular lights on the fast path
// What the tolerance must leave for the final rounding (0.5) and the exact
// path's own error (table and 1/sqrt, below 0.05 at any shininess), Q16 LSB.
inline constexpr std::int64_t fast_phong_margin_q16 = (std::int64_t{55} << 16) / 100;

// c0 + cs s + ct t + css s^2 + cst s t + ctt t^2 about pixel (xc, yc).
struct quad_poly {
  std::int64_t c0, cs, ct, css, cst, ctt;
};

struct fast_phong_terms {
  std::int32_t xc, yc;
  std::uint8_t specular_lights;
  quad_poly channel[3];                            // ambient + diffuse, Q40 LSB
  quad_poly s[fast_phong_max_specular];            // S, Q48
  std::int32_t weight[fast_phong_max_specular][3]; // ks 255 Il_c, Q16 LSB
  const specular_table* table;
  std::int64_t bound_q16;                          // the bound used (for tests)
};

namespace detail {

constexpr std::int64_t m48(std::int64_t a, std::int64_t b) { return mul_shift_round(a, b, fast_phong_bits); }
constexpr std::int64_t m30(std::int64_t a, std::int64_t b) { return mul_shift_round(a, b, 30); }
constexpr std::int64_t abs64(std::int64_t v) { return v < 0 ? -v : v; }

// A vector with 48 fraction bits.
struct v48 {
  std::int64_t x, y, z;
};
constexpr std::int64_t dot48(const v48& a, const v48& b) { return m48(a.x, b.x) + m48(a.y, b.y) + m48(a.z, b.z); }

// The expansion of phi = n.V/|n| (n = n0' + a' s + b' t, |n0'| = 1), Q48.
struct expansion_frame {
  v48 n0, a, b;
  std::int64_t us, ut, qss, qst, qtt;  // n0.a, n0.b, a.a, a.b, b.b
};

constexpr quad_poly expand_unit_dot(const expansion_frame& f, const v48& v) {
  const std::int64_t l0 = dot48(f.n0, v), ls = dot48(f.a, v), lt = dot48(f.b, v);
  const std::int64_t wss = -f.qss / 2 + 3 * m48(f.us, f.us) / 2;
  const std::int64_t wst = -f.qst + 3 * m48(f.us, f.ut);
  const std::int64_t wtt = -f.qtt / 2 + 3 * m48(f.ut, f.ut) / 2;
  return {l0,
          ls - m48(l0, f.us),
          lt - m48(l0, f.ut),
          m48(l0, wss) - m48(ls, f.us),
          m48(l0, wst) - m48(ls, f.ut) - m48(lt, f.us),
          m48(l0, wtt) - m48(lt, f.ut)};
}

// The second-order part of the product of two expansions.
constexpr quad_poly product_truncated(const quad_poly& x, const quad_poly& z) {
  return {m48(x.c0, z.c0),
          m48(x.c0, z.cs) + m48(x.cs, z.c0),
          m48(x.c0, z.ct) + m48(x.ct, z.c0),
          m48(x.c0, z.css) + m48(x.cs, z.cs) + m48(x.css, z.c0),
          m48(x.c0, z.cst) + m48(x.cs, z.ct) + m48(x.ct, z.cs) + m48(x.cst, z.c0),
          m48(x.c0, z.ctt) + m48(x.ct, z.ct) + m48(x.ctt, z.c0)};
}

// Derivative bounds of phi = n.V/|n| along unit-speed lines of the plane
// (Q30): d1, d2, d3, and the remainder bound dr of its expansion.
struct dot_bounds {
  std::int64_t d1, d2, d3, rem;
};

// beta: |V x k|; c0, R as above, ih = 1/h, r3 = R^3 (Q30).
constexpr dot_bounds bounds_of(std::int64_t beta, std::int64_t c0, std::int64_t r, std::int64_t ih, std::int64_t r3) {
  constexpr std::int64_t one = q30_one;
  const std::int64_t ih2 = m30(ih, ih), ih3 = m30(ih2, ih);
  std::int64_t cm = m30(c0 + r, ih);
  if (cm > one) cm = one;
  const std::int64_t f2 = cm <= (one / 5) * 4 ? one : 2 * one;
  dot_bounds d{};
  d.d1 = m30(beta + cm, ih);
  d.d2 = m30(f2 + 2 * m30(beta, cm), ih2);
  d.d3 = m30(9 * cm + 3 * m30(beta, f2), ih3);
  const std::int64_t ray = m30(9 * (c0 * 4 + r) / 24, m30(r3, ih)) + m30(m30(beta, f2), r3) / 2;
  d.rem = m30(ray, ih3) + 1;
  return d;
}

constexpr std::int64_t poly_at(const quad_poly& p, std::int64_t s, std::int64_t t) {
  return p.c0 + s * (p.cs + p.css * s + p.cst * t) + t * (p.ct + p.ctt * t);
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

constexpr std::int64_t vlen_q30(std::int64_t x, std::int64_t y, std::int64_t z) {  // |v| of a Q30 vector, Q30
  return static_cast<std::int64_t>(isqrt_u64(static_cast<std::uint64_t>(x * x + y * y + z * z)));
}

}  // namespace detail

// Tries the fast path for a Phong triangle set up for the exact one: its
// planes c, gx, gy (attributes 0 depth, 1..3 normal) and vertices (any
// order). Fills `out` and returns true when the bound holds.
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

  // the expansion pixel: the one whose centre is nearest the centroid
  const std::int64_t xc = div_floor(std::int64_t{va.x} + vb.x + vc.x, 3 * subpixel_one);
  const std::int64_t yc = div_floor(std::int64_t{va.y} + vb.y + vc.y, 3 * subpixel_one);
  std::int64_t ext = 1;
  const screen_vertex* const corners[3] = {&va, &vb, &vc};
  for (const screen_vertex* v : corners) {
    const std::int64_t dx = abs64(div_floor(v->x, subpixel_one) - xc) + 1, dy = abs64(div_floor(v->y, subpixel_one) - yc) + 1;
    ext = dx > ext ? dx : ext;
    ext = dy > ext ? dy : ext;
  }
  // normal at the expansion pixel (Q46 planes -> Q30), its length
  std::int64_t n0[3], ga[3], gb[3];
  for (int k = 0; k < 3; ++k) {
    n0[k] = sign * shift_right_round(pc[1 + k] + pgx[1 + k] * xc + pgy[1 + k] * yc, fast_plane_extra_bits);
    ga[k] = sign * pgx[1 + k];
    gb[k] = sign * pgy[1 + k];
    // gradients below one unit of normal per pixel, times the extent below 2: the expansion's products stay small
    if (abs64(ga[k]) * ext >= (std::int64_t{1} << 47) || abs64(gb[k]) * ext >= (std::int64_t{1} << 47)) return false;
    if (abs64(n0[k]) > 2 * one) return false;
  }
  const std::int64_t l2 = n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2];  // Q60
  if (l2 < (std::int64_t{1} << 58)) return false;  // |n0| < 1/2: the normals spread too far
  const std::int64_t k0 = rsqrt_fixed<60, 30>(static_cast<std::uint64_t>(l2));
  expansion_frame fr{};
  fr.n0 = {n0[0] * k0 >> 12, n0[1] * k0 >> 12, n0[2] * k0 >> 12};  // Q48 (|n0 k0| < 2^31)
  fr.a = {mul_shift_round(ga[0], k0, 28), mul_shift_round(ga[1], k0, 28), mul_shift_round(ga[2], k0, 28)};
  fr.b = {mul_shift_round(gb[0], k0, 28), mul_shift_round(gb[1], k0, 28), mul_shift_round(gb[2], k0, 28)};
  fr.us = dot48(fr.n0, fr.a);
  fr.ut = dot48(fr.n0, fr.b);
  fr.qss = dot48(fr.a, fr.a);
  fr.qst = dot48(fr.a, fr.b);
  fr.qtt = dot48(fr.b, fr.b);

  // ---- the geometry of the bound (Q30)
  const vec3_q30 u0{static_cast<std::int32_t>(shift_right_round(fr.n0.x, 18)), static_cast<std::int32_t>(shift_right_round(fr.n0.y, 18)),
                    static_cast<std::int32_t>(shift_right_round(fr.n0.z, 18))};
  std::int64_t r2 = 0;
  std::int64_t nv[3][3];
  const screen_vertex* vs[3] = {&va, &vb, &vc};
  for (int i = 0; i < 3; ++i) {
    nv[i][0] = sign * m30(vs[i]->n.x, k0);
    nv[i][1] = sign * m30(vs[i]->n.y, k0);
    nv[i][2] = sign * m30(vs[i]->n.z, k0);
    const std::int64_t dx = nv[i][0] - u0.x, dy = nv[i][1] - u0.y, dz = nv[i][2] - u0.z;
    if (abs64(dx) >= one || abs64(dy) >= one || abs64(dz) >= one) return false;
    const std::int64_t d2 = dx * dx + dy * dy + dz * dz;
    r2 = d2 > r2 ? d2 : r2;
  }
  const std::int64_t rr = static_cast<std::int64_t>(isqrt_u64(static_cast<std::uint64_t>(r2))) + 2;  // R, Q30
  if (rr > one / 2) return false;
  const std::int64_t r3 = m30(m30(rr, rr), rr);
  // the plane's unit normal k (scale-free: the cross product of two edges)
  const std::int64_t e1[3] = {nv[1][0] - nv[0][0], nv[1][1] - nv[0][1], nv[1][2] - nv[0][2]};
  const std::int64_t e2[3] = {nv[2][0] - nv[0][0], nv[2][1] - nv[0][1], nv[2][2] - nv[0][2]};
  const std::int64_t cr[3] = {(e1[1] * e2[2] - e1[2] * e2[1]) >> 17, (e1[2] * e2[0] - e1[0] * e2[2]) >> 17,
                              (e1[0] * e2[1] - e1[1] * e2[0]) >> 17};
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
  const v48 view48{0, 0, std::int64_t{1} << fast_phong_bits};
  const vec3_q30 view{0, 0, q30_one};
  const dot_bounds bz = bounds_of(beta_of(view), c0, rr, ih, r3);
  const std::int64_t fp_margin = (8 * (1 + 2 * ext) * (1 + 2 * ext)) >> 18;  // 2^-48 per unit of s^2 terms, in Q30, rounded up
  const std::int64_t fixed_margin = (one >> 26) + fp_margin + 1;

  // ---- the terms
  constexpr int channels = F.color ? 3 : 1;
  quad_poly ch[3]{};
  constexpr int lsb_down = fast_phong_bits + 16 - fast_phong_lsb_bits;  // Q48 * Q16 -> Q40
  for (int c = 0; c < channels; ++c) {
    const std::int64_t amb = mat.ambient[c] > intensity_max_raw ? intensity_max_raw : mat.ambient[c];
    ch[c].c0 = amb << (fast_phong_lsb_bits - intensity_bits);
  }
  std::int64_t err[3] = {8, 8, 8};  // Q16 LSB: the roundings of the sum
  std::uint32_t ns = 0;
  const bool spec = F.specular && mat.model != specular_model::none;
  for (std::uint32_t li = 0; li < sc.light_count; ++li) {
    const light& lt = lights[li];
    const v48 l48{std::int64_t{lt.direction.x} << 18, std::int64_t{lt.direction.y} << 18, std::int64_t{lt.direction.z} << 18};
    const quad_poly x = expand_unit_dot(fr, l48);
    const dot_bounds bx = bounds_of(beta_of(lt.direction), c0, rr, ih, r3);
    // N.L has the sign of n.L, linear over the triangle: its extremes are at the vertices
    int lit = 0;
    for (int i = 0; i < 3; ++i) {
      const std::int64_t d = nv[i][0] * lt.direction.x + nv[i][1] * lt.direction.y + nv[i][2] * lt.direction.z;  // Q60
      lit += d > (std::int64_t{1} << 40) ? 1 : (d < -(std::int64_t{1} << 40) ? -1 : 0);
    }
    if (lit == -3) continue;          // dark on the whole triangle (as the exact path sees it)
    if (lit != 3) return false;       // the gate N.L > 0 changes inside (or nearly)
    const std::int64_t dx = bx.rem + fixed_margin;
    for (int c = 0; c < channels; ++c) {
      const std::int64_t w = shift_right_round(std::int64_t{mat.diffuse[c]} * lt.intensity[c], 16);  // Q16 LSB
      ch[c].c0 += mul_shift_round(x.c0, w, lsb_down);
      ch[c].cs += mul_shift_round(x.cs, w, lsb_down);
      ch[c].ct += mul_shift_round(x.ct, w, lsb_down);
      ch[c].css += mul_shift_round(x.css, w, lsb_down);
      ch[c].cst += mul_shift_round(x.cst, w, lsb_down);
      ch[c].ctt += mul_shift_round(x.ctt, w, lsb_down);
      err[c] += m30(w, dx) + 1;
    }
    if (!spec) continue;
    if (ns == fast_phong_max_specular) return false;
    quad_poly sp{};
    std::int64_t ds = 0, s_hi = 0;
    bool blinn = false;
    if constexpr (F.blinn && F.phong_specular) blinn = mat.model == specular_model::blinn;
    else blinn = F.blinn;
    if (blinn) {
      const v48 h48{std::int64_t{lt.half_vector.x} << 18, std::int64_t{lt.half_vector.y} << 18, std::int64_t{lt.half_vector.z} << 18};
      sp = expand_unit_dot(fr, h48);
      const dot_bounds bh = bounds_of(beta_of(lt.half_vector), c0, rr, ih, r3);
      ds = bh.rem + fixed_margin;
      s_hi = shift_right_round(sp.c0, 18) + m30(bh.d1, rr) + ds;
    } else {
      // R.V = 2 (N.L)(N.V) - L.V
      const quad_poly z = expand_unit_dot(fr, view48);
      quad_poly p = product_truncated(x, z);
      sp = {2 * p.c0 - (std::int64_t{lt.direction.z} << 18), 2 * p.cs, 2 * p.ct, 2 * p.css, 2 * p.cst, 2 * p.ctt};
      const std::int64_t d3 = bx.d3 + 3 * m30(bx.d2, bz.d1) + 3 * m30(bx.d1, bz.d2) + bz.d3;
      ds = 2 * (m30(d3, r3) / 6 + 1) + 3 * fixed_margin;
      s_hi = shift_right_round(sp.c0, 18) + m30(2 * (bx.d1 + bz.d1), rr) + ds;
    }
    const std::int64_t slope = table_slope_q30(mat.table, s_hi);
    for (int c = 0; c < channels; ++c) {
      const std::int32_t w = static_cast<std::int32_t>(shift_right_round(std::int64_t{mat.specular} * lt.intensity[c], 16));
      out.weight[ns][c] = w;
      err[c] += m30(m30(w, slope), ds) + 1;
    }
    out.s[ns++] = sp;
  }
  std::int64_t worst = 0;
  for (int c = 0; c < channels; ++c) worst = err[c] > worst ? err[c] : worst;
  if (worst > sc.fast_phong_tolerance_q16 - fast_phong_margin_q16) return false;
  for (int c = 0; c < 3; ++c) out.channel[c] = ch[c < channels ? c : 0];
  for (std::uint32_t i = 0; i < ns; ++i)
    for (int c = channels; c < 3; ++c) out.weight[i][c] = out.weight[i][0];
  out.specular_lights = static_cast<std::uint8_t>(ns);
  out.table = &mat.table;
  out.xc = static_cast<std::int32_t>(xc);
  out.yc = static_cast<std::int32_t>(yc);
  out.bound_q16 = worst;
  return true;
}

namespace detail {

// One span of a fast Phong triangle: the expansions at the span's first
// pixel and their first and second differences along the row, exact
// integers from there on (forward differences of a polynomial with integer
// coefficients do not drift).
// Lanes: the three channels and the first specular light's S, stepped
// together (two vector additions a pixel; SIMD where the target has it).
typedef std::int64_t fast_i64x4 __attribute__((vector_size(32)));

template <features F, int DepthBits>
inline std::uint64_t phong_fast_span(const band_target& t, const fast_phong_terms& q, bool dither, int row, std::int64_t frame_row,
                                     int xa, int xb, std::int64_t z, std::int64_t dz) {
  std::uint16_t* zrow = t.depth + row * t.stride;
  const std::int64_t s0 = xa - q.xc, tt = frame_row - q.yc;
  const std::uint32_t ns = q.specular_lights;
  auto first = [&](const quad_poly& p) { return poly_at(p, s0, tt); };
  auto diff = [&](const quad_poly& p) { return p.cs + p.css * (2 * s0 + 1) + p.cst * tt; };
  const quad_poly& s_0 = q.s[0];
  const quad_poly& s_1 = q.s[1];
  fast_i64x4 v{first(q.channel[0]), first(q.channel[1]), first(q.channel[2]), ns > 0 ? first(s_0) : 0};
  fast_i64x4 d{diff(q.channel[0]), diff(q.channel[1]), diff(q.channel[2]), ns > 0 ? diff(s_0) : 0};
  const fast_i64x4 dd{2 * q.channel[0].css, 2 * q.channel[1].css, 2 * q.channel[2].css, ns > 0 ? 2 * s_0.css : 0};
  // a second specular light, scalar
  std::int64_t v1 = ns > 1 ? first(s_1) : 0, d1 = ns > 1 ? diff(s_1) : 0;
  const std::int64_t dd1 = ns > 1 ? 2 * s_1.css : 0;
  const std::int64_t w00 = q.weight[0][0], w01 = q.weight[0][1], w02 = q.weight[0][2];
  const specular_table& table = *q.table;
  constexpr int down = fast_phong_lsb_bits - intensity_bits;
  constexpr int sdown = fast_phong_bits - 30;
  std::uint64_t written = 0;
  for (int x = xa; x <= xb; ++x, z += dz, v += d, d += dd, v1 += d1, d1 += dd1) {
    if constexpr (F.depth_test) {
      const auto z16 = static_cast<int>(clamp_i64((z + (1 << (DepthBits - 1))) >> DepthBits, 0, 65535));
      if (z16 >= zrow[x]) continue;
      zrow[x] = static_cast<std::uint16_t>(z16);
    }
    // Q16 LSB; every term is below 64 * 255 LSB, so the sums fit int32 after the shift
    std::int64_t r = v[0] >> down, g = v[1] >> down, b = v[2] >> down;
    if constexpr (F.specular) {
      if (ns > 0) {
        const std::int64_t f = specular_factor_q30(table, static_cast<std::int32_t>(clamp_i64(v[3] >> sdown, -q30_one, q30_one)));
        r += (w00 * f) >> 30; g += (w01 * f) >> 30; b += (w02 * f) >> 30;
        if (ns > 1) {
          const std::int64_t f1 = specular_factor_q30(table, static_cast<std::int32_t>(clamp_i64(v1 >> sdown, -q30_one, q30_one)));
          r += (q.weight[1][0] * f1) >> 30; g += (q.weight[1][1] * f1) >> 30; b += (q.weight[1][2] * f1) >> 30;
        }
      }
    }
    store_pixel<F>(t, x, row, clamp_u8(static_cast<int>((r + (1 << 15)) >> 16)), clamp_u8(static_cast<int>((g + (1 << 15)) >> 16)),
                   clamp_u8(static_cast<int>((b + (1 << 15)) >> 16)), dither);
    ++written;
  }
  return written;
}

}  // namespace detail

}  // namespace scanshade::core
