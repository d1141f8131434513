// The illumination model, in fixed point, exactly as the scene format states
// it (per channel c, O_d and the result in 0..255):
//
//   I_c = ka Ia_c Od_c + sum_lights f_att Il_c (kd Od_c max(0, N.L) + ks 255 max(0, S)^n)
//
// S = R.V (R = 2 (N.L) N - L) or N.H (H = (L + V)/|L + V|); the specular
// term is zero where N.L <= 0; the sum saturates at 255. The same function
// serves Gouraud (per vertex), flat (per face) and Phong (per pixel). Every
// term is non-negative, so saturating after each addition is exact.
#pragma once

#include <cstdint>

#include "scanshade/core/features.hpp"
#include "scanshade/core/math.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/core/wide.hpp"

namespace scanshade::core {

struct rgb_q16 {
  std::int32_t c[3];
};

// max(0, S)^n from the material's table: g at S, linear between entries.
constexpr std::int64_t specular_factor_q30(const specular_table& t, std::int32_t s_q30) {
  if (s_q30 <= t.s_min) return 0;
  if (s_q30 >= q30_one) return q30_one;
  // the products by their operands' widths (wide.hpp: no 64-bit multiply
  // call on ARMv6-M, the plain products elsewhere): s - s_min is inside int32
  // (both are in [-2^30, 2^30]), and so are the table step g1 - g0 (Q30
  // values) and the 16-bit fraction
  const std::int64_t u = mul_i64_i32(t.index_scale, s_q30 - t.s_min) >> 30;  // Q16 index
  std::uint32_t i = static_cast<std::uint32_t>(u >> 16);
  if (i >= t.entries) return q30_one;
  const auto frac = static_cast<std::int32_t>(u & 0xffff);
  const std::int64_t g0 = t.g[i], g1 = t.g[i + 1];
  return g0 + shift_right_round(mul_i32_wide(static_cast<std::int32_t>(g1 - g0), frac), 16);
}

// Unit vector of v (Q24 eye-space difference), and its length in Q16 units.
struct unit_and_length {
  vec3_q30 unit;
  std::int64_t length_q16;
};
template <int Steps = 2>
constexpr unit_and_length normalise_q24(const std::int64_t v[3]) {
  std::int64_t m = 0;
  for (int i = 0; i < 3; ++i) { const std::int64_t a = v[i] < 0 ? -v[i] : v[i]; if (a > m) m = a; }
  int s = 0;
  while ((m >> s) >= (std::int64_t{1} << 30)) ++s;
  std::int64_t w[3];
  for (int i = 0; i < 3; ++i) w[i] = shift_right_round(v[i], s);
  // (|w| <= 2^30: int32 squares, sum_squares_i32; on a Cortex-M0+ not three __aeabi_lmul calls)
  const std::uint64_t d2 =
      sum_squares_i32(static_cast<std::int32_t>(w[0]), static_cast<std::int32_t>(w[1]), static_cast<std::int32_t>(w[2]));
  if (d2 == 0) return {{0, 0, 0}, 0};
  // |w| in units of 2^-(24 - s); 1/|w| as Q30 of the true reciprocal length
  // needs FX = 2 * (24 - s), which is even.
  unit_and_length r{};
  const int fx = 2 * (position_bits - s);
  std::int64_t inv = 0;
  // s is at most 15 for |v| < 2^45 (Q24 values below 2^21 units)
  switch (fx) {
#define SCANSHADE_RSQ(FXV) case FXV: inv = rsqrt_fixed<FXV, 30, Steps>(d2); break;
    SCANSHADE_RSQ(48) SCANSHADE_RSQ(46) SCANSHADE_RSQ(44) SCANSHADE_RSQ(42) SCANSHADE_RSQ(40)
    SCANSHADE_RSQ(38) SCANSHADE_RSQ(36) SCANSHADE_RSQ(34) SCANSHADE_RSQ(32) SCANSHADE_RSQ(30)
    SCANSHADE_RSQ(28) SCANSHADE_RSQ(26) SCANSHADE_RSQ(24) SCANSHADE_RSQ(22) SCANSHADE_RSQ(20)
    SCANSHADE_RSQ(18)
#undef SCANSHADE_RSQ
    default: return {{0, 0, 0}, 0};
  }
  const int fw = position_bits - s;  // fraction bits of w
  r.unit.x = static_cast<std::int32_t>(mul_shift_round(w[0], inv, fw));
  r.unit.y = static_cast<std::int32_t>(mul_shift_round(w[1], inv, fw));
  r.unit.z = static_cast<std::int32_t>(mul_shift_round(w[2], inv, fw));
  // |w| = d2 * inv: Q(2 fw) * Q30 -> Q16
  r.length_q16 = mul_shift_round(static_cast<std::int64_t>(d2), inv, 2 * fw + 30 - 16);
  return r;
}

constexpr std::int32_t saturating_add_intensity(std::int64_t acc, std::int64_t term) {
  const std::int64_t s = acc + term;
  return static_cast<std::int32_t>(s > intensity_max_raw ? intensity_max_raw : s);
}

// I for a unit eye-space normal n at eye-space position p (Q24; used only by
// point lights and a local viewer). Result Q16 per channel, in 0..255.
template <features F>
constexpr rgb_q16 illuminate(const scene& sc, const light* lights, std::uint32_t light_count, const material& mat,
                             const vec3_q30& n, const std::int64_t p[3]) {
  constexpr int channels = F.color ? 3 : 1;
  rgb_q16 out{};
  std::int64_t acc[3];
  for (int c = 0; c < channels; ++c) acc[c] = mat.ambient[c] > intensity_max_raw ? intensity_max_raw : mat.ambient[c];

  vec3_q30 view{0, 0, q30_one};
  if constexpr (F.local_viewer) {
    if (sc.cam.local_viewer) {
      const std::int64_t to_eye[3] = {-p[0], -p[1], -p[2]};
      view = normalise_q24<F.renormalise_newton>(to_eye).unit;
    }
  }
  const bool infinite_viewer = !(F.local_viewer && sc.cam.local_viewer);

  for (std::uint32_t li = 0; li < light_count; ++li) {
    const light& lt = lights[li];
    vec3_q30 l{};
    std::int64_t att_q30 = q30_one;
    bool directional = true;
    if constexpr (!F.point) {
      if (lt.kind == light_kind::point) continue;  // the scene loader never pairs such a scene with such a set
    } else {
      if (lt.kind == light_kind::point) {
        directional = false;
        const std::int64_t d[3] = {lt.position[0] - p[0], lt.position[1] - p[1], lt.position[2] - p[2]};
        const unit_and_length ul = normalise_q24<F.renormalise_newton>(d);
        l = ul.unit;
        if (lt.attenuated) {
          const std::int64_t dist = ul.length_q16;
          const std::int64_t den = std::int64_t{lt.attenuation[0]} + shift_right_round(std::int64_t{lt.attenuation[1]} * dist, 16) +
                                   mul_shift_round(mul_shift_round(dist, dist, 16), lt.attenuation[2], 16);
          att_q30 = den <= 0 ? q30_one : reciprocal_fixed<16, 30>(static_cast<std::uint64_t>(den));
        }
      }
    }
    if constexpr (F.directional) {
      if (directional) l = lt.direction;
    } else {
      if (directional) continue;
    }
    const std::int32_t nl = dot_q30(n, l);
    if (nl <= 0) continue;

    std::int64_t spec_q30 = 0;
    if constexpr (F.specular) {
      if (mat.model != specular_model::none) {
        std::int32_t s = 0;
        bool blinn = false;
        if constexpr (F.blinn && F.phong_specular) blinn = mat.model == specular_model::blinn;
        else blinn = F.blinn;
        if (blinn) {
          vec3_q30 h = lt.half_vector;
          if (!(directional && infinite_viewer)) {
            const std::int64_t hv[3] = {std::int64_t{l.x} + view.x, std::int64_t{l.y} + view.y, std::int64_t{l.z} + view.z};
            // (L + V) in Q30 read as Q24-like units: normalise_q24 is scale-free
            h = normalise_q24<F.renormalise_newton>(hv).unit;
          }
          s = dot_q30(n, h);
        } else {
          // R.V = 2 (N.L)(N.V) - L.V; with the viewer at infinity (V = (0, 0, 1))
          // N.V = n.z and L.V = l.z, the dot products' integers
          const std::int64_t nv = infinite_viewer ? n.z : dot_q30(n, view);
          const std::int64_t lv = infinite_viewer ? l.z : dot_q30(l, view);
          // nl and nv are int32 values (dot_q30): a 32 x 32 product (wide.hpp)
          s = static_cast<std::int32_t>(
              clamp_i64(shift_right_round(2 * mul_i32_wide_call(nl, static_cast<std::int32_t>(nv)), 30) - lv, -q30_one, q30_one));
        }
        spec_q30 = specular_factor_q30(mat.table, s);
      }
    }
    for (int c = 0; c < channels; ++c) {
      // (32 x 32 and 64 x 32 products by their operands' widths: wide.hpp)
      std::int64_t term = shift_right_round(mul_i64_i32(shift_right_round(mul_i32_wide_call(mat.diffuse[c], lt.intensity[c]), 16), nl), 30);
      if constexpr (F.specular)
        term += shift_right_round(mul_i64_i32(shift_right_round(mul_i32_wide_call(mat.specular, lt.intensity[c]), 16),
                                              static_cast<std::int32_t>(spec_q30)), 30);  // the factor in [0, 2^30]
      if (att_q30 != q30_one) term = mul_shift_round(term, att_q30, 30);
      acc[c] = saturating_add_intensity(acc[c], term);
    }
  }
  for (int c = 0; c < channels; ++c) out.c[c] = static_cast<std::int32_t>(acc[c]);
  if constexpr (!F.color) out.c[1] = out.c[2] = out.c[0];
  return out;
}

// illuminate for a set whose lights are all directional and whose viewer is
// at infinity (no point lights, no local viewer: V = (0, 0, 1), N.V = n.z,
// L.V = l.z, H the light's own): what does not depend on the normal, taken
// once for a polygon's material. Per pixel only the dot products with the
// normal, the specular table and one product per channel and term remain:
// the same integers as illuminate.
// (on the stack of every Phong span: 48 bytes a light)
inline constexpr std::uint32_t directional_max_lights = 4;  // more: illuminate

struct directional_light_terms {
  vec3_q30 l;                 // towards the light
  vec3_q30 h;                 // the half vector (Blinn)
  std::int32_t diffuse[3];    // kd Od_c Il_c, Q16
  std::int32_t specular[3];   // ks 255 Il_c, Q16
};

struct directional_terms {
  std::int32_t ambient[3];    // the sum's start, saturated
  std::uint32_t lights;
  bool specular;              // the material has a specular term
  bool blinn;                 // N.H (else R.V)
  const specular_table* table;
  directional_light_terms light[directional_max_lights];
};

template <features F>
constexpr bool directional_only = !F.point && !F.local_viewer;

// The terms of `mat` under `lights`; false where there are more lights than
// the terms hold, or a weight beyond int32 (the caller takes illuminate; in a
// scene that passes validate every weight is at most 255 x 64 in Q16, 2^30).
template <features F>
constexpr bool prepare_directional(directional_terms& d, const light* lights, std::uint32_t light_count,
                                   const material& mat) {
  static_assert(directional_only<F>);
  constexpr int channels = F.color ? 3 : 1;
  if (light_count > directional_max_lights) return false;
  for (int c = 0; c < channels; ++c)
    d.ambient[c] = mat.ambient[c] > intensity_max_raw ? static_cast<std::int32_t>(intensity_max_raw) : mat.ambient[c];
  d.specular = false;
  d.blinn = false;
  if constexpr (F.specular) {
    d.specular = mat.model != specular_model::none;
    if constexpr (F.blinn && F.phong_specular) d.blinn = mat.model == specular_model::blinn;
    else d.blinn = F.blinn;
  }
  d.table = &mat.table;
  d.lights = 0;
  if constexpr (F.directional) {
    for (std::uint32_t li = 0; li < light_count; ++li) {
      const light& lt = lights[li];
      if (lt.kind == light_kind::point) continue;  // the scene loader never pairs such a scene with such a set
      directional_light_terms& t = d.light[d.lights++];
      t.l = lt.direction;
      t.h = lt.half_vector;
      for (int c = 0; c < channels; ++c) {
        const std::int64_t kd = shift_right_round(mul_i32_wide_call(mat.diffuse[c], lt.intensity[c]), 16);
        const std::int64_t ks = shift_right_round(mul_i32_wide_call(mat.specular, lt.intensity[c]), 16);
        if (kd < INT32_MIN || kd > INT32_MAX || ks < INT32_MIN || ks > INT32_MAX) return false;
        t.diffuse[c] = static_cast<std::int32_t>(kd);
        t.specular[c] = static_cast<std::int32_t>(ks);
      }
    }
  }
  return true;
}

// The terms last prepared, kept while a band is drawn (render_band): the
// spans of a polygon, and of the next polygons of its material, take them
// again instead of preparing them per span. The scene does not change
// during a band, so a material and a light array name their terms.
struct directional_cache {
  const material* mat = nullptr;
  const light* lights = nullptr;
  bool prepared = false;
  directional_terms terms;
};

// The terms of `mat` under `lights` from the cache, prepared when they are
// not the last ones; null where prepare_directional declines them.
template <features F>
constexpr const directional_terms* cached_directional(directional_cache& c, const light* lights,
                                                      std::uint32_t light_count, const material& mat) {
  if (c.mat != &mat || c.lights != lights) {
    c.mat = &mat;
    c.lights = lights;
    c.prepared = prepare_directional<F>(c.terms, lights, light_count, mat);
  }
  return c.prepared ? &c.terms : nullptr;
}

namespace detail {
// round(w nl / 2^30) + round(s f / 2^30) for int32 operands: a channel's
// diffuse and specular terms, both products in one function where wide_mul16
// (one call a channel instead of two, per pixel of exact Phong on a
// Cortex-M0+); the same integers.
SCANSHADE_WIDE_CALL constexpr std::int64_t weighted_pair_q30(std::int32_t w, std::int32_t nl, std::int32_t s, std::int32_t f) {
  return shift_right_round(mul_i32_wide(w, nl), 30) + shift_right_round(mul_i32_wide(s, f), 30);
}
}  // namespace detail

// I for a unit eye-space normal n under prepared terms: illuminate's integers.
template <features F>
constexpr rgb_q16 illuminate_directional(const directional_terms& d, const vec3_q30& n) {
  static_assert(directional_only<F>);
  constexpr int channels = F.color ? 3 : 1;
  std::int64_t acc[3];
  for (int c = 0; c < channels; ++c) acc[c] = d.ambient[c];
  for (std::uint32_t li = 0; li < d.lights; ++li) {
    const directional_light_terms& t = d.light[li];
    const std::int32_t nl = dot_q30(n, t.l);
    if (nl <= 0) continue;
    std::int64_t spec_q30 = 0;
    if constexpr (F.specular) {
      if (d.specular) {
        std::int32_t s = 0;
        if (d.blinn) s = dot_q30(n, t.h);
        else  // R.V = 2 (N.L)(N.V) - L.V, N.V = n.z and L.V = l.z (V = (0, 0, 1)); nl, n.z int32
          s = static_cast<std::int32_t>(
              clamp_i64(shift_right_round(2 * mul_i32_wide(nl, n.z), 30) - t.l.z, -q30_one, q30_one));
        spec_q30 = specular_factor_q30(*d.table, s);
      }
    }
    for (int c = 0; c < channels; ++c) {
      // int32 weights, nl and the factor (in [0, 2^30]) inside int32: 32 x 32 products (wide.hpp: no
      // 64-bit multiply call on ARMv6-M), illuminate's integers
      std::int64_t term = 0;
      if constexpr (F.specular) term = detail::weighted_pair_q30(t.diffuse[c], nl, t.specular[c], static_cast<std::int32_t>(spec_q30));
      else term = shift_right_round(mul_i32_wide_call(t.diffuse[c], nl), 30);
      acc[c] = saturating_add_intensity(acc[c], term);
    }
  }
  rgb_q16 out{};
  for (int c = 0; c < channels; ++c) out.c[c] = static_cast<std::int32_t>(acc[c]);
  if constexpr (!F.color) out.c[1] = out.c[2] = out.c[0];
  return out;
}

}  // namespace scanshade::core
