// Exact references for the fixed-point tests: round to nearest, ties away
// from zero, of a 128-bit product divided by 2^s or by c, saturated to
// +-INT64_MAX as wide.hpp documents. Written independently of the core
// (remainder comparison, not an added half). On the compiler's __int128
// where the test target has one (SCANSHADE_TEST_NATIVE_INT128, set by
// tests/CMakeLists.txt for the whole target, so that every file of a binary
// sees the same type), else on the two-half int128 of int128_reference.hpp.
#pragma once

#include <cstdint>

#include "int128_reference.hpp"

namespace test_ref {

#if SCANSHADE_TEST_NATIVE_INT128
__extension__ typedef __int128 i128;
#else
using i128 = int128;
#endif

inline std::int64_t saturate(i128 v) {
  if (v > INT64_MAX) return INT64_MAX;
  if (v < -static_cast<i128>(INT64_MAX)) return -INT64_MAX;
  return static_cast<std::int64_t>(v);
}

// round(n / d), d > 0, ties away from zero
inline i128 round_div128(i128 n, i128 d) {
  const bool neg = n < 0;
  const i128 m = neg ? -n : n;
  i128 q = m / d;
  const i128 r = m - q * d;
  if (2 * r >= d) ++q;
  return neg ? -q : q;
}

inline std::int64_t round_div_exact(std::int64_t n, std::int64_t d) { return saturate(round_div128(n, d)); }
inline std::int64_t round_shift_exact(std::int64_t v, int s) { return saturate(round_div128(v, static_cast<i128>(1) << s)); }
inline std::int64_t mul_shift_exact(std::int64_t a, std::int64_t b, int s) {
  return saturate(round_div128(static_cast<i128>(a) * b, static_cast<i128>(1) << s));
}
// floor(a * b / 2^s + 1/2), the result known to fit
inline std::int64_t mul_shift_half_up_exact(std::int64_t a, std::int64_t b, int s) {
  const i128 p = static_cast<i128>(a) * b, d = static_cast<i128>(1) << s;
  i128 q = p / d;
  i128 r = p - q * d;  // same sign as p
  if (r < 0) { --q; r += d; }  // floor division: 0 <= r < d
  if (2 * r >= d) ++q;
  return static_cast<std::int64_t>(q);
}
inline std::int64_t mul_div_exact(std::int64_t a, std::int64_t b, std::int64_t c) {
  return saturate(round_div128(static_cast<i128>(a) * b, c));
}

}  // namespace test_ref

struct wide_fns_portable {
  std::int64_t (*mul_shift)(std::int64_t, std::int64_t, int);
  std::int64_t (*mul_div)(std::int64_t, std::int64_t, std::int64_t);
  std::int64_t (*mul_shift_half_up)(std::int64_t, std::int64_t, int);
};
