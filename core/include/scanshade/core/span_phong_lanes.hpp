// Exact Phong eight pixels at a time on x86-64 with AVX2, for spans under
// directional lights and a viewer at infinity (illumination.hpp:
// illuminate_directional), RGB565 without dither. Elsewhere (no AVX2: the
// baseline package, ARM, the web build) phong_blocks is false and the scalar
// loop of raster.hpp draws every pixel.
//
// The pixels of a polygon's spans are queued (phong_queue below) and shaded
// in blocks of eight lanes. Every lane computes the scalar pixel's integers,
// step for step: the normal's planes at the pixel rounded to Q30, its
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
// whose index scale leaves int32 (a shininess near 10,000).
#pragma once

#include <bit>
#include <cstdint>
#include <type_traits>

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

// A polygon's Phong pixels waiting to be shaded, up to four blocks of eight
// (raster.hpp: queue_phong_span queues each pixel that passes the depth
// test, with its normal's planes there, and shades the queue when it is full and
// when the polygon's draw ends): the lanes are full whatever the spans'
// lengths, but in a polygon's last flush (the bench sphere's spans are five
// pixels on average).
// Each pixel is covered once by a polygon, so its colour written late is
// the one written at once; the queue is empty again before the next polygon
// draws.
struct phong_queue;
struct no_phong_queue {};
template <features F>
using phong_queue_of = std::conditional_t<phong_blocks<F, 4>, phong_queue, no_phong_queue>;

#if defined(__AVX2__)
struct phong_queue {
  static constexpr int blocks = 4;       // shaded side by side (shade_normals)
  static constexpr int capacity = blocks * width;
  alignas(32) std::int64_t n[3][capacity];  // the normals' planes at the pixels, Q46 (rounded to Q30 by the flush)
  std::uint16_t* at[capacity];              // where each pixel goes
  int count = 0;
  int sign = 1;                          // -1: a back face
  const directional_terms* d = nullptr;  // the polygon's material's terms
};

// shift_right_round(v[i], S) of eight 64-bit values (each result inside
// int32), in eight int32 lanes
template <int S>
[[gnu::always_inline]] inline i32x8 round_narrow(const std::int64_t* v) {
  __m256i a, c;
  __builtin_memcpy(&a, v, sizeof a);
  __builtin_memcpy(&c, v + 4, sizeof c);
  a = round_shift<S>(a);
  c = round_shift<S>(c);
  // the low halves of the eight 64-bit values, in order
  const __m256i idx = _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6);
  const __m128i a4 = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(a, idx));
  const __m128i c4 = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(c, idx));
  return reinterpret_cast<i32x8>(_mm256_inserti128_si256(_mm256_castsi128_si256(a4), c4, 1));
}

// The intensities (Q16, illuminate_directional's) of N blocks of eight
// pixels whose normals (Q30, as interpolated) are m[j] (x, y, z), flipped
// where sign is -1: false where the blocks are left to the scalar loop (acc
// not written). The N blocks go step by step side by side: each one is a
// chain of dependent products, gathers and Newton steps, and two of them
// keep the core busy where one waits.
template <features F, int N>
[[gnu::always_inline]] inline bool shade_normals(i32x8 (&acc)[N][3], const i32x8 (&m)[N][3], int sign,
                                                 const directional_terms& d) {
  if constexpr (F.specular) {
    if (d.specular && d.table->index_scale >= (std::int64_t{1} << 31)) return false;  // below: a 32 x 32 product
  }
  // the squared length, Q60, in the even and odd 64-bit lanes
  __m256i le[N], lo[N];
  const __m256i below = _mm256_set1_epi64x((std::int64_t{1} << 59) - 1), top = _mm256_set1_epi64x((std::int64_t{1} << 62) - 1);
  __m256i out = _mm256_setzero_si256();
  for (int j = 0; j < N; ++j) {
    le[j] = lo[j] = _mm256_setzero_si256();
    for (int k = 0; k < 3; ++k) add_products(le[j], lo[j], m[j][k], m[j][k]);
    // rsqrt_fixed<60, 30>: l2 = m 4^k, k = -1 below 2^60 (m = 4 l2), else 0 (m = l2)
    out = _mm256_or_si256(out, _mm256_or_si256(_mm256_or_si256(_mm256_cmpgt_epi64(below, le[j]), _mm256_cmpgt_epi64(below, lo[j])),
                                                _mm256_or_si256(_mm256_cmpgt_epi64(le[j], top), _mm256_cmpgt_epi64(lo[j], top))));
  }
  if (!_mm256_testz_si256(out, out)) return false;
  const __m256i mid = _mm256_set1_epi64x((std::int64_t{1} << 60) - 1);
  const __m256i h29 = _mm256_set1_epi64x(std::int64_t{1} << 29), h30 = _mm256_set1_epi64x(std::int64_t{1} << 30);
  const __m256i three = _mm256_set1_epi64x(std::int64_t{3} << 30);
  __m256i low_e[N], low_o[N], re[N], ro[N], ye[N], yo[N];
  for (int j = 0; j < N; ++j) {
    low_e[j] = _mm256_cmpgt_epi64(mid, le[j]);
    low_o[j] = _mm256_cmpgt_epi64(mid, lo[j]);
    const __m256i me = _mm256_blendv_epi8(le[j], _mm256_slli_epi64(le[j], 2), low_e[j]);
    const __m256i mo = _mm256_blendv_epi8(lo[j], _mm256_slli_epi64(lo[j], 2), low_o[j]);
    re[j] = _mm256_srli_epi64(me, 30);  // Q30 in [1, 4): below 2^32
    ro[j] = _mm256_srli_epi64(mo, 30);
    const i32x8 seed_index = join(_mm256_srli_epi64(me, 54), _mm256_srli_epi64(mo, 54)) - 64;
    const auto y32 = reinterpret_cast<__m256i>(gather(scanshade::detail::rsqrt_seeds.v, seed_index));
    ye[j] = y32;  // (the products read the low 32 bits of each 64-bit lane)
    yo[j] = _mm256_srli_epi64(y32, 32);
  }
  auto newton = [&](__m256i y, __m256i r) {
    // positive values below 2^32: rsqrt_fixed's products and roundings
    const __m256i y2 = _mm256_srli_epi64(_mm256_add_epi64(_mm256_mul_epu32(y, y), h29), 30);
    const __m256i ry2 = _mm256_srli_epi64(_mm256_add_epi64(_mm256_mul_epu32(r, y2), h29), 30);
    return _mm256_srli_epi64(_mm256_add_epi64(_mm256_mul_epu32(y, _mm256_sub_epi64(three, ry2)), h30), 31);
  };
  for (int step = 0; step < F.renormalise_newton; ++step) {
    for (int j = 0; j < N; ++j) {
      ye[j] = newton(ye[j], re[j]);
      yo[j] = newton(yo[j], ro[j]);
    }
  }
  i32x8 u[N][3];  // the unit normals, Q30
  for (int j = 0; j < N; ++j) {
    // the result's shift s = k: 2 y where k = -1 (below 2^31: l2 >= 2^59)
    const __m256i e = _mm256_blendv_epi8(ye[j], _mm256_slli_epi64(ye[j], 1), low_e[j]);
    const __m256i o = _mm256_blendv_epi8(yo[j], _mm256_slli_epi64(yo[j], 1), low_o[j]);
    const i32x8 inv = join(e, o);
    for (int k = 0; k < 3; ++k) {
      u[j][k] = mul_round<30>(inv, m[j][k]);
      if (sign < 0) u[j][k] = -u[j][k];
    }
    for (int c = 0; c < 3; ++c) acc[j][c] = i32x8{} + d.ambient[c];
  }
  for (std::uint32_t li = 0; li < d.lights; ++li) {
    const directional_light_terms& t = d.light[li];
    for (int j = 0; j < N; ++j) {
      const i32x8 ux = u[j][0], uy = u[j][1], uz = u[j][2];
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
        const i32x8 sum = acc[j][c] + term;
        acc[j][c] = lit != 0 ? (sum > intensity_max_raw ? i32x8{} + intensity_max_raw : sum) : acc[j][c];
      }
    }
  }
  return true;
}

#endif

}  // namespace scanshade::core::lanes
