// Integer maths for the per-frame path: fixed-point vectors, sine and cosine
// of an exact integer angle, reciprocal square root and reciprocal by table
// seed plus Newton steps (no division), all in Q30 with 64-bit products.
#pragma once

#include <cstddef>
#include <cstdint>

#include "scanshade/core/fixed.hpp"
#include "scanshade/core/wide.hpp"

namespace scanshade {

constexpr std::int32_t q30_one = std::int32_t{1} << 30;

// A vector of Q30 components (unit vectors, directions).
struct vec3_q30 {
  std::int32_t x = 0, y = 0, z = 0;
};

// Dot product of two Q30 vectors in Q60: each product < 2^62 / 3 as long as
// the components stay below 2^30.2, which every unit (or interpolated unit)
// vector does. The products are 32 x 32 bits (mul_i32_wide: on a CPU without
// a long multiply, four 16-bit pieces instead of the 64 x 64 helper).
constexpr std::int64_t dot_q60(const vec3_q30& a, const vec3_q30& b) {
  return mul_i32_wide_call(a.x, b.x) + mul_i32_wide_call(a.y, b.y) + mul_i32_wide_call(a.z, b.z);
}
constexpr std::int32_t dot_q30(const vec3_q30& a, const vec3_q30& b) {
  return static_cast<std::int32_t>(shift_right_round(dot_q60(a, b), 30));
}

constexpr int bit_width_u64(std::uint64_t v) {
  if constexpr (div32_call) return bit_width_u64_words(v);  // (wide.hpp: no __clzdi2)
  return v == 0 ? 0 : 64 - __builtin_clzll(v);
}

// Integer square root, floor(sqrt(v)). Per vertex and at set-up only.
// (Where a 64-bit division is a library call, wide_div_call, the digit-by-digit
// root of wide.hpp instead: the floor is unique, so the same integer.)
constexpr std::uint64_t isqrt_u64(std::uint64_t v) {
  if constexpr (wide_div_call) return isqrt_digits_u64(v);
  if (v < 2) return v;
  std::uint64_t r = std::uint64_t{1} << ((bit_width_u64(v) + 1) / 2);  // >= sqrt(v)
  while (true) {
    const std::uint64_t next = (r + v / r) / 2;
    if (next >= r) break;
    r = next;
  }
  while (r * r > v) --r;
  return r;
}

namespace detail {
// Seeds of 1/sqrt(r) for r = m / 2^60 in [1, 4), indexed by m >> 54 in
// [64, 256), taken at the middle of each cell, in Q30. Built at compile time
// with integer arithmetic.
struct rsqrt_seed_table {
  std::int32_t v[192]{};
  constexpr rsqrt_seed_table() {
    for (int i = 0; i < 192; ++i) {
      const std::uint64_t m_mid = (static_cast<std::uint64_t>(i + 64) << 54) + (std::uint64_t{1} << 53);
      // 2^30 / sqrt(m_mid / 2^60) = 2^60 / sqrt(m_mid)
      v[static_cast<std::size_t>(i)] = static_cast<std::int32_t>((std::uint64_t{1} << 60) / isqrt_u64(m_mid));
    }
  }
};
inline constexpr rsqrt_seed_table rsqrt_seeds{};

// Seeds of 1/r for r = m / 2^61 in [1, 2), indexed by m >> 54 in [128, 256).
struct recip_seed_table {
  std::int32_t v[128]{};
  constexpr recip_seed_table() {
    for (int i = 0; i < 128; ++i) {
      const std::uint64_t m_mid = (static_cast<std::uint64_t>(i + 128) << 54) + (std::uint64_t{1} << 53);
      v[static_cast<std::size_t>(i)] = static_cast<std::int32_t>((std::uint64_t{1} << 62) / (m_mid >> 29));  // Q30 of 2^61/m
    }
  }
};
inline constexpr recip_seed_table recip_seeds{};

constexpr std::int64_t shift_signed_round(std::int64_t v, int s) {
  // s > 0: round right; s < 0: left (callers keep the result in range)
  return s >= 0 ? shift_right_round(v, s) : v * (std::int64_t{1} << (-s));
}

// One Newton step of rsqrt_fixed, y' = y (3 - r y^2) / 2. Every operand is
// positive and below 2^32 (y in (1/2, 1] and r in [1, 4) as Q30, ry2 near 1,
// 3 - ry2 near 2): each product is a 32 x 32 -> 64 one (square_u32_wide,
// mul_u32_wide: no 64-bit multiply call on ARMv6-M). A function of its own
// where wide_mul16: with its products inline in the step loop GCC spilled
// their words at every step.
SCANSHADE_WIDE_CALL constexpr std::uint32_t rsqrt_step(std::uint32_t y, std::uint32_t r) {
  // (positive values: rounded by adding half, shift_right_round's integers without its sign term)
  const auto y2 = static_cast<std::uint32_t>((square_u32_wide(y) + (std::uint64_t{1} << 29)) >> 30);    // Q30
  const auto ry2 = static_cast<std::uint32_t>((mul_u32_wide(r, y2) + (std::uint64_t{1} << 29)) >> 30);  // Q30, near 1
  return static_cast<std::uint32_t>((mul_u32_wide(y, (std::uint32_t{3} << 30) - ry2) + (std::uint64_t{1} << 30)) >> 31);
}
// The seed and Newton steps for m in [2^60, 2^62): y near 2^30 / sqrt(m /
// 2^60), Q30; one function for every rsqrt_fixed of the same Steps.
template <int Steps>
SCANSHADE_WIDE_CALL constexpr std::int64_t rsqrt_newton(std::uint64_t m) {
  const auto r = static_cast<std::uint32_t>(m >> 30);  // Q30 in [1, 4)
  auto y = static_cast<std::uint32_t>(rsqrt_seeds.v[static_cast<std::size_t>((m >> 54) - 64)]);
  for (int step = 0; step < Steps; ++step) y = rsqrt_step(y, r);
  return y;
}
}  // namespace detail

// 1/sqrt(x) for x > 0 given with FX fraction bits (FX even), result with FO
// fraction bits, saturated to int64. Relative error below 2^-29: an 8-bit
// table seed, then two Newton steps y' = y (3 - r y^2) / 2. x = 0 gives 0
// (the defined result for a vector that interpolated to zero length).
// x = m 4^k with m in [2^60, 2^62); a Q60 squared length near 1 (every
// per-pixel normal) has k = 0 or -1, taken with constant shifts and no bit
// count (on a Cortex-M0+ the count and a 64-bit shift by a variable count
// are library calls): the same integers as the general road.
template <int FX, int FO, int Steps = 2>
constexpr std::int64_t rsqrt_fixed(std::uint64_t x) {
  static_assert(FX % 2 == 0, "rsqrt_fixed needs an even number of fraction bits");
  // 1/sqrt(x) = y / 2^30 * 2^-30 * 2^-k * 2^(FX/2); times 2^FO: y 2^-s
  constexpr int s0 = 60 - FX / 2 - FO;  // s at k = 0
  auto scaled = [](std::int64_t y, int s) {
    if (s < 0 && y > (INT64_MAX >> (-s))) return INT64_MAX;
    return detail::shift_signed_round(y, s);
  };
  if ((x >> 58) != 0 && (x >> 62) == 0) {
    if ((x >> 60) != 0) return scaled(detail::rsqrt_newton<Steps>(x), s0);
    return scaled(detail::rsqrt_newton<Steps>(x << 2), s0 - 1);
  }
  if (x == 0) return 0;
  const int e = bit_width_u64(x) - 1;
  const int k = (e - 60) >> 1;  // floor((e - 60) / 2) (an arithmetic shift)
  const std::uint64_t m = k >= 0 ? (x >> (2 * k)) : (x << (-2 * k));
  return scaled(detail::rsqrt_newton<Steps>(m), s0 + k);
}

// 1/x for x > 0 with FX fraction bits, result with FO fraction bits. Table
// seed and two Newton steps y' = y (2 - r y); relative error below 2^-29.
template <int FX, int FO>
constexpr std::int64_t reciprocal_fixed(std::uint64_t x) {
  if (x == 0) return INT64_MAX;
  const int e = bit_width_u64(x) - 1;
  const int k = e - 61;  // x = m * 2^k with m in [2^61, 2^62)
  const std::uint64_t m = k >= 0 ? (x >> k) : (x << (-k));
  const std::int64_t r = static_cast<std::int64_t>(m >> 31);  // Q30 in [1, 2)
  std::int64_t y = detail::recip_seeds.v[static_cast<std::size_t>((m >> 54) - 128)];
  // positive operands below 2^32 (y in (1/2, 1], r in [1, 2), 2 - ry near 1, as Q30)
  auto mul = [](std::int64_t a, std::int64_t b) {
    return static_cast<std::int64_t>(mul_u32_wide(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b)));
  };
  for (int step = 0; step < 2; ++step) {
    const std::int64_t ry = shift_right_round(mul(r, y), 30);
    y = shift_right_round(mul(y, (std::int64_t{2} << 30) - ry), 30);
  }
  // 1/x = y / 2^30 * 2^-61 * 2^-k * 2^FX; times 2^FO
  const int s = 91 + k - FX - FO;
  if (s < 0 && y > (INT64_MAX >> (-s))) return INT64_MAX;
  return detail::shift_signed_round(y, s);
}

// The reciprocal of a span's width, as span_between (raster.hpp) defines it:
// q = round(2^(61+e) / w) = floor((2^(61+e) + floor(w / 2)) / w) for
// 0 < w < 2^48, e = bit_width(w), the integer mul_div_round(2^62, 2^(e-1), w)
// gives, in (2^61, 2^62]; without a division (a 128-bit one is a library
// call on every 32-bit target, and 128 restoring steps on one without
// __int128: about 4,000 instructions a span on the Cortex-M0+).
//
// With w31 the top 31 bits of w (w = w31 2^s + wl, s = e - 31, 0 <= wl <
// 2^s; for e <= 31, w31 = w 2^-s and wl = 0), and Y = floor(2^61 / w31)
// with remainder m (a linear seed, three Newton steps, made exact by its
// remainder), 2^(61+e) / w = 2^92 / (w31 + wl 2^-s) is
//
//   2^31 Y + 2^31 m / w31 - 2^92 wl / (2^s w31^2) + (below 4),
//
// whose middle terms are taken with 1/w31 ~ Y 2^-61 (each below 2^32, off by
// a few units); the estimate is then within 32 of q, so its remainder R =
// 2^(61+e) + floor(w / 2) - q w is below 2^54 in magnitude and exact modulo
// 2^64 (2^(61+e) vanishes there for e >= 3), and stepping q by one while R
// is outside [0, w) makes it exact. Every product is 32 x 32 -> 64 bits
// (mul_u32_wide) but the remainder's, taken modulo 2^64; the shifts by a
// variable count are of 32-bit words (no 64-bit shift call on ARMv6-M).
constexpr std::uint64_t span_reciprocal(std::uint64_t w) {
  const int e = bit_width_u64(w);  // 1..48
  const int s = e - 31;
  const auto lo = static_cast<std::uint32_t>(w), hi = static_cast<std::uint32_t>(w >> 32);  // hi < 2^16
  std::uint32_t w31 = 0, wl = 0;
  if (s > 0) {
    w31 = (hi << (32 - s)) | (lo >> s);
    wl = lo & ((std::uint32_t{1} << s) - 1u);
  } else {
    w31 = lo << (-s);
  }
  // y ~ 2^60 / w31 in Q30 (w31 read as Q30, r in [1, 2)): the line 24/17 -
  // 8/17 r (relative error at most 1/17; no table, which would be 512 bytes
  // of a core that needs no other) and three Newton steps y' = y (2 - r y),
  // the error squared at each: relative error below 2^-29
  std::int64_t y = std::int64_t{1515870810} - static_cast<std::int64_t>(mul_u32_wide_call(w31, 2021161080u) >> 32);
  for (int step = 0; step < 3; ++step) {
    const std::int64_t ry =
        shift_right_round(static_cast<std::int64_t>(mul_u32_wide_call(w31, static_cast<std::uint32_t>(y))), 30);
    y = shift_right_round(static_cast<std::int64_t>(mul_u32_wide_call(static_cast<std::uint32_t>(y),
                                                                 static_cast<std::uint32_t>((std::int64_t{2} << 30) - ry))),
                          30);
  }
  // Y = floor(2^61 / w31) in (2^30, 2^31], m = 2^61 - Y w31 in [0, w31)
  auto big_y = static_cast<std::uint32_t>(2 * y);
  auto m = static_cast<std::int64_t>((std::uint64_t{1} << 61) - mul_u32_wide_call(big_y, w31));
  while (m < 0) { --big_y; m += w31; }
  while (m >= static_cast<std::int64_t>(w31)) { ++big_y; m -= w31; }
  const std::uint64_t b = mul_u32_wide_call(static_cast<std::uint32_t>(m), big_y) >> 30;  // ~ 2^31 m / w31
  std::uint64_t c = 0;                                                               // ~ 2^92 wl / (2^s w31^2)
  if (s > 0) {
    const auto y2_hi = static_cast<std::uint32_t>(mul_u32_wide_call(big_y, big_y) >> 32);  // below 2^30
    c = mul_u32_wide_call(y2_hi, wl << (17 - s)) >> 15;                                     // wl 2^(17-s) below 2^17
  }
  std::uint64_t q = (std::uint64_t{big_y} << 31) + b - c;
  // R modulo 2^64: 2^(61+e) mod 2^64 + floor(w / 2) - (q w mod 2^64); the low
  // half of q w from three 32-bit products (w's top half below 2^16)
  const std::uint64_t n_lo = (e <= 2 ? std::uint64_t{1} << (61 + e) : 0u) + (w >> 1);
  auto low_product = [](std::uint64_t a, std::uint32_t b_lo, std::uint32_t b_hi) {
    const auto a_lo = static_cast<std::uint32_t>(a), a_hi = static_cast<std::uint32_t>(a >> 32);
    return mul_u32_wide_call(a_lo, b_lo) + (std::uint64_t{a_lo * b_hi + a_hi * b_lo} << 32);
  };
  auto r = static_cast<std::int64_t>(n_lo - low_product(q, lo, hi));
  const auto sw = static_cast<std::int64_t>(w);
  while (r < 0) { --q; r += sw; }
  while (r >= sw) { ++q; r -= sw; }
  return q;
}

// ---- Angles ---------------------------------------------------------------
// Angles are exact integers: micro-degrees. A frame's angle is
// base + rate * frame reduced modulo one turn in integer arithmetic, so frame
// 100000 is as exact as frame 0; only then are sine and cosine taken.
constexpr std::int64_t micro_degrees_per_turn = 360'000'000;

constexpr std::int64_t reduce_angle(std::int64_t udeg) {
  // the remainder of |udeg|, unsigned (div_floor says why), then the floor's
  const bool negative = udeg < 0;
  const std::uint64_t u = negative ? 0 - static_cast<std::uint64_t>(udeg) : static_cast<std::uint64_t>(udeg);
  const auto r = static_cast<std::int64_t>(mod_u64_by(u, static_cast<std::uint64_t>(micro_degrees_per_turn)));
  return negative && r != 0 ? micro_degrees_per_turn - r : r;
}

// Angle at a frame: (base + rate * frame) mod turn, without overflow for any
// frame number (rate is reduced first; products stay below 2^63).
constexpr std::int64_t angle_at_frame(std::int64_t base_udeg, std::int64_t rate_udeg, std::uint64_t frame) {
  const std::int64_t rate = reduce_angle(rate_udeg);
  const auto f = static_cast<std::int64_t>(mod_u64_by(frame, static_cast<std::uint64_t>(micro_degrees_per_turn)));
  // rate < 3.6e8 and f < 3.6e8: the product < 1.3e17
  return reduce_angle(reduce_angle(base_udeg) + mod_nonneg(rate * f, micro_degrees_per_turn));
}

struct sin_cos_q30 {
  std::int32_t s, c;
};

namespace detail {
// pi / 180e6 * 2^60, rounded: converts micro-degrees to Q60 radians.
inline constexpr std::int64_t radians_per_udeg_q60 = 20122276272;

// sin and cos of x in [0, pi/4] (Q30) by their Taylor series to x^11 and
// x^12 (truncation below 2^-35), Horner in Q30: p = c[0], then
// p = c[i] + round(p x^2 / 2^30) for each later coefficient (one loop for
// both series: on a Cortex-M0+ the two unrolled chains of 64-bit products
// were 608 bytes of code).
inline constexpr std::int64_t sin_series_q30[] = {-27, 2959, -213044, 8947849, -178956971, q30_one};  // -1/11! .. 1
inline constexpr std::int64_t cos_series_q30[] = {2, -296, 26631, -1491308, 44739243, -536870912, q30_one};  // 1/12! .. 1
constexpr std::int64_t horner_q30(const std::int64_t* c, int n, std::int64_t x2) {
  std::int64_t p = c[0];
  for (int i = 1; i < n; ++i) p = c[i] + shift_right_round(p * x2, 30);
  return p;
}
constexpr std::int64_t sin_poly_q30(std::int64_t x) {
  const std::int64_t x2 = shift_right_round(x * x, 30);
  return shift_right_round(horner_q30(sin_series_q30, 6, x2) * x, 30);
}
constexpr std::int64_t cos_poly_q30(std::int64_t x) {
  return horner_q30(cos_series_q30, 7, shift_right_round(x * x, 30));
}
}  // namespace detail

// sin and cos of an angle in micro-degrees, Q30, error within a few 2^-30.
constexpr sin_cos_q30 sin_cos(std::int64_t udeg) {
  const std::int64_t a = reduce_angle(udeg);
  const std::int64_t quarter = micro_degrees_per_turn / 4;
  const std::int64_t eighth = micro_degrees_per_turn / 8;
  const int quadrant = static_cast<int>(div_nonneg(a, quarter));
  std::int64_t r = mod_nonneg(a, quarter);
  const bool swap = r > eighth;
  if (swap) r = quarter - r;
  const std::int64_t x = shift_right_round(r * detail::radians_per_udeg_q60, 30);
  std::int64_t s = detail::sin_poly_q30(x);
  std::int64_t c = detail::cos_poly_q30(x);
  if (swap) { const std::int64_t t = s; s = c; c = t; }
  // rotate by quadrant * 90 degrees
  for (int i = 0; i < quadrant; ++i) { const std::int64_t t = s; s = c; c = -t; }
  return {static_cast<std::int32_t>(clamp_i64(s, -q30_one, q30_one)),
          static_cast<std::int32_t>(clamp_i64(c, -q30_one, q30_one))};
}

}  // namespace scanshade
