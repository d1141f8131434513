// Q-format fixed point: one class template, the fraction bits part of the
// type, and rounding / saturation as named operations applied exactly where
// precision is lost. Freestanding: no heap, no exceptions, no floating point.
#pragma once

#include <cstdint>
#include <limits>
#include <type_traits>

#include "scanshade/core/wide.hpp"

namespace scanshade {

// Rounding right shift, ties away from zero (so -2.5 -> -3, 2.5 -> 3):
// symmetric about zero, which keeps interpolated values unbiased for negative
// gradients. s may be 0.
constexpr std::int64_t shift_right_round(std::int64_t v, int s) {
  if (s <= 0) return v;
  const std::int64_t half = std::int64_t{1} << (s - 1);
  // without a branch (the sign of the value is data): for v < 0 the floor of
  // v + half - 1 is the same as -round(-v)
  return (v + half + (v >> 63)) >> s;
}

// Floor division and ceiling division for a positive divisor.
//
// div_floor divides in 32 bits when both operands fit them (an edge's
// crossing on a small screen always does): the same quotient, and on a
// 32-bit target one 32-bit division (an instruction on a Cortex-M4, a short
// library call on a Cortex-M0+) instead of the 64-bit library call. Where a
// 64-bit division is a library call (wide_div_call: 32-bit Arm) both divide
// unsigned: floor(n / d) = -ceil(|n| / d) = -floor((|n| + d - 1) / d) for
// n < 0 (m below is 0 or all ones: |n|, the d - 1 and the negation without
// a branch). The core's other divisions are unsigned there too (div_nonneg,
// mod_nonneg), so that such a CPU links the unsigned routines only (a
// Cortex-M0+'s signed ones, __divsi3 and __aeabi_ldivmod / __divdi3, are
// over 1 KiB of code); a 64-bit host keeps its signed divide instruction
// here (the unsigned road's sign handling cost 2% of a frame's instructions).
namespace detail {
// div_floor's unsigned road in U (n and d fit U's signed twin, d > 0): the
// result as U, the quotient modulo 2^bits. |n| + d - 1 < 2^bits: no wrap.
template <class U>
constexpr U div_floor_unsigned(std::int64_t n, std::int64_t d) {
  const auto m = static_cast<U>(static_cast<std::make_signed_t<U>>(n) >> (sizeof(U) * 8 - 1));  // 0 or all ones
  const U a = ((static_cast<U>(n) ^ m) - m) + (static_cast<U>(d - 1) & m);
  U q = 0;
  if constexpr (sizeof(U) == 8) q = div_u64_by(a, static_cast<U>(d));  // (wide.hpp: no library call for a 32-bit d)
  else q = a / static_cast<U>(d);
  return (q ^ m) - m;
}
}  // namespace detail
constexpr std::int64_t div_floor(std::int64_t n, std::int64_t d) {
  if (n == static_cast<std::int32_t>(n) && d == static_cast<std::int32_t>(d)) {
    if constexpr (wide_div_call) {
      return static_cast<std::int32_t>(detail::div_floor_unsigned<std::uint32_t>(n, d));
    } else {
      const auto n32 = static_cast<std::int32_t>(n), d32 = static_cast<std::int32_t>(d);  // d > 0: no INT32_MIN / -1
      const std::int32_t q = n32 / d32, r = n32 - q * d32;
      return q - (r < 0 ? 1 : 0);
    }
  }
  if constexpr (wide_div_call) {
    return static_cast<std::int64_t>(detail::div_floor_unsigned<std::uint64_t>(n, d));
  } else {
    const std::int64_t q = n / d, r = n - q * d;
    return q - (r < 0 ? 1 : 0);  // truncation went up for a negative remainder; no branch
  }
}
// n / d and n mod d for n >= 0 and d > 0 (truncation and floor agree),
// divided unsigned where a division is a library call (see div_floor).
constexpr std::int64_t div_nonneg(std::int64_t n, std::int64_t d) {
  if constexpr (wide_div_call) return static_cast<std::int64_t>(div_u64_by(static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(d)));
  else return n / d;
}
constexpr std::int64_t mod_nonneg(std::int64_t n, std::int64_t d) {
  if constexpr (wide_div_call) return static_cast<std::int64_t>(mod_u64_by(static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(d)));
  else return n % d;
}
constexpr std::int64_t div_ceil(std::int64_t n, std::int64_t d) {
  const std::int64_t q = n / d, r = n - q * d;
  return q + (r > 0 ? 1 : 0);
}
// Division rounded to nearest, ties away from zero, positive divisor.
constexpr std::int64_t div_round(std::int64_t n, std::int64_t d) {
  const std::int64_t m = n >> 63;  // 0 or -1: negate without a branch
  const std::int64_t q = (((n ^ m) - m) + d / 2) / d;
  return (q ^ m) - m;
}

template <class T>
constexpr T saturate_to(std::int64_t v) {
  static_assert(std::is_integral_v<T>);
  if (v > static_cast<std::int64_t>(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
  if (v < static_cast<std::int64_t>(std::numeric_limits<T>::min())) return std::numeric_limits<T>::min();
  return static_cast<T>(v);
}

constexpr std::int64_t clamp_i64(std::int64_t v, std::int64_t lo, std::int64_t hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

// A Q-format number: raw / 2^F. Conversions from other formats are explicit
// and say how they round; products go through a 64-bit intermediate.
template <int F, class Rep = std::int32_t>
class fixed {
  static_assert(std::is_integral_v<Rep> && std::is_signed_v<Rep>);
  static_assert(F >= 0 && F < static_cast<int>(sizeof(Rep) * 8) - 1);

 public:
  using rep = Rep;
  static constexpr int fraction_bits = F;
  static constexpr Rep one_raw = Rep{1} << F;

  constexpr fixed() = default;
  static constexpr fixed from_raw(Rep r) { fixed f; f.raw_ = r; return f; }
  static constexpr fixed from_int(std::int64_t i) { return from_raw(saturate_to<Rep>(i * one_raw)); }
  // From a value with G fraction bits, rounded to nearest and saturated.
  template <int G>
  static constexpr fixed from_raw_rounded(std::int64_t raw_g) {
    if constexpr (G >= F) return from_raw(saturate_to<Rep>(shift_right_round(raw_g, G - F)));
    else return from_raw(saturate_to<Rep>(raw_g * (std::int64_t{1} << (F - G))));
  }
  template <int G, class R2>
  constexpr fixed<G, R2> convert_round() const { return fixed<G, R2>::template from_raw_rounded<F>(raw_); }

  constexpr Rep raw() const { return raw_; }
  constexpr std::int64_t round_to_int() const { return shift_right_round(raw_, F); }
  constexpr std::int64_t floor_to_int() const { return static_cast<std::int64_t>(raw_) >> F; }

  friend constexpr fixed operator+(fixed a, fixed b) { return from_raw(static_cast<Rep>(a.raw_ + b.raw_)); }
  friend constexpr fixed operator-(fixed a, fixed b) { return from_raw(static_cast<Rep>(a.raw_ - b.raw_)); }
  friend constexpr fixed operator-(fixed a) { return from_raw(static_cast<Rep>(-a.raw_)); }
  // Product rounded to nearest (ties away from zero) and saturated.
  friend constexpr fixed mul_round(fixed a, fixed b) {
    return from_raw(saturate_to<Rep>(shift_right_round(std::int64_t{a.raw_} * b.raw_, F)));
  }
  friend constexpr bool operator==(fixed a, fixed b) { return a.raw_ == b.raw_; }
  friend constexpr auto operator<=>(fixed a, fixed b) { return a.raw_ <=> b.raw_; }

 private:
  Rep raw_ = 0;
};

// The formats the pipeline uses, named once.
using q30 = fixed<30>;  // unit vectors, dot products, sin/cos: |v| < 2
using q16 = fixed<16>;  // general values with 15 integer bits

}  // namespace scanshade
