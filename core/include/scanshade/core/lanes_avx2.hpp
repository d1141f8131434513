// The AVX2 pieces the 8-lane Phong blocks share (span_phong_lanes.hpp: exact
// Phong; span_phong_fast.hpp: fast Phong): int32 lanes, their exact 32 x 32
// -> 64 products (the even and odd lanes apart: the one product the generic
// vector types cannot say, so these use AVX2's intrinsics), roundings, the
// table gather and the specular factor. Each computes the scalar code's
// integers. Empty without AVX2.
#pragma once

#include <bit>
#include <cstdint>

#include "scanshade/core/illumination.hpp"
#include "scanshade/core/math.hpp"
#include "scanshade/core/span_lanes.hpp"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace scanshade::core::lanes {

#if defined(__AVX2__)
inline constexpr bool phong_lanes_isa = true;
#else
inline constexpr bool phong_lanes_isa = false;
#endif

#if defined(__AVX2__)
typedef std::int32_t i32x8 __attribute__((vector_size(32)));

// The 64-bit products a_i b_i of int32 lanes: the even lanes' in e, the odd
// lanes' in o (each a 64-bit lane), added to e and o.
[[gnu::always_inline]] inline void add_products(__m256i& e, __m256i& o, i32x8 a, i32x8 b) {
  const auto va = reinterpret_cast<__m256i>(a), vb = reinterpret_cast<__m256i>(b);
  e = _mm256_add_epi64(e, _mm256_mul_epi32(va, vb));
  o = _mm256_add_epi64(o, _mm256_mul_epi32(_mm256_srli_epi64(va, 32), _mm256_srli_epi64(vb, 32)));
}

// The low 32 bits of the even lanes' 64-bit values e and the odd lanes' o,
// in eight int32 lanes
[[gnu::always_inline]] inline i32x8 join(__m256i e, __m256i o) {
  return reinterpret_cast<i32x8>(_mm256_blend_epi32(e, _mm256_slli_epi64(o, 32), 0xaa));
}

// round(v / 2^S), ties away from zero, of four 64-bit values: the low 32
// bits are right wherever the result fits int32
template <int S>
[[gnu::always_inline]] inline __m256i round_shift(__m256i v) {
  const __m256i h = _mm256_set1_epi64x(std::int64_t{1} << (S - 1));
  return _mm256_srli_epi64(_mm256_sub_epi64(_mm256_add_epi64(v, h), _mm256_srli_epi64(v, 63)), S);
}

// round(p / 2^S) of the even and odd lanes' 64-bit values, back in eight
// int32 lanes (each result inside int32)
template <int S>
[[gnu::always_inline]] inline i32x8 round_join(__m256i e, __m256i o) {
  return join(round_shift<S>(e), round_shift<S>(o));
}

template <int S>
[[gnu::always_inline]] inline i32x8 mul_round(i32x8 a, i32x8 b) {
  __m256i e = _mm256_setzero_si256(), o = _mm256_setzero_si256();
  add_products(e, o, a, b);
  return round_join<S>(e, o);
}

template <int S>
[[gnu::always_inline]] inline i32x8 dot_round(i32x8 ax, i32x8 ay, i32x8 az, std::int32_t bx, std::int32_t by, std::int32_t bz) {
  __m256i e = _mm256_setzero_si256(), o = _mm256_setzero_si256();
  add_products(e, o, ax, i32x8{} + bx);
  add_products(e, o, ay, i32x8{} + by);
  add_products(e, o, az, i32x8{} + bz);
  return round_join<S>(e, o);
}

[[gnu::always_inline]] inline i32x8 gather(const std::int32_t* table, i32x8 index) {
  return reinterpret_cast<i32x8>(_mm256_i32gather_epi32(table, reinterpret_cast<__m256i>(index), 4));
}

// specular_factor_q30 of eight S values (Q30, inside [-2^30, 2^30]) where
// the table's index scale is below 2^31 (the caller checks): 0 at or below
// s_min, 1 at or above 1 or past the table, else the table interpolated.
[[gnu::always_inline]] inline i32x8 specular_lanes(const specular_table& tb, i32x8 s) {
  // specular_factor_q30: 0 at or below s_min, 1 at or above 1 or past the table
  const i32x8 zero = s <= tb.s_min;
  // (s - s_min) index_scale >> 30 for s > s_min: both below 2^31 (index_scale checked), unsigned
  const auto ds = reinterpret_cast<__m256i>(s - tb.s_min);
  const __m256i sc = _mm256_set1_epi64x(tb.index_scale);
  const __m256i ue = _mm256_srli_epi64(_mm256_mul_epu32(ds, sc), 30);
  const __m256i uo = _mm256_srli_epi64(_mm256_mul_epu32(_mm256_srli_epi64(ds, 32), sc), 30);
  // the index u >> 16 (below 2^32: unsigned) and the fraction u & 0xffff
  const i32x8 index = join(_mm256_srli_epi64(ue, 16), _mm256_srli_epi64(uo, 16));
  const i32x8 frac = join(ue, uo) & 0xffff;
  const i32x8 past = (s >= q30_one) | (reinterpret_cast<u32x8>(index) >= tb.entries);
  const i32x8 at = (zero | past) != 0 ? i32x8{} : index;  // a valid entry in every lane
  const i32x8 g0 = gather(tb.g, at), g1 = gather(tb.g + 1, at);
  const i32x8 v = g0 + mul_round<16>(g1 - g0, frac);
  return zero != 0 ? i32x8{} : (past != 0 ? i32x8{} + q30_one : v);
}
// Eight pixels' channel sums (Q16 LSB) rounded to 8 bits, clamped and packed
// to RGB565 (the nearest 5- and 6-bit codes: span_lanes.hpp, pixel.hpp's
// tables' values; byte-swapped with Swap)
template <bool Swap>
[[gnu::always_inline]] inline u16x8 pack_block(const i32x8 (&acc)[3]) {
  auto channel = [](const i32x8& a) {
    const i32x8 v = (a + (std::int32_t{1} << (intensity_bits - 1))) >> intensity_bits;
    const i32x8 p = v < 0 ? i32x8{} : v;
    return p > 255 ? i32x8{} + 255 : p;
  };
  const i32x8 r8 = channel(acc[0]), g8 = channel(acc[1]), b8 = channel(acc[2]);
  const i32x8 p32 = (((r8 * 31 + 131) >> 8) << 11) | (((g8 * 63 + 129) >> 8) << 5) | ((b8 * 31 + 131) >> 8);
  u16x8 px = __builtin_convertvector(p32, u16x8);
  if constexpr (Swap) px = (px << 8) | (px >> 8);
  return px;
}

// pack_block's pixels stored at crow + x where the lane is below count and,
// with Depth, where zn is nearer than the stored depth (ties keep what was
// drawn; zn stored there too). The other lanes write back what they read.
// Returns the pixels written.
template <bool Swap, bool Depth>
[[gnu::always_inline]] inline int store_block(std::uint16_t* crow, [[maybe_unused]] std::uint16_t* zrow, int x, int count,
                                              const i32x8 (&acc)[3], [[maybe_unused]] u16x8 zn) {
  const u16x8 px = pack_block<Swap>(acc);
  const i16x8 lane = {0, 1, 2, 3, 4, 5, 6, 7};
  u16x8 pass = reinterpret_cast<u16x8>(lane < static_cast<std::int16_t>(count));
  if constexpr (Depth) {
    const u16x8 old_z = load(zrow + x);
    pass = pass & reinterpret_cast<u16x8>(zn < old_z);
    store(zrow + x, pass ? zn : old_z);
  }
  const u16x8 old_c = load(crow + x);
  store(crow + x, pass ? px : old_c);
  // two mask bits a lane written
  return std::popcount(static_cast<unsigned>(_mm_movemask_epi8(reinterpret_cast<__m128i>(pass)))) / 2;
}
#endif

}  // namespace scanshade::core::lanes
