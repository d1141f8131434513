// Exact Phong eight pixels at a time on x86-64 with AVX2, for spans under
// directional lights and a viewer at infinity (illumination.hpp:
// illuminate_directional), RGB565 without dither. Elsewhere (no AVX2: the
// baseline package, ARM, the web build) phong_blocks is false and the scalar
// loop of raster.hpp draws every pixel.
//
// Every lane computes the scalar pixel's integers, step for step: the
// normal's planes at pixel x + i are n + i dn (exact), rounded to Q30; its
// squared length, the 1/sqrt (rsqrt_fixed's seed table and Newton steps), the
// unit normal, the dot products, the specular table and the channel sums with
// their roundings and saturation. Where the scalar code branches (a dark
// light, a factor at or below s_min, at 1 or past the table) the lanes take
// both sides and select, which gives the same value.
//
// The values are int32 in eight lanes and every product is the exact
// 32 x 32 -> 64 one (the even and odd lanes apart: the one product the
// generic vector types cannot say, so this file uses AVX2's intrinsics).
// A product's rounding round(p / 2^S), ties away from zero, is
// (p + 2^(S-1) - [p < 0]) >> S; where the result fits int32 the low 32 bits
// of the logical shift equal the arithmetic one's.
//
// A block is left to the scalar loop (nothing written) where an assumption
// below fails: a squared length outside [2^59, 2^62) (|n| below 0.7, which
// an interpolation of unit normals reaches only where the vertex normals
// spread far, some 90 degrees apart; or 2 and above), or a specular table
// whose index scale leaves int32 (a shininess near 10,000). A whole span is
// left to it where its depth leaves 0..65535 (raster.hpp: phong_span).
#pragma once

#include <bit>
#include <cstdint>

#include "scanshade/core/features.hpp"
#include "scanshade/core/illumination.hpp"
#include "scanshade/core/lanes_avx2.hpp"
#include "scanshade/core/math.hpp"
#include "scanshade/core/pixel.hpp"
#include "scanshade/core/setup.hpp"
#include "scanshade/core/span_lanes.hpp"

namespace scanshade::core::lanes {

// A set whose Phong spans take the blocks
template <features F, int K>
inline constexpr bool phong_blocks = phong_lanes_isa && F.span_lanes > 1 && K == 4 && is_rgb565(F.format) && !F.dither &&
                                     F.color && directional_only<F>;

#if defined(__AVX2__)
// The span's lane constants: lane i's offset from the block's first pixel
// for the normal's planes (i dn, 64-bit, as two halves of four) and depth.
struct phong_steps {
  __m256i dn_lo[3], dn_hi[3];  // lanes 0..3 and 4..7
  i32x8 dz;
};

inline void set_phong_steps(phong_steps& s, const std::int64_t* dn, std::int32_t dz) {
  for (int k = 0; k < 3; ++k) {
    s.dn_lo[k] = _mm256_setr_epi64x(0, dn[k], 2 * dn[k], 3 * dn[k]);
    s.dn_hi[k] = _mm256_setr_epi64x(4 * dn[k], 5 * dn[k], 6 * dn[k], 7 * dn[k]);
  }
  s.dz = i32x8{0, 1, 2, 3, 4, 5, 6, 7} * dz;
}

// shift_right_round(n + i dn, 16) for the eight lanes, int32 (the planes'
// values are Q46 unit normals: inside int32 once rounded)
[[gnu::always_inline]] inline i32x8 normal_lanes(std::int64_t n, const __m256i& lo, const __m256i& hi) {
  const __m256i b = _mm256_set1_epi64x(n);
  const __m256i a = round_shift<edge_extra_bits>(_mm256_add_epi64(b, lo)), c = round_shift<edge_extra_bits>(_mm256_add_epi64(b, hi));
  // the low halves of the eight 64-bit values, in order
  const __m256i idx = _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6);
  const __m128i a4 = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(a, idx));
  const __m128i c4 = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(c, idx));
  return reinterpret_cast<i32x8>(_mm256_inserti128_si256(_mm256_castsi128_si256(a4), c4, 1));
}

// The intensities (Q16, illuminate_directional's) of the eight pixels whose
// normals' planes are n + i dn (Q46; dn in st), flipped where sign is -1:
// false where the block is left to the scalar loop (acc not written).
template <features F>
[[gnu::always_inline]] inline bool shade_lanes(i32x8 (&acc)[3], const std::int64_t* n, int sign, const phong_steps& st,
                                               const directional_terms& d) {
  if constexpr (F.specular) {
    if (d.specular && d.table->index_scale >= (std::int64_t{1} << 31)) return false;  // below: a 32 x 32 product
  }
  const i32x8 mx = normal_lanes(n[0], st.dn_lo[0], st.dn_hi[0]);
  const i32x8 my = normal_lanes(n[1], st.dn_lo[1], st.dn_hi[1]);
  const i32x8 mz = normal_lanes(n[2], st.dn_lo[2], st.dn_hi[2]);
  // the squared length, Q60, in the even and odd 64-bit lanes
  __m256i le = _mm256_setzero_si256(), lo = _mm256_setzero_si256();
  add_products(le, lo, mx, mx);
  add_products(le, lo, my, my);
  add_products(le, lo, mz, mz);
  // rsqrt_fixed<60, 30>: l2 = m 4^k, k = -1 below 2^60 (m = 4 l2), else 0 (m = l2)
  const __m256i below = _mm256_set1_epi64x((std::int64_t{1} << 59) - 1), top = _mm256_set1_epi64x((std::int64_t{1} << 62) - 1);
  const __m256i out = _mm256_or_si256(_mm256_or_si256(_mm256_cmpgt_epi64(below, le), _mm256_cmpgt_epi64(below, lo)),
                                      _mm256_or_si256(_mm256_cmpgt_epi64(le, top), _mm256_cmpgt_epi64(lo, top)));
  if (!_mm256_testz_si256(out, out)) return false;
  const __m256i mid = _mm256_set1_epi64x((std::int64_t{1} << 60) - 1);
  const __m256i low_e = _mm256_cmpgt_epi64(mid, le), low_o = _mm256_cmpgt_epi64(mid, lo);
  const __m256i me = _mm256_blendv_epi8(le, _mm256_slli_epi64(le, 2), low_e);
  const __m256i mo = _mm256_blendv_epi8(lo, _mm256_slli_epi64(lo, 2), low_o);
  const __m256i re = _mm256_srli_epi64(me, 30), ro = _mm256_srli_epi64(mo, 30);  // Q30 in [1, 4): below 2^32
  const i32x8 seed_index = join(_mm256_srli_epi64(me, 54), _mm256_srli_epi64(mo, 54)) - 64;
  const auto y32 = reinterpret_cast<__m256i>(gather(scanshade::detail::rsqrt_seeds.v, seed_index));
  __m256i ye = y32, yo = _mm256_srli_epi64(y32, 32);  // (the products read the low 32 bits of each 64-bit lane)
  const __m256i h29 = _mm256_set1_epi64x(std::int64_t{1} << 29), h30 = _mm256_set1_epi64x(std::int64_t{1} << 30);
  const __m256i three = _mm256_set1_epi64x(std::int64_t{3} << 30);
  auto newton = [&](__m256i y, __m256i r) {
    // positive values below 2^32: rsqrt_fixed's products and roundings
    const __m256i y2 = _mm256_srli_epi64(_mm256_add_epi64(_mm256_mul_epu32(y, y), h29), 30);
    const __m256i ry2 = _mm256_srli_epi64(_mm256_add_epi64(_mm256_mul_epu32(r, y2), h29), 30);
    return _mm256_srli_epi64(_mm256_add_epi64(_mm256_mul_epu32(y, _mm256_sub_epi64(three, ry2)), h30), 31);
  };
  for (int step = 0; step < F.renormalise_newton; ++step) {
    ye = newton(ye, re);
    yo = newton(yo, ro);
  }
  // the result's shift s = k: 2 y where k = -1 (below 2^31: l2 >= 2^59)
  ye = _mm256_blendv_epi8(ye, _mm256_slli_epi64(ye, 1), low_e);
  yo = _mm256_blendv_epi8(yo, _mm256_slli_epi64(yo, 1), low_o);
  const i32x8 inv = join(ye, yo);
  i32x8 ux = mul_round<30>(inv, mx), uy = mul_round<30>(inv, my), uz = mul_round<30>(inv, mz);
  if (sign < 0) {
    ux = -ux;
    uy = -uy;
    uz = -uz;
  }

  for (int c = 0; c < 3; ++c) acc[c] = i32x8{} + d.ambient[c];
  for (std::uint32_t li = 0; li < d.lights; ++li) {
    const directional_light_terms& t = d.light[li];
    const i32x8 nl = dot_round<30>(ux, uy, uz, t.l.x, t.l.y, t.l.z);  // N.L, Q30
    const i32x8 lit = nl > 0;
    i32x8 f{};  // the specular factor, Q30
    if constexpr (F.specular) {
      if (d.specular) {
        i32x8 s;
        if (d.blinn) {
          s = dot_round<30>(ux, uy, uz, t.h.x, t.h.y, t.h.z);
        } else {
          // R.V = clamp(round(2 nl n.z / 2^30) - l.z, -1, 1): with q = 2 nl n.z + 2^29 - [< 0]
          // - l.z 2^30, the clamp of floor(q / 2^30) to [-2^30, 2^30] is floor of q clamped
          // to [-2^60, 2^60 + 2^30 - 1] (floor is monotone), inside int32 once shifted
          __m256i e = _mm256_setzero_si256(), o = _mm256_setzero_si256();
          add_products(e, o, nl, uz);
          const __m256i h = _mm256_set1_epi64x(std::int64_t{1} << 29), lz = _mm256_set1_epi64x(std::int64_t{t.l.z} << 30);
          const __m256i qlo = _mm256_set1_epi64x(-(std::int64_t{1} << 60)), qhi = _mm256_set1_epi64x((std::int64_t{1} << 60) + (std::int64_t{1} << 30) - 1);
          auto q_of = [&](__m256i p) {
            const __m256i p2 = _mm256_add_epi64(p, p);
            __m256i q = _mm256_sub_epi64(_mm256_sub_epi64(_mm256_add_epi64(p2, h), _mm256_srli_epi64(p2, 63)), lz);
            q = _mm256_blendv_epi8(q, qlo, _mm256_cmpgt_epi64(qlo, q));
            q = _mm256_blendv_epi8(q, qhi, _mm256_cmpgt_epi64(q, qhi));
            // floor(q / 2^30) of q in [-2^60, 2^60 + 2^30): the logical shift of q + 2^62, less 2^32
            return _mm256_sub_epi64(_mm256_srli_epi64(_mm256_add_epi64(q, _mm256_set1_epi64x(std::int64_t{1} << 62)), 30),
                                    _mm256_set1_epi64x(std::int64_t{1} << 32));
          };
          s = join(q_of(e), q_of(o));
        }
        f = specular_lanes(*d.table, s);
      }
    }
    for (int c = 0; c < 3; ++c) {
      i32x8 term = mul_round<30>(nl, i32x8{} + t.diffuse[c]);
      if constexpr (F.specular) term += mul_round<30>(f, i32x8{} + t.specular[c]);
      const i32x8 sum = acc[c] + term;
      acc[c] = lit != 0 ? (sum > intensity_max_raw ? i32x8{} + intensity_max_raw : sum) : acc[c];
    }
  }
  return true;
}

// Pixels x..x+count-1 (count 1..8) of one row of a Phong span, x + 8 within
// the row: n the normal's planes at x (Q46), z32 the depth at x with its
// rounding half (Q15, inside 0..65535 on the span). Lanes past count read
// and write back what they read. Returns the pixels written, or -1 where the
// block is left to the scalar loop (nothing written then).
template <features F>
[[gnu::always_inline]] inline int phong_block(std::uint16_t* crow, [[maybe_unused]] std::uint16_t* zrow, int x, int count,
                                              const std::int64_t* n, std::int32_t z32, int sign, const phong_steps& st,
                                              const directional_terms& d) {
  i32x8 acc[3];
  if (!shade_lanes<F>(acc, n, sign, st, d)) return -1;
  constexpr bool swap = F.format == pixel_format::rgb565_be && std::endian::native == std::endian::little;
  u16x8 zn{};
  // (unsigned: a lane past the span may wrap; the span's depth is inside 0..65535: no clamp)
  if constexpr (F.depth_test) zn = __builtin_convertvector((static_cast<std::uint32_t>(z32) + reinterpret_cast<u32x8>(st.dz)) >> depth_span_bits, u16x8);
  return store_block<swap, F.depth_test>(crow, zrow, x, count, acc, zn);
}
#endif

}  // namespace scanshade::core::lanes
