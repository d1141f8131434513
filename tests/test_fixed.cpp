// Fixed-point arithmetic (core/fixed.hpp, core/wide.hpp): rounding on
// negative ties, saturation, format conversions, floor / ceil / round
// division, and the wide products against an exact 128-bit reference. The
// portable (no __int128) path of wide.hpp is checked by test_fixed_portable.cpp
// in the same binary, through the same reference.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>

#include "scanshade/core/fixed.hpp"
#include "scanshade/core/wide.hpp"
#include "wide_reference.hpp"

namespace {

using namespace scanshade;

TEST(ShiftRightRound, TiesAwayFromZero) {
  // x.5 in Q1: raw = 2x
  EXPECT_EQ(shift_right_round(-5, 1), -3);  // -2.5 -> -3
  EXPECT_EQ(shift_right_round(-3, 1), -2);  // -1.5 -> -2
  EXPECT_EQ(shift_right_round(-1, 1), -1);  // -0.5 -> -1
  EXPECT_EQ(shift_right_round(1, 1), 1);    // 0.5 -> 1
  EXPECT_EQ(shift_right_round(5, 1), 3);    // 2.5 -> 3
  EXPECT_EQ(shift_right_round(3, 1), 2);    // 1.5 -> 2
  // Q16 ties and near-ties
  EXPECT_EQ(shift_right_round(-(5 << 15), 16), -3);
  EXPECT_EQ(shift_right_round(-(5 << 15) + 1, 16), -2);
  EXPECT_EQ(shift_right_round((5 << 15) - 1, 16), 2);
  EXPECT_EQ(shift_right_round(0, 16), 0);
  EXPECT_EQ(shift_right_round(12345, 0), 12345);
  EXPECT_EQ(shift_right_round(-12345, 0), -12345);
  static_assert(shift_right_round(-5, 1) == -3 && shift_right_round(5, 1) == 3);
}

TEST(ShiftRightRound, SymmetricAndNearestOverASweep) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 200000; ++i) {
    const int s = static_cast<int>(rng() % 40);
    const auto v = static_cast<std::int64_t>(rng() >> 2) >> (rng() % 40);
    const std::int64_t r = shift_right_round(v, s);
    EXPECT_EQ(shift_right_round(-v, s), -r);
    ASSERT_EQ(r, test_ref::round_div_exact(v, std::int64_t{1} << s)) << v << " >> " << s;
  }
}

TEST(Divisions, FloorCeilRoundOnNegatives) {
  EXPECT_EQ(div_floor(-7, 2), -4);
  EXPECT_EQ(div_floor(-8, 2), -4);
  EXPECT_EQ(div_floor(7, 2), 3);
  EXPECT_EQ(div_floor(-1, 16), -1);
  EXPECT_EQ(div_floor(0, 16), 0);
  EXPECT_EQ(div_ceil(-7, 2), -3);
  EXPECT_EQ(div_ceil(7, 2), 4);
  EXPECT_EQ(div_ceil(-8, 2), -4);
  EXPECT_EQ(div_ceil(1, 16), 1);
  EXPECT_EQ(div_ceil(-15, 16), 0);
  EXPECT_EQ(div_round(-5, 2), -3);  // -2.5
  EXPECT_EQ(div_round(-3, 2), -2);  // -1.5
  EXPECT_EQ(div_round(5, 2), 3);
  EXPECT_EQ(div_round(-7, 3), -2);  // -2.33
  EXPECT_EQ(div_round(-8, 3), -3);  // -2.67
  std::mt19937_64 rng(2);
  for (int i = 0; i < 200000; ++i) {
    const auto n = static_cast<std::int64_t>(rng() >> 4) - (std::int64_t{1} << 59);
    const auto d = static_cast<std::int64_t>(rng() % 100000) + 1;
    const std::int64_t f = div_floor(n, d), c = div_ceil(n, d);
    ASSERT_LE(f * d, n);
    ASSERT_GT((f + 1) * d, n);
    ASSERT_GE(c * d, n);
    ASSERT_LT((c - 1) * d, n);
    ASSERT_EQ(div_round(n, d), test_ref::round_div_exact(n, d)) << n << " / " << d;
  }
}

// div_floor's 32-bit road (both operands inside int32) and the 64-bit one
// meet at the int32 bounds: each quotient checked by its definition, at
// every width and on both sides of the bounds.
TEST(Divisions, FloorAcrossTheInt32Bounds) {
  constexpr std::int64_t lo = std::numeric_limits<std::int32_t>::min(), hi = std::numeric_limits<std::int32_t>::max();
  const std::int64_t edges[] = {lo - 1, lo, lo + 1, -1, 0, 1, hi - 1, hi, hi + 1};
  const std::int64_t dens[] = {1, 2, 3, 16, 255, hi - 1, hi, hi + 1, std::int64_t{1} << 40};
  auto check = [](std::int64_t n, std::int64_t d) {  // |n|, d < 2^62: f d and the remainder fit
    const std::int64_t f = div_floor(n, d), r = n - f * d;
    ASSERT_GE(r, 0) << n << " / " << d;
    ASSERT_LT(r, d) << n << " / " << d;
  };
  for (std::int64_t n : edges)
    for (std::int64_t d : dens) check(n, d);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 200000; ++i) {
    const auto n = static_cast<std::int64_t>(rng()) >> (2 + rng() % 62);  // every width below 2^62, both signs
    const auto d = (static_cast<std::int64_t>(rng() >> 2) >> (rng() % 62)) | 1;
    check(n, d);
  }
}

TEST(Saturation, SaturateTo) {
  EXPECT_EQ(saturate_to<std::int16_t>(40000), 32767);
  EXPECT_EQ(saturate_to<std::int16_t>(-40000), -32768);
  EXPECT_EQ(saturate_to<std::int16_t>(-32768), -32768);
  EXPECT_EQ(saturate_to<std::uint8_t>(-1), 0);
  EXPECT_EQ(saturate_to<std::uint8_t>(256), 255);
  EXPECT_EQ(saturate_to<std::uint8_t>(255), 255);
  EXPECT_EQ(saturate_to<std::int32_t>(std::numeric_limits<std::int64_t>::max()), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(saturate_to<std::int32_t>(std::numeric_limits<std::int64_t>::min()), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(saturate_to<std::uint16_t>(65535), 65535);
  EXPECT_EQ(clamp_i64(-5, 0, 10), 0);
  EXPECT_EQ(clamp_i64(50, 0, 10), 10);
}

TEST(Fixed, MulRoundRoundsAndSaturates) {
  using q8 = fixed<8>;
  // 1.5 * 1.5 = 2.25 exactly
  EXPECT_EQ(mul_round(q8::from_raw(384), q8::from_raw(384)).raw(), 576);
  // 0.5/256 * 1 -> ties: raw 1 * raw 128 = 128 / 256 = 0.5 LSB -> 1; negative -> -1
  EXPECT_EQ(mul_round(q8::from_raw(1), q8::from_raw(128)).raw(), 1);
  EXPECT_EQ(mul_round(q8::from_raw(-1), q8::from_raw(128)).raw(), -1);
  EXPECT_EQ(mul_round(q8::from_raw(-3), q8::from_raw(128)).raw(), -2);  // -1.5 LSB
  // saturation
  const q16 big = q16::from_int(30000);
  EXPECT_EQ(mul_round(big, big).raw(), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(mul_round(big, -big).raw(), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(q16::from_int(40000).raw(), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(q16::from_int(-40000).raw(), std::numeric_limits<std::int32_t>::min());
  // q30: 0.5 * -0.5
  EXPECT_EQ(mul_round(q30::from_raw(1 << 29), q30::from_raw(-(1 << 29))).raw(), -(1 << 28));
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100000; ++i) {
    const auto a = static_cast<std::int32_t>(rng()), b = static_cast<std::int32_t>(rng());
    const std::int64_t exact = test_ref::round_shift_exact(std::int64_t{a} * b, 16);
    const std::int64_t want = clamp_i64(exact, INT32_MIN, INT32_MAX);
    ASSERT_EQ(mul_round(q16::from_raw(a), q16::from_raw(b)).raw(), want) << a << " * " << b;
  }
}

TEST(Fixed, Conversions) {
  const q16 x = q16::from_raw(-(5 << 15));  // -2.5
  EXPECT_EQ(x.round_to_int(), -3);
  EXPECT_EQ(x.floor_to_int(), -3);
  EXPECT_EQ(q16::from_raw(-(3 << 15)).round_to_int(), -2);  // -1.5
  EXPECT_EQ(q16::from_raw(5 << 15).round_to_int(), 3);
  EXPECT_EQ(q16::from_raw(-1).floor_to_int(), -1);
  // Q16 -> Q8: round to nearest, ties away from zero
  const auto y = q16::from_raw(-(3 << 7)).convert_round<8, std::int32_t>();  // -1.5 LSB of Q8
  EXPECT_EQ(y.raw(), -2);
  EXPECT_EQ((q16::from_raw(3 << 7).convert_round<8, std::int32_t>().raw()), 2);
  EXPECT_EQ((q16::from_raw((1 << 8) - 1).convert_round<8, std::int32_t>().raw()), 1);
  // Q8 -> Q16 is exact
  EXPECT_EQ((fixed<8>::from_raw(-77).convert_round<16, std::int32_t>().raw()), -77 * 256);
  // Q16 -> Q30 saturates (|x| >= 2 does not fit)
  EXPECT_EQ((q16::from_int(3).convert_round<30, std::int32_t>().raw()), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ((q16::from_int(-3).convert_round<30, std::int32_t>().raw()), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ((q16::from_int(1).convert_round<30, std::int32_t>().raw()), q30::one_raw);
  // Q30 -> Q16 -> Q30 keeps the value within half a Q16 step
  std::mt19937 rng(4);
  for (int i = 0; i < 10000; ++i) {
    const auto r = static_cast<std::int32_t>(rng()) / 2;
    const auto back = q30::from_raw(r).convert_round<16, std::int32_t>().convert_round<30, std::int32_t>();
    ASSERT_LE(std::abs(std::int64_t{back.raw()} - r), std::int64_t{1} << 13);
  }
  // into a narrower rep: saturated
  EXPECT_EQ((q16::from_int(1000).convert_round<8, std::int16_t>().raw()), 32767);
  EXPECT_EQ((fixed<8, std::int16_t>::from_raw_rounded<16>(-(1000 << 16)).raw()), -32768);
  // mixing formats needs a conversion: different types
  static_assert(!std::is_same_v<q16, q30>);
}

// ---- wide products ---------------------------------------------------------

struct wide_fns {
  std::int64_t (*mul_shift)(std::int64_t, std::int64_t, int);
  std::int64_t (*mul_div)(std::int64_t, std::int64_t, std::int64_t);
  std::int64_t (*mul_shift_half_up)(std::int64_t, std::int64_t, int);
};

}  // namespace

// defined in test_fixed_portable.cpp
wide_fns_portable portable_wide();

namespace {

std::int64_t native_mul_shift(std::int64_t a, std::int64_t b, int s) { return mul_shift_round(a, b, s); }
std::int64_t native_mul_div(std::int64_t a, std::int64_t b, std::int64_t c) { return mul_div_round(a, b, c); }
std::int64_t native_half_up(std::int64_t a, std::int64_t b, int s) { return mul_shift_half_up(a, b, s); }

class Wide : public ::testing::TestWithParam<bool> {
 protected:
  wide_fns fns() const {
    if (GetParam()) return {native_mul_shift, native_mul_div, native_half_up};
    const wide_fns_portable p = portable_wide();
    return {p.mul_shift, p.mul_div, p.mul_shift_half_up};
  }
};

TEST_P(Wide, MulShiftRoundHandCases) {
  const wide_fns f = fns();
  EXPECT_EQ(f.mul_shift(5, 1, 1), 3);
  EXPECT_EQ(f.mul_shift(-5, 1, 1), -3);
  EXPECT_EQ(f.mul_shift(5, -1, 1), -3);
  EXPECT_EQ(f.mul_shift(-3, 1, 1), -2);
  EXPECT_EQ(f.mul_shift(-1, 1, 1), -1);
  EXPECT_EQ(f.mul_shift(7, 9, 0), 63);
  EXPECT_EQ(f.mul_shift(-7, 9, 0), -63);
  EXPECT_EQ(f.mul_shift(0, -9, 5), 0);
  // 2^62 * 2^62 >> 64 = 2^60
  EXPECT_EQ(f.mul_shift(std::int64_t{1} << 62, std::int64_t{1} << 62, 64), std::int64_t{1} << 60);
  EXPECT_EQ(f.mul_shift(-(std::int64_t{1} << 62), std::int64_t{1} << 62, 64), -(std::int64_t{1} << 60));
  // saturation: to +-INT64_MAX
  EXPECT_EQ(f.mul_shift(INT64_MAX, INT64_MAX, 0), INT64_MAX);
  EXPECT_EQ(f.mul_shift(INT64_MAX, -INT64_MAX, 0), -INT64_MAX);
  EXPECT_EQ(f.mul_shift(INT64_MAX, 4, 1), INT64_MAX);
  // large shifts with small products round to 0 (s up to 126 allowed)
  EXPECT_EQ(f.mul_shift(3, 5, 64), 0);
  EXPECT_EQ(f.mul_shift(-3, 5, 70), 0);
  EXPECT_EQ(f.mul_shift(INT64_MAX, INT64_MAX, 126), 1);  // (2^63-1)^2 / 2^126 ~ 1
  EXPECT_EQ(f.mul_shift(std::int64_t{1} << 40, std::int64_t{1} << 40, 81), 1);  // 2^80 / 2^81 = 0.5 -> 1
  EXPECT_EQ(f.mul_shift(-(std::int64_t{1} << 40), std::int64_t{1} << 40, 81), -1);
}

TEST_P(Wide, MulShiftRoundMatchesExact) {
  const wide_fns f = fns();
  std::mt19937_64 rng(5);
  for (int i = 0; i < 300000; ++i) {
    const int ba = static_cast<int>(rng() % 64), bb = static_cast<int>(rng() % 64);
    const auto a = static_cast<std::int64_t>(rng()) >> ba;
    const auto b = static_cast<std::int64_t>(rng()) >> bb;
    const int s = static_cast<int>(rng() % 127);
    ASSERT_EQ(f.mul_shift(a, b, s), test_ref::mul_shift_exact(a, b, s)) << a << " * " << b << " >> " << s;
  }
}

TEST_P(Wide, MulDivRoundHandCases) {
  const wide_fns f = fns();
  EXPECT_EQ(f.mul_div(5, 1, 2), 3);
  EXPECT_EQ(f.mul_div(-5, 1, 2), -3);
  EXPECT_EQ(f.mul_div(-3, 1, 2), -2);
  EXPECT_EQ(f.mul_div(-7, 1, 3), -2);
  EXPECT_EQ(f.mul_div(-8, 1, 3), -3);
  EXPECT_EQ(f.mul_div(INT64_MAX, INT64_MAX, INT64_MAX), INT64_MAX);
  EXPECT_EQ(f.mul_div(INT64_MAX, -INT64_MAX, INT64_MAX), -INT64_MAX);
  EXPECT_EQ(f.mul_div(INT64_MAX, INT64_MAX, 1), INT64_MAX);   // saturates
  EXPECT_EQ(f.mul_div(-INT64_MAX, INT64_MAX, 3), -INT64_MAX);
  EXPECT_EQ(f.mul_div(std::int64_t{1} << 62, std::int64_t{1} << 62, std::int64_t{1} << 62), std::int64_t{1} << 62);
  EXPECT_EQ(f.mul_div(0, 12345, 7), 0);
}

TEST_P(Wide, MulDivRoundMatchesExact) {
  const wide_fns f = fns();
  std::mt19937_64 rng(6);
  for (int i = 0; i < 300000; ++i) {
    const auto a = static_cast<std::int64_t>(rng()) >> (rng() % 64);
    const auto b = static_cast<std::int64_t>(rng()) >> (rng() % 64);
    auto c = static_cast<std::int64_t>(rng() >> 1) >> (rng() % 63);
    if (c <= 0) c = 1;
    ASSERT_EQ(f.mul_div(a, b, c), test_ref::mul_div_exact(a, b, c)) << a << " * " << b << " / " << c;
  }
}

TEST_P(Wide, MulShiftHalfUpHandCases) {
  const wide_fns f = fns();
  EXPECT_EQ(f.mul_shift_half_up(5, 1, 1), 3);    // 2.5 -> 3
  EXPECT_EQ(f.mul_shift_half_up(-5, 1, 1), -2);  // -2.5 -> -2: half up, not away from zero
  EXPECT_EQ(f.mul_shift_half_up(-7, 1, 2), -2);  // -1.75 -> -2
  EXPECT_EQ(f.mul_shift_half_up(-1, 1, 1), 0);   // -0.5 -> 0
  EXPECT_EQ(f.mul_shift_half_up(-1, 1, 2), 0);
  EXPECT_EQ(f.mul_shift_half_up(0, -9, 3), 0);
  EXPECT_EQ(f.mul_shift_half_up(std::int64_t{1} << 40, -(std::int64_t{1} << 40), 20), -(std::int64_t{1} << 60));
}

// every product whose result fits 62 bits, the range its callers prove
TEST_P(Wide, MulShiftHalfUpMatchesExact) {
  const wide_fns f = fns();
  std::mt19937_64 rng(7);
  for (int i = 0; i < 300000; ++i) {
    const int ba = static_cast<int>(rng() % 64), bb = static_cast<int>(rng() % 64);
    const auto a = static_cast<std::int64_t>(rng()) >> ba;
    const auto b = static_cast<std::int64_t>(rng()) >> bb;
    const int s = 1 + static_cast<int>(rng() % 126);
    const test_ref::i128 q = (static_cast<test_ref::i128>(a) * b) >> s;
    if (q > (std::int64_t{1} << 62) || q < -(std::int64_t{1} << 62)) continue;
    ASSERT_EQ(f.mul_shift_half_up(a, b, s), test_ref::mul_shift_half_up_exact(a, b, s)) << a << " * " << b << " >> " << s;
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, Wide, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "Int128" : "Portable"; });

}  // namespace
