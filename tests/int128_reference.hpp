// A 128-bit two's-complement integer for the tests' exact references on a
// target without __int128 (armhf): two 64-bit halves, products from 32-bit
// limbs, quotients by restoring binary long division. It is written apart
// from the core's wide.hpp on purpose (no shared code, a different method),
// so that the references stay independent of what they check. Slow and
// plain; checked against the compiler's __int128 where there is one, and by
// the division identity everywhere (tests/test_int128_reference.cpp).
#pragma once

#include <cstdint>
#include <type_traits>

namespace test_ref {

class int128 {
 public:
  constexpr int128() = default;
  // any integer, sign-extended if it is signed
  template <class T, std::enable_if_t<std::is_integral_v<T>, int> = 0>
  constexpr int128(T v)  // NOLINT(google-explicit-constructor): an integer type, converts as one
      : hi_(std::is_signed_v<T> && v < 0 ? ~std::uint64_t{0} : 0), lo_(static_cast<std::uint64_t>(v)) {}
  static constexpr int128 from_halves(std::uint64_t hi, std::uint64_t lo) {
    int128 r;
    r.hi_ = hi;
    r.lo_ = lo;
    return r;
  }
  constexpr std::uint64_t high() const { return hi_; }
  constexpr std::uint64_t low() const { return lo_; }
  constexpr bool negative() const { return (hi_ >> 63) != 0; }

  // the low 64 bits (as a static_cast of __int128 does)
  explicit constexpr operator std::int64_t() const { return static_cast<std::int64_t>(lo_); }
  explicit constexpr operator std::uint64_t() const { return lo_; }
  explicit constexpr operator int() const { return static_cast<int>(static_cast<std::int64_t>(lo_)); }

  friend constexpr int128 operator+(int128 a, int128 b) {
    const std::uint64_t lo = a.lo_ + b.lo_;
    return from_halves(a.hi_ + b.hi_ + (lo < a.lo_ ? 1 : 0), lo);
  }
  friend constexpr int128 operator~(int128 a) { return from_halves(~a.hi_, ~a.lo_); }
  friend constexpr int128 operator-(int128 a) { return ~a + int128(1); }
  friend constexpr int128 operator-(int128 a, int128 b) { return a + -b; }
  // modulo 2^128, from the 32-bit limbs of each operand
  friend constexpr int128 operator*(int128 a, int128 b) {
    const std::uint64_t x[4] = {a.lo_ & 0xffffffffu, a.lo_ >> 32, a.hi_ & 0xffffffffu, a.hi_ >> 32};
    const std::uint64_t y[4] = {b.lo_ & 0xffffffffu, b.lo_ >> 32, b.hi_ & 0xffffffffu, b.hi_ >> 32};
    std::uint64_t r[4] = {0, 0, 0, 0};  // 32-bit limbs of the product, low first
    for (int i = 0; i < 4; ++i) {
      std::uint64_t carry = 0;
      for (int j = 0; i + j < 4; ++j) {  // the limbs from 2^128 up are dropped
        const std::uint64_t t = x[i] * y[j] + r[i + j] + carry;  // <= (2^32 - 1)^2 + 2 (2^32 - 1) < 2^64
        r[i + j] = t & 0xffffffffu;
        carry = t >> 32;
      }
    }
    return from_halves((r[3] << 32) | r[2], (r[1] << 32) | r[0]);
  }
  friend constexpr int128 operator<<(int128 a, int s) {
    if (s <= 0) return a;
    if (s >= 128) return int128();
    if (s >= 64) return from_halves(a.lo_ << (s - 64), 0);
    return from_halves((a.hi_ << s) | (a.lo_ >> (64 - s)), a.lo_ << s);
  }
  // arithmetic: rounds toward minus infinity, as >> of a negative __int128 does
  friend constexpr int128 operator>>(int128 a, int s) {
    const std::uint64_t fill = a.negative() ? ~std::uint64_t{0} : 0;
    if (s <= 0) return a;
    if (s >= 128) return from_halves(fill, fill);
    if (s >= 64) return from_halves(fill, s == 64 ? a.hi_ : (a.hi_ >> (s - 64)) | (fill << (128 - s)));
    return from_halves((a.hi_ >> s) | (fill << (64 - s)), (a.lo_ >> s) | (a.hi_ << (64 - s)));
  }
  friend constexpr bool operator==(int128 a, int128 b) { return a.hi_ == b.hi_ && a.lo_ == b.lo_; }
  friend constexpr bool operator!=(int128 a, int128 b) { return !(a == b); }
  friend constexpr bool operator<(int128 a, int128 b) {
    const auto ah = static_cast<std::int64_t>(a.hi_), bh = static_cast<std::int64_t>(b.hi_);
    return ah != bh ? ah < bh : a.lo_ < b.lo_;
  }
  friend constexpr bool operator>(int128 a, int128 b) { return b < a; }
  friend constexpr bool operator<=(int128 a, int128 b) { return !(b < a); }
  friend constexpr bool operator>=(int128 a, int128 b) { return !(a < b); }

  int128& operator+=(int128 b) { return *this = *this + b; }
  int128& operator-=(int128 b) { return *this = *this - b; }
  int128& operator++() { return *this += 1; }
  int128& operator--() { return *this -= 1; }

  constexpr bool bit(int i) const { return (((i < 64 ? lo_ : hi_) >> (i & 63)) & 1) != 0; }
  // the unsigned comparison of the two halves
  constexpr bool unsigned_less(int128 b) const { return hi_ != b.hi_ ? hi_ < b.hi_ : lo_ < b.lo_; }

 private:
  std::uint64_t hi_ = 0, lo_ = 0;
};

struct quotient_remainder {
  int128 quotient, remainder;
};

// unsigned magnitudes, one quotient bit per step from the dividend's top bit down
constexpr quotient_remainder divide_unsigned(int128 n, int128 d) {
  if (n.high() == 0 && d.high() == 0) return {int128(n.low() / d.low()), int128(n.low() % d.low())};
  int top = 127;
  while (top > 0 && !n.bit(top)) --top;
  int128 q, r;
  for (int i = top; i >= 0; --i) {
    r = (r << 1) + int128(n.bit(i) ? 1 : 0);
    if (!r.unsigned_less(d)) {
      r = r - d;
      q = q + (int128(1) << i);
    }
  }
  return {q, r};
}

// truncating toward zero, the remainder taking the dividend's sign (as C++
// does); d != 0
constexpr quotient_remainder divide(int128 n, int128 d) {
  const bool nn = n.negative(), nd = d.negative();
  const quotient_remainder m = divide_unsigned(nn ? -n : n, nd ? -d : d);
  return {nn != nd ? -m.quotient : m.quotient, nn ? -m.remainder : m.remainder};
}
constexpr int128 operator/(int128 n, int128 d) { return divide(n, d).quotient; }
constexpr int128 operator%(int128 n, int128 d) { return divide(n, d).remainder; }

}  // namespace test_ref
