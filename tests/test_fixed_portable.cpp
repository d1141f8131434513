// The portable (no __int128, Cortex-M0+) path of core/wide.hpp, compiled with
// __SIZEOF_INT128__ hidden and SCANSHADE_WIDE_MUL16 set (the 16-bit-piece
// products of a CPU without a long multiply; see tests/CMakeLists.txt) inside
// its own namespace so that it cannot be confused with the native path at
// link time. Tested by test_fixed.cpp (Wide/*.Portable) and below.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <utility>

#include "wide_reference.hpp"

#if defined(__SIZEOF_INT128__)
#error "this file must be compiled with -U__SIZEOF_INT128__"
#endif
#if !defined(SCANSHADE_WIDE_MUL16)
#error "this file must be compiled with -DSCANSHADE_WIDE_MUL16"
#endif

namespace portable {
#include "scanshade/core/wide.hpp"
}  // namespace portable

wide_fns_portable portable_wide() {
  return {[](std::int64_t a, std::int64_t b, int s) { return portable::scanshade::mul_shift_round(a, b, s); },
          [](std::int64_t a, std::int64_t b, std::int64_t c) { return portable::scanshade::mul_div_round(a, b, c); },
          [](std::int64_t a, std::int64_t b, int s) { return portable::scanshade::mul_shift_half_up(a, b, s); }};
}

namespace {
namespace w = portable::scanshade;

// A deterministic 64-bit sweep (Knuth's MMIX linear congruential generator)
struct lcg {
  std::uint64_t state;
  std::uint64_t operator()() {
    state = state * 6364136223846793005u + 1442695040888963407u;
    return state;
  }
};

// Edge values of each width and a deterministic sweep (an LCG), against the
// plain products of the host (exact: the operands are 32-bit, or the 64 x 32
// product is taken modulo 2^64 on both sides).
TEST(WidePieces, NarrowProductsMatchThePlainProducts) {
  static_assert(w::wide_mul16, "the 16-bit-piece products are the ones under test");
  // (0x7fff, 0x8000, 0xffff8000, 0xffff7fff: the bounds of 16-bit operands)
  const std::uint32_t edges[] = {0u, 1u, 2u, 0xffffu, 0x10000u, 0x10001u, 0x7fffffffu, 0x80000000u, 0xfffeffffu,
                                 0xffff0000u, 0xffffffffu, 240u, 4095u, 0x7fffu, 0x8000u, 0xffff8000u, 0xffff7fffu};
  lcg next{0x9e3779b97f4a7c15u};
  std::uint32_t values[17 + 2000];
  std::size_t count = 0;
  for (std::uint32_t e : edges) values[count++] = e;
  for (int i = 0; i < 2000; ++i) {
    const std::uint64_t r = next();
    values[count++] = static_cast<std::uint32_t>(r >> (32 + (r & 31)));  // every magnitude
  }
  for (std::size_t i = 0; i < count; ++i) {
    ASSERT_EQ(w::square_u32_wide(values[i]), std::uint64_t{values[i]} * values[i]) << values[i] << "^2";
    for (std::size_t j = i; j < count; j += 1 + (j % 37)) {
      const std::uint32_t a = values[i], b = values[j];
      ASSERT_EQ(w::mul_u32_wide(a, b), std::uint64_t{a} * b) << a << " * " << b;
      ASSERT_EQ(w::mul_u32_wide(b, a), std::uint64_t{a} * b) << b << " * " << a;
      const auto sa = static_cast<std::int32_t>(a), sb = static_cast<std::int32_t>(b);
      ASSERT_EQ(w::mul_i32_wide(sa, sb), std::int64_t{sa} * sb) << sa << " * " << sb;
      ASSERT_EQ(w::mul_i32_wide_call(sa, sb), std::int64_t{sa} * sb) << sa << " * " << sb;
      ASSERT_EQ(w::mul_i32_wide_call(sb, sa), std::int64_t{sa} * sb) << sb << " * " << sa;
      const auto big = static_cast<std::int64_t>(next());
      const auto want =
          static_cast<std::int64_t>(static_cast<std::uint64_t>(big) * static_cast<std::uint64_t>(std::int64_t{sb}));
      ASSERT_EQ(w::mul_i64_i32(big, sb), want) << big << " * " << sb;
      // a column: below 2^16
      const std::uint32_t col = b & 0xffffu;
      ASSERT_EQ(w::mul_i64_u16(big, col), static_cast<std::int64_t>(static_cast<std::uint64_t>(big) * col)) << big << " * " << col;
      ASSERT_EQ(w::times_sign(big, (a & 1u) != 0 ? -1 : 1), (a & 1u) != 0 ? static_cast<std::int64_t>(0u - static_cast<std::uint64_t>(big)) : big);
    }
  }
}

// normalise_shift and bit_width_u64_words (the halving that stands in for
// __builtin_clz, a library call on ARMv6-M) against the host's clz, at every
// bit position (each power of two and its neighbours) and on a sweep.
TEST(WidePieces, NormaliseShiftAndBitWidthMatchTheHostsCount) {
  lcg next{0x6a09e667f3bcc909u};
  auto check = [](std::uint64_t v) {
    ASSERT_EQ(w::bit_width_u64_words(v), v == 0 ? 0 : 64 - __builtin_clzll(v)) << v;
    const auto lo = static_cast<std::uint32_t>(v);
    if (lo != 0) {
      ASSERT_EQ(w::normalise_shift(lo), __builtin_clz(lo)) << lo;
    }
  };
  check(0);
  for (int b = 0; b < 64; ++b) {
    const std::uint64_t p = std::uint64_t{1} << b;
    check(p);
    check(p - 1);
    check(p + 1);
    check(p | (p >> 1));
  }
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t r = next();
    check(r >> (r & 63));
  }
}

// sum_squares_i32 and cube_q30_up (fast Phong's set-up: a vector's length,
// a segment's L^3) against the host's 64-bit arithmetic, at the edges (every
// sign, INT32_MIN, the 16-bit pieces' bounds; cube_q30_up up to its bound
// 2^31 - 1) and on a sweep of every magnitude.
TEST(WidePieces, SumOfSquaresAndCubeMatchThePlainProducts) {
  const std::int32_t edges[] = {0, 1, -1, 0x7fff, -0x8000, 0x8000, 0xffff, -0xffff, 0x10000, 1 << 30, -(1 << 30),
                                0x7fffffff, INT32_MIN, INT32_MIN + 1};
  lcg next{0x2545f4914f6cdd1du};
  auto any = [&] {
    const std::uint64_t r = next();
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(r >> 32) >> (r & 31));
  };
  auto plain_sum = [](std::int32_t x, std::int32_t y, std::int32_t z) {
    return static_cast<std::uint64_t>(std::int64_t{x} * x) + static_cast<std::uint64_t>(std::int64_t{y} * y) +
           static_cast<std::uint64_t>(std::int64_t{z} * z);
  };
  for (std::int32_t x : edges)
    for (std::int32_t y : edges)
      for (std::int32_t z : edges) ASSERT_EQ(w::sum_squares_i32(x, y, z), plain_sum(x, y, z)) << x << " " << y << " " << z;
  for (int i = 0; i < 200000; ++i) {
    const std::int32_t x = any(), y = any() * ((i & 1) != 0 ? -1 : 1), z = any() * ((i & 2) != 0 ? -1 : 1);
    ASSERT_EQ(w::sum_squares_i32(x, y, z), plain_sum(x, y, z)) << x << " " << y << " " << z;
  }
  auto plain_cube = [](std::int64_t l) { return ((((l * l) >> 30) + 1) * l >> 30) + 1; };
  const std::uint32_t cube_edges[] = {0u, 1u, 0xffffu, 0x10000u, 1u << 30, (1u << 30) + 1, 0x7ffffffeu, 0x7fffffffu};
  for (std::uint32_t l : cube_edges) ASSERT_EQ(w::cube_q30_up(l), plain_cube(l)) << l;
  for (int i = 0; i < 200000; ++i) {
    const auto l = static_cast<std::uint32_t>(any()) & 0x7fffffffu;
    ASSERT_EQ(w::cube_q30_up(l), plain_cube(l)) << l;
  }
}

// div_by (one divisor's reciprocal, then a high product and one correction
// per quotient: fast Phong's per-segment coefficients) against the division,
// at the edges of the numerator and divisor ranges and on a sweep of every
// magnitude, both signs.
// cross_i32 (a b - c d): its 32-bit path below 2^15 and its wide one beyond,
// against the host's 64-bit products, at the bounds of the narrow path.
TEST(WidePieces, CrossProductMatchesThePlainProducts) {
  const std::int32_t edges[] = {0, 1, -1, 0x7fff, -0x7fff, -0x8000, 0x8000, -0x8001, 3840, -3840, 0x7fffffff, INT32_MIN,
                                65535, -65536, 1 << 23, -(1 << 23)};
  std::uint64_t state = 0x2545f4914f6cdd1du;
  auto next = [&state] {
    state = state * 6364136223846793005u + 1442695040888963407u;
    const auto r = static_cast<std::uint32_t>(state >> 32);
    return static_cast<std::int32_t>(r) >> (r & 31);  // every magnitude up to 2^31
  };
  auto want = [](std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t d) {
    return std::int64_t{a} * b - std::int64_t{c} * d;
  };
  std::uint64_t narrow = 0;
  for (std::int32_t a : edges)
    for (std::int32_t b : edges)
      for (std::int32_t c : edges)
        for (std::int32_t d : {std::int32_t{0x7fff}, std::int32_t{-0x8000}, std::int32_t{0x8000}, std::int32_t{-5}}) {
          if ((a == INT32_MIN || c == INT32_MIN) && (b == INT32_MIN || d == INT32_MIN)) continue;  // beyond int64
          ASSERT_EQ(w::cross_i32(a, b, c, d), want(a, b, c, d)) << a << " " << b << " " << c << " " << d;
        }
  for (int i = 0; i < 200000; ++i) {
    const std::int32_t a = next(), b = next(), c = next(), d = next();
    if ((a == INT32_MIN || c == INT32_MIN) && (b == INT32_MIN || d == INT32_MIN)) continue;
    ASSERT_EQ(w::cross_i32(a, b, c, d), want(a, b, c, d)) << a << " " << b << " " << c << " " << d;
    narrow += (a >= -0x8000 && a < 0x8000 && b >= -0x8000 && b < 0x8000 && c >= -0x8000 && c < 0x8000 && d >= -0x8000 &&
               d < 0x8000);
  }
  EXPECT_GT(narrow, 1000u);  // both paths ran
}

// cross_i64_i32 (a x - b y, 64-bit a and b, 32-bit x and y): its 32-bit-word
// path (a, b inside int32, |x|, |y| < 2^14) and its wide one, against the
// host's products, at the bounds of the narrow path (every a x - b y inside
// int64, as plane_of's bounds keep it).
TEST(WidePieces, GradientNumeratorMatchesThePlainProducts) {
  const std::int64_t wide_edges[] = {0, 1, -1, 0xffff, 0x10000, -0x10000, -0x10001, 0x7fffffff, INT32_MIN,
                                     std::int64_t{INT32_MAX} + 1, std::int64_t{INT32_MIN} - 1, 255 << 16, -(255 << 16)};
  const std::int32_t narrow_edges[] = {0, 1, -1, 3840, -3840, 0x3fff, -0x3fff, -0x4000, 0x4000, -0x4001, 1 << 30, -(1 << 30)};
  auto want = [](std::int64_t a, std::int32_t x, std::int64_t b, std::int32_t y) {
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) * static_cast<std::uint64_t>(std::int64_t{x}) -
                                     static_cast<std::uint64_t>(b) * static_cast<std::uint64_t>(std::int64_t{y}));
  };
  for (std::int64_t a : wide_edges)
    for (std::int32_t x : narrow_edges)
      for (std::int64_t b : wide_edges)
        for (std::int32_t y : narrow_edges) ASSERT_EQ(w::cross_i64_i32(a, x, b, y), want(a, x, b, y)) << a << " " << x << " " << b << " " << y;
  lcg next{0x9e3779b97f4a7c15u};
  std::uint64_t narrow = 0;
  for (int i = 0; i < 200000; ++i) {
    const auto r = next();
    // (|a|, |b| <= 2^31: the exact a x - b y inside int64, as plane_of's bounds keep it)
    const auto a = static_cast<std::int64_t>(next()) >> (32 + (r & 31)), b = static_cast<std::int64_t>(next()) >> (32 + ((r >> 6) & 31));
    const auto x = static_cast<std::int32_t>(next() >> 32) >> (1 + ((r >> 12) & 15) + ((r >> 16) & 15)),
               y = static_cast<std::int32_t>(next() >> 32) >> (1 + ((r >> 20) & 15) + ((r >> 24) & 15));
    ASSERT_EQ(w::cross_i64_i32(a, x, b, y), want(a, x, b, y)) << a << " " << x << " " << b << " " << y;
    narrow += (a == static_cast<std::int32_t>(a) && b == static_cast<std::int32_t>(b) && x > -0x4000 && x < 0x4000 &&
               y > -0x4000 && y < 0x4000);
  }
  EXPECT_GT(narrow, 1000u);  // both paths ran
}

// div_2by1_u32 (Knuth's algorithm D in 16-bit digits) against the 64-bit
// division, at the estimate's correction edges (d's low half all ones or
// zero, n1 just below d) and at random; and reciprocal_62 (its 32-bit path
// for w below 2^32, the division above) against floor(2^62 / w).
TEST(WidePieces, TwoByOneDivisionAndReciprocal62MatchTheDivision) {
  static_assert(w::wide_div_call, "the digit steps are the path under test");
  std::uint64_t state = 0x853c49e6748fea9bu;
  auto next = [&state] {
    state = state * 6364136223846793005u + 1442695040888963407u;
    return static_cast<std::uint32_t>(state >> 32);
  };
  auto check = [](std::uint32_t n1, std::uint32_t n0, std::uint32_t d) {
    const std::uint64_t n = (std::uint64_t{n1} << 32) | n0;
    const w::quotient_u32 got = w::div_2by1_u32(n1, n0, d);
    ASSERT_EQ(got.q, n / d) << n1 << " " << n0 << " / " << d;
    ASSERT_EQ(got.r, n % d) << n1 << " " << n0 << " / " << d;
  };
  const std::uint32_t ds[] = {0x80000000u, 0x8000ffffu, 0x80010000u, 0xffffffffu, 0xffff0000u, 0xfffeffffu, 0x80008000u,
                              0xc0000001u};
  for (std::uint32_t d : ds)
    for (std::uint32_t n1 : {0u, 1u, d - 1, d >> 1, d - 0x10000u})
      for (std::uint32_t n0 : {0u, 1u, 0xffffu, 0x10000u, 0xffffffffu, 0x7fffffffu}) check(n1, n0, d);
  for (int i = 0; i < 1000000; ++i) {
    const std::uint32_t d = next() | 0x80000000u;
    const std::uint32_t n1 = next() % d;
    check(n1, next(), d);
  }
  std::uint64_t checked = 0;
  auto check_w = [&](std::uint64_t v) {
    if (v == 0 || v >= (std::uint64_t{1} << 40)) return;
    const auto sw = static_cast<std::int64_t>(v);
    ASSERT_EQ(w::reciprocal_62(sw), (std::int64_t{1} << 62) / sw) << v;
    ++checked;
  };
  for (int e = 1; e <= 40; ++e) {
    const std::uint64_t lo = std::uint64_t{1} << (e - 1), hi = (std::uint64_t{1} << e) - 1;
    for (std::uint64_t k = 0; k < 3; ++k) { check_w(lo + k); check_w(hi - k); }
  }
  for (int i = 0; i < 1000000; ++i) {
    const int e = 1 + static_cast<int>(next() % 40);
    check_w((std::uint64_t{1} << (e - 1)) | (((std::uint64_t{next()} << 32) | next()) & ((std::uint64_t{1} << (e - 1)) - 1)));
  }
  EXPECT_GT(checked, 1000000u);
}

// reciprocal_word (the seed table and three Newton steps, then one step up
// on the exact remainder) against the 64-bit division: at each seed cell's
// edges, 2^31 and 2^32 - 1, a stride through every d and at random; and
// reciprocal_62_u32 (2^t R plus the fraction's floor, then one step up on
// the remainder) at every shift count, with each seed cell's edges shifted
// down, 2^30 and its neighbours (the division from there), and at random.
// The whole range of both was checked on the host once, 2^31 d and 2^32 w.
TEST(WidePieces, WordReciprocalAndReciprocal62U32MatchTheDivision) {
  static_assert(w::div32_call, "the reciprocal is the path under test");
  lcg next{0x9e3779b97f4a7c15u};
  auto check_d = [](std::uint32_t d) {
    const w::word_reciprocal got = w::reciprocal_word(d);
    const std::uint64_t v = ~std::uint64_t{0} / d - (std::uint64_t{1} << 32);
    ASSERT_EQ(got.v, v) << d;
    ASSERT_EQ(got.r, (~std::uint64_t{0} - ((std::uint64_t{1} << 32) + v) * d) + 1u) << d;
  };
  for (std::uint32_t j = 32; j < 64; ++j) {
    const std::uint32_t edge = j << 26;
    for (std::uint32_t k = 0; k < 4; ++k) {
      check_d(edge + k);
      check_d((edge | ((1u << 26) - 1u)) - k);
    }
  }
  for (std::uint32_t d : {0x80000000u, 0x80000001u, 0xfffffffeu, 0xffffffffu}) check_d(d);
  for (std::uint64_t d = 0x80000000u; d < (std::uint64_t{1} << 32); d += 4099) check_d(static_cast<std::uint32_t>(d));
  for (int i = 0; i < 1000000; ++i) check_d(static_cast<std::uint32_t>(next() >> 32) | 0x80000000u);

  auto check_w = [](std::uint32_t x) {
    if (x == 0) return;
    ASSERT_EQ(w::reciprocal_62_u32(x), (std::int64_t{1} << 62) / x) << x;
  };
  for (int k = 0; k < 32; ++k) {
    const std::uint32_t p = std::uint32_t{1} << k;
    for (std::uint32_t m = 0; m < 4; ++m) {
      check_w(p + m);
      check_w(p - m);
      check_w((p | (p >> 1)) - m);
    }
    for (std::uint32_t j = 32; j < 64; ++j)
      for (std::uint32_t m = 0; m < 2; ++m) {
        check_w(((j << 26) >> (31 - k)) + m);
        check_w((((j + 1u) << 26) - 1u) >> (31 - k));
      }
  }
  for (std::uint32_t x : {1u, 2u, 3u, (1u << 30) - 1u, 1u << 30, (1u << 30) + 1u, 0x80000000u, 0xffffffffu}) check_w(x);
  for (int i = 0; i < 1000000; ++i) {
    const auto r = next();
    check_w(static_cast<std::uint32_t>(r >> 32) >> (r & 31));
  }
}

TEST(WidePieces, DivByMatchesTheDivision) {
  const std::uint32_t divisors[] = {1u, 2u, 3u, 4u, 7u, 255u, 1023u * 1023u, 1024u * 1024u, 0xffffu, 0x10000u, 0x10001u,
                                    0x7fffffffu, 0x80000000u, 0xfffffffbu, 0xffffffffu};
  const std::int64_t edges[] = {0, 1, -1, 2, -2, INT64_MAX, -INT64_MAX, INT64_MAX - 1, std::int64_t{1} << 62,
                                -(std::int64_t{1} << 62), (std::int64_t{1} << 32) - 1, std::int64_t{1} << 32};
  lcg next{0x2545f4914f6cdd1du};
  std::uint64_t checked = 0;
  for (int i = 0; i < 4000; ++i) {
    const std::uint64_t r = next();
    const std::uint32_t d = i < 15 ? divisors[i] : std::max<std::uint32_t>(1u, static_cast<std::uint32_t>(r >> (32 + (r & 31))));
    const w::divisor_u32 dv = w::divisor_of(d);
    for (const std::int64_t n : edges) {
      ASSERT_EQ(w::div_by(n, dv), n / std::int64_t{d}) << n << " / " << d;
      ++checked;
    }
    for (int k = 0; k < 64; ++k) {
      const std::uint64_t v = next();
      const auto n = static_cast<std::int64_t>(v >> (1 + v % 63)) * ((v >> 7) & 1 ? -1 : 1);  // shifts 1..63
      ASSERT_EQ(w::div_by(n, dv), n / std::int64_t{d}) << n << " / " << d;
      // and the multiples of d and their neighbours (where the correction decides)
      const std::int64_t m = (n / std::int64_t{d}) * std::int64_t{d};
      for (const std::int64_t e : {m, m - 1, m + 1})
        if (e != INT64_MIN) {
          ASSERT_EQ(w::div_by(e, dv), e / std::int64_t{d}) << e << " / " << d;
        }
      checked += 4;
    }
  }
  std::printf("[ measured ] %llu quotients checked\n", static_cast<unsigned long long>(checked));
}

// isqrt_digits_u64 is floor(sqrt(v)): r^2 <= v < (r + 1)^2, at the squares
// and their neighbours of every width and on a sweep
TEST(WidePieces, IsqrtDigitsIsTheFloorOfTheRoot) {
  auto check = [](std::uint64_t v) {
    const std::uint64_t r = w::isqrt_digits_u64(v);
    const test_ref::i128 r2 = static_cast<test_ref::i128>(r) * r, n2 = static_cast<test_ref::i128>(r + 1) * (r + 1);
    return r2 <= static_cast<test_ref::i128>(v) && static_cast<test_ref::i128>(v) < n2;
  };
  for (std::uint64_t k = 0; k < (std::uint64_t{1} << 32); k = k * 3 + 1)
    for (const std::uint64_t v : {k * k, k * k + 1, k * k - 1, k * k + 2 * k}) ASSERT_TRUE(check(v)) << v;
  for (const std::uint64_t v : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{2}, std::uint64_t{3}, ~std::uint64_t{0},
                                std::uint64_t{0xfffffffe00000001u}, std::uint64_t{1} << 63, std::uint64_t{1} << 62})
    ASSERT_TRUE(check(v)) << v;
  std::uint64_t state = 0x853c49e6748fea9bu;
  for (int i = 0; i < 200000; ++i) {
    state = state * 6364136223846793005u + 1442695040888963407u;
    const std::uint64_t v = state >> (state & 63);
    ASSERT_TRUE(check(v)) << v;
  }
}

// mul_div_round's 64-bit road (a product below 2^63) and the 128-bit one
// meet at 2^63: products on both sides of it against the exact quotient
TEST(WidePieces, MulDivRoundOnBothSidesOf2To63) {
  const std::int64_t cs[] = {1, 2, 3, 7, 1000, (std::int64_t{1} << 31) + 1, (std::int64_t{1} << 62) - 1};
  for (const std::int64_t c : cs)
    for (const std::int64_t a : {(std::int64_t{1} << 31) - 1, std::int64_t{1} << 31, (std::int64_t{1} << 31) + 1, std::int64_t{3037000499},
                                 std::int64_t{3037000500}})
      for (const std::int64_t b : {a - 1, a, a + 1, 2 * a, 2 * a + 1})
        for (const std::int64_t sa : {a, -a}) ASSERT_EQ(w::mul_div_round(sa, b, c), test_ref::mul_div_exact(sa, b, c)) << sa << " * " << b << " / " << c;
}

// The constant-shift forms the core calls (plane gradients: 42; a vertex's
// x / w and y / w: 66; its depth: 62), whose shifts by a constant are inline:
// the exact rounding at the shift and at shifts beside it, on products whose
// result fits 62 bits (the callers' bound), both signs, ties and zero.
template <int S>
void expect_half_up_by(std::uint64_t seed) {
  lcg next{seed};
  // exact ties, (m / 2) 2^S for odd m, as the product (m 2^j) 2^(S - 1 - j)
  constexpr int j = (S - 1) / 2;
  for (const std::int64_t m : {0, 1, -1, 3, -3, 5, -5}) {
    const std::int64_t a = m * (std::int64_t{1} << j), b = std::int64_t{1} << (S - 1 - j);
    ASSERT_EQ(w::mul_shift_half_up<S>(a, b), test_ref::mul_shift_half_up_exact(a, b, S)) << a << " * " << b;
    ASSERT_EQ(w::mul_shift_half_up<S>(a + 1, b), test_ref::mul_shift_half_up_exact(a + 1, b, S)) << a + 1 << " * " << b;
    ASSERT_EQ(w::mul_shift_half_up<S>(a - 1, b), test_ref::mul_shift_half_up_exact(a - 1, b, S)) << a - 1 << " * " << b;
    for (const std::int64_t x : {a - 1, a, a + 1})  // (NarrowA: either operand first)
      for (const auto& [p, q] : {std::pair{x, b}, std::pair{b, x}})
        ASSERT_EQ((w::mul_shift_half_up<S, true>(p, q)), test_ref::mul_shift_half_up_exact(p, q, S)) << p << " * " << q;
    // ties whose first operand is below 2^32 (NarrowA's words; above 2^64, a product with no low word)
    constexpr int jn = S - 1 < 29 ? S - 1 : 29;
    const std::int64_t an = m * (std::int64_t{1} << jn), bn = std::int64_t{1} << (S - 1 - jn);
    for (const std::int64_t x : {an - 1, an, an + 1})
      ASSERT_EQ((w::mul_shift_half_up<S, true>(x, bn)), test_ref::mul_shift_half_up_exact(x, bn, S)) << x << " * " << bn;
  }
  int tried = 0;
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t r = next();
    const auto a = static_cast<std::int64_t>(next()) >> (r & 63);
    const auto b = static_cast<std::int64_t>(next()) >> ((r >> 6) & 63);
    const test_ref::i128 q = (static_cast<test_ref::i128>(a) * b) >> S;
    if (q > (std::int64_t{1} << 62) || q < -(std::int64_t{1} << 62)) continue;
    ++tried;
    ASSERT_EQ(w::mul_shift_half_up<S>(a, b), test_ref::mul_shift_half_up_exact(a, b, S)) << a << " * " << b << " >> " << S;
    ASSERT_EQ(w::mul_shift_half_up<S>(a, b), w::mul_shift_half_up(a, b, S));
    ASSERT_EQ((w::mul_shift_half_up<S, true>(a, b)), test_ref::mul_shift_half_up_exact(a, b, S)) << a << " * " << b << " >> " << S;
    ASSERT_EQ((w::mul_shift_half_up<S, true>(b, a)), test_ref::mul_shift_half_up_exact(a, b, S)) << b << " * " << a << " >> " << S;
  }
  EXPECT_GT(tried, 50000);
}
TEST(WidePieces, MulShiftHalfUpByAConstantIsTheExactRounding) {
  expect_half_up_by<42>(1);
  expect_half_up_by<62>(2);
  expect_half_up_by<66>(3);
  expect_half_up_by<1>(4);
  expect_half_up_by<63>(5);
  expect_half_up_by<64>(6);
  expect_half_up_by<65>(7);
}

// mul_shift_round at a constant shift (a span's start: 30, NarrowB), against
// the exact rounding (ties away from zero, saturated), both signs, ties,
// zero and saturation; NarrowB's words where b is below 2^32.
template <int S>
void expect_round_by(std::uint64_t seed) {
  lcg next{seed};
  auto check = [](std::int64_t a, std::int64_t b) {
    ASSERT_EQ((w::mul_shift_round<S, true>(a, b)), test_ref::mul_shift_exact(a, b, S)) << a << " * " << b << " >> " << S;
    ASSERT_EQ((w::mul_shift_round<S>(a, b)), test_ref::mul_shift_exact(a, b, S)) << a << " * " << b << " >> " << S;
  };
  // exact ties, (m / 2) 2^S for odd m, with b = 2^jb below 2^32
  constexpr int jb = S - 1 < 31 ? S - 1 : 31;
  for (const std::int64_t m : {0, 1, -1, 3, -3, 5, -5}) {
    const std::int64_t a = m * (std::int64_t{1} << (S - 1 - jb)), b = std::int64_t{1} << jb;
    for (const std::int64_t x : {a - 1, a, a + 1})
      for (const std::int64_t y : {b, -b, b - 1, b + 1}) check(x, y);
  }
  if constexpr (S <= 17) {  // floor(P / 2^(S-1)) = 2^64 - 1 (= 65535 x 281479271743489): the + 1 carries out of 64 bits
    check(281479271743489, std::int64_t{65535} << (S - 1));
    check(-281479271743489, std::int64_t{65535} << (S - 1));
  }
  check(INT64_MAX, 0xffffffff);  // saturated, both signs
  check(INT64_MIN + 1, 0xffffffff);
  check(INT64_MIN + 1, -0xffffffff);
  int narrow = 0;
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t r = next();
    const auto a = static_cast<std::int64_t>(next()) >> (r & 63);
    const auto b = static_cast<std::int64_t>(next()) >> ((r >> 6) & 63);
    if (a == INT64_MIN || b == INT64_MIN) continue;
    narrow += (b < (std::int64_t{1} << 32) && b > -(std::int64_t{1} << 32)) ? 1 : 0;
    check(a, b);
  }
  EXPECT_GT(narrow, 50000);
}
TEST(WidePieces, MulShiftRoundByAConstantIsTheExactRounding) {
  expect_round_by<30>(11);
  expect_round_by<2>(12);
  expect_round_by<31>(13);
  expect_round_by<32>(14);
  expect_round_by<33>(15);
  expect_round_by<63>(16);
  expect_round_by<64>(17);
}

// div_u64_by / mod_u64_by (div_u64_u32 for a divisor below 2^32,
// div_u64_wide above: no library division where a 64-bit one is a call)
// against the host's 64-bit division: divisors and numerators at every
// width and at the words' edges (d = 2^32, the normalisation shifts 0 and
// 31, the estimate's corrections), and at random.
TEST(WidePieces, DivU64ByMatchesTheDivision) {
  static_assert(w::wide_div_call, "the digit steps are the path under test");
  lcg next{0x2545f4914f6cdd1du};
  auto check = [](std::uint64_t n, std::uint64_t d) {
    ASSERT_EQ(w::div_u64_by(n, d), n / d) << n << " / " << d;
    ASSERT_EQ(w::mod_u64_by(n, d), n % d) << n << " % " << d;
  };
  const std::uint64_t edges[] = {1u, 2u, 3u, 0xffffu, 0x10000u, 0x7fffffffu, 0x80000000u, 0xffffffffu,
                                 std::uint64_t{1} << 32, (std::uint64_t{1} << 32) + 1, (std::uint64_t{1} << 33) - 1,
                                 0x80000000ffffffffu, 0x8000000000000000u, 0xffffffff00000000u, 0xfffffffffffffffeu,
                                 ~std::uint64_t{0}, 360000000u, 0x100000001u, 0x1ffffffffu, 0x7fffffffffffffffu};
  for (const std::uint64_t d : edges)
    for (const std::uint64_t n : edges) {
      check(n, d);
      check(n - 1, d);
      check(n * 3, d);
    }
  int wide = 0;
  for (int i = 0; i < 2000000; ++i) {
    const std::uint64_t r = next();
    const std::uint64_t d = (next() >> (r & 63)) | 1u;
    const std::uint64_t n = next() >> ((r >> 6) & 63);
    wide += (d >> 32) != 0 ? 1 : 0;
    check(n, d);
  }
  EXPECT_GT(wide, 400000);  // both paths ran
}
}  // namespace
