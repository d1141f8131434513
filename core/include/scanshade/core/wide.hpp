// 64 x 64 -> 128-bit products for set-up and per-span work (never per pixel).
// Hosts with __int128 use it; others (Cortex-M0+) use a portable schoolbook
// product. Results are rounded to nearest and saturated to int64. The file
// includes nothing of the core (tests compile it a second time inside a
// namespace, without __int128), so it keeps its own rounding lines.
#pragma once

#include <cstdint>

namespace scanshade {

namespace detail {
// The common case: the product fits 62 bits, so 64-bit arithmetic is exact.
constexpr bool product_fits(std::int64_t a, std::int64_t b, std::int64_t& p) {
  return !__builtin_mul_overflow(a, b, &p) && p < (std::int64_t{1} << 62) && p > -(std::int64_t{1} << 62);
}
}  // namespace detail

#if defined(__SIZEOF_INT128__)
__extension__ typedef __int128 int128_native;

// round(a * b / 2^s), ties away from zero, saturated; 0 <= s < 127.
// One 128-bit product, no branch on its size or sign: a negative product
// adds one less than the half, which rounds its magnitude the same way.
constexpr std::int64_t mul_shift_round(std::int64_t a, std::int64_t b, int s) {
  int128_native p = static_cast<int128_native>(a) * b;
  if (s > 0) p = (p + (static_cast<int128_native>(1) << (s - 1)) + (p >> 127)) >> s;
  constexpr int128_native lim = INT64_MAX;
  return static_cast<std::int64_t>(p > lim ? lim : (p < -lim ? -lim : p));
}

// round(a * b / c) for c > 0 (a negative c is outside the contract: the
// portable path below would read it as a huge unsigned divisor), ties away
// from zero, saturated.
constexpr std::int64_t mul_div_round(std::int64_t a, std::int64_t b, std::int64_t c) {
  if (std::int64_t q = 0; detail::product_fits(a, b, q) && c < (std::int64_t{1} << 62)) {
    const std::int64_t m = q >> 63;  // 0 or -1: negate without a branch
    const std::int64_t r = (((q ^ m) - m) + c / 2) / c;
    return (r ^ m) - m;
  }
  int128_native p = static_cast<int128_native>(a) * b;
  const bool neg = p < 0;
  if (neg) p = -p;
  p = (p + c / 2) / c;
  if (p > static_cast<int128_native>(INT64_MAX)) return neg ? -INT64_MAX : INT64_MAX;
  const auto r = static_cast<std::int64_t>(p);
  return neg ? -r : r;
}
// floor(a * b / 2^s + 1/2) (round half up), 1 <= s < 127, for set-up paths
// where the caller has proved |a * b / 2^s| < 2^62: no saturation, no branch.
constexpr std::int64_t mul_shift_half_up(std::int64_t a, std::int64_t b, int s) {
  return static_cast<std::int64_t>((static_cast<int128_native>(a) * b + (static_cast<int128_native>(1) << (s - 1))) >> s);
}
#else
namespace detail {
struct u128 {
  std::uint64_t hi, lo;
};
constexpr u128 mul_u64(std::uint64_t a, std::uint64_t b) {
  const std::uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
  const std::uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  const std::uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
  return {p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32), (mid << 32) | (p00 & 0xffffffffu)};
}
constexpr u128 add_u64(u128 v, std::uint64_t x) {
  const std::uint64_t lo = v.lo + x;
  return {v.hi + (lo < v.lo ? 1u : 0u), lo};
}
// v + 2^bit
constexpr u128 add_half(u128 v, int bit) {
  if (bit >= 64) return {v.hi + (std::uint64_t{1} << (bit - 64)), v.lo};
  return add_u64(v, std::uint64_t{1} << bit);
}
constexpr u128 shr(u128 v, int s) {
  if (s == 0) return v;
  if (s >= 64) return {0, v.hi >> (s - 64)};
  return {v.hi >> s, (v.lo >> s) | (v.hi << (64 - s))};
}
// v / d by restoring long division (set-up only)
constexpr u128 div_u64(u128 v, std::uint64_t d) {
  u128 q{0, 0};
  std::uint64_t r = 0;
  for (int i = 127; i >= 0; --i) {
    const bool top = (r >> 63) != 0;
    r = (r << 1) | (((i >= 64 ? v.hi >> (i - 64) : v.lo >> i)) & 1u);
    if (top || r >= d) {
      r -= d;
      if (i >= 64) q.hi |= std::uint64_t{1} << (i - 64);
      else q.lo |= std::uint64_t{1} << i;
    }
  }
  return q;
}
constexpr std::uint64_t magnitude(std::int64_t v) {
  return v < 0 ? static_cast<std::uint64_t>(-(v + 1)) + 1u : static_cast<std::uint64_t>(v);
}
constexpr std::int64_t signed_saturate(u128 m, bool neg) {
  if (m.hi != 0 || m.lo > static_cast<std::uint64_t>(INT64_MAX)) return neg ? -INT64_MAX : INT64_MAX;
  const auto r = static_cast<std::int64_t>(m.lo);
  return neg ? -r : r;
}
}  // namespace detail

constexpr std::int64_t mul_shift_round(std::int64_t a, std::int64_t b, int s) {
  const bool neg = (a < 0) != (b < 0);
  detail::u128 p = detail::mul_u64(detail::magnitude(a), detail::magnitude(b));
  if (s > 0) p = detail::shr(detail::add_half(p, s - 1), s);
  return detail::signed_saturate(p, neg && (p.hi | p.lo) != 0);
}

constexpr std::int64_t mul_div_round(std::int64_t a, std::int64_t b, std::int64_t c) {
  const bool neg = (a < 0) != (b < 0);
  detail::u128 p = detail::mul_u64(detail::magnitude(a), detail::magnitude(b));
  p = detail::div_u64(detail::add_u64(p, static_cast<std::uint64_t>(c / 2)), static_cast<std::uint64_t>(c));
  return detail::signed_saturate(p, neg && (p.hi | p.lo) != 0);
}
constexpr std::int64_t mul_shift_half_up(std::int64_t a, std::int64_t b, int s) {
  // floor((P + h) / 2^s) for P >= 0; for P < 0, floor((h - |P|) / 2^s) = -((|P| + h - 1) >> s)
  const bool neg = (a < 0) != (b < 0);
  detail::u128 p = detail::mul_u64(detail::magnitude(a), detail::magnitude(b));
  const bool nonzero = (p.hi | p.lo) != 0;
  p = detail::add_half(p, s - 1);
  if (neg && nonzero) {  // subtract the one: h - 1 instead of h
    p = p.lo == 0 ? detail::u128{p.hi - 1, ~std::uint64_t{0}} : detail::u128{p.hi, p.lo - 1};
  }
  const std::uint64_t m = detail::shr(p, s).lo;
  return neg && nonzero ? -static_cast<std::int64_t>(m) : static_cast<std::int64_t>(m);
}
#endif


}  // namespace scanshade
