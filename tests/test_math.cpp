// Integer maths (core/math.hpp): sine and cosine of exact integer angles
// against std::sin / std::cos, the frame angle for huge frame numbers,
// reciprocal square root and reciprocal against double over sweeps, isqrt,
// and the Q30 vector dot products. Bounds are measured, then asserted a
// little above the measurement.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>

#include "scanshade/core/math.hpp"
#include "wide_reference.hpp"

namespace {

using namespace scanshade;
constexpr double two30 = 1073741824.0;
using test_ref::i128;

// max |sin - std::sin| (and cos) in units of 1, over the given angles
struct sc_error {
  double s = 0, c = 0;
};
sc_error measure(std::int64_t udeg, sc_error e) {
  const sin_cos_q30 r = sin_cos(udeg);
  // reduced exactly first: long double cannot hold a huge angle in radians to 1e-9
  std::int64_t red = udeg % micro_degrees_per_turn;
  if (red < 0) red += micro_degrees_per_turn;
  const long double rad = static_cast<long double>(red) * 3.14159265358979323846264338327950288L / 180e6L;
  e.s = std::max(e.s, static_cast<double>(std::fabs(r.s / static_cast<long double>(two30) - std::sin(rad))));
  e.c = std::max(e.c, static_cast<double>(std::fabs(r.c / static_cast<long double>(two30) - std::cos(rad))));
  return e;
}

TEST(SinCos, AgainstStdOverATurn) {
  sc_error e;
  for (std::int64_t a = 0; a < micro_degrees_per_turn; a += 3'599) e = measure(a, e);  // ~100,000 angles
  // octant edges and quadrant boundaries, where the reduction switches
  for (std::int64_t k = -16; k <= 16; ++k)
    for (std::int64_t d = -3; d <= 3; ++d) e = measure(k * 45'000'000 + d, e);
  std::mt19937_64 rng(7);
  for (int i = 0; i < 100000; ++i) e = measure(static_cast<std::int64_t>(rng() >> 1) - (std::int64_t{1} << 62), e);
  std::printf("sin_cos max error: sin %.3g cos %.3g (2^-30 = %.3g)\n", e.s, e.c, 1.0 / two30);
  // measured: 1.48e-9 (sin), 1.41e-9 (cos), 1.6 LSB of Q30; bound a little above it
  EXPECT_LT(e.s, 2e-9);
  EXPECT_LT(e.c, 2e-9);
}

TEST(SinCos, ExactValues) {
  for (std::int64_t k = -8; k <= 8; ++k) {
    const sin_cos_q30 r = sin_cos(k * 90'000'000);
    const std::int64_t q = ((k % 4) + 4) % 4;
    const std::int32_t s = q == 1 ? q30_one : (q == 3 ? -q30_one : 0);
    const std::int32_t c = q == 0 ? q30_one : (q == 2 ? -q30_one : 0);
    EXPECT_NEAR(r.s, s, 2) << k;
    EXPECT_NEAR(r.c, c, 2) << k;
  }
  const sin_cos_q30 r30 = sin_cos(30'000'000);
  EXPECT_NEAR(r30.s, q30_one / 2, 4);
  // sin^2 + cos^2 = 1 within a few LSB
  for (std::int64_t a = 0; a < micro_degrees_per_turn; a += 1'234'567) {
    const sin_cos_q30 r = sin_cos(a);
    const std::int64_t n = std::int64_t{r.s} * r.s + std::int64_t{r.c} * r.c;
    EXPECT_NEAR(static_cast<double>(n) / (two30 * two30), 1.0, 8.0 / two30) << a;
  }
  static_assert(sin_cos(0).s == 0 && sin_cos(0).c == q30_one);
}

TEST(SinCos, PeriodicAndOddEven) {
  std::mt19937_64 rng(8);
  for (int i = 0; i < 20000; ++i) {
    const auto a = static_cast<std::int64_t>(rng() % 1'000'000'000'000ull);
    const sin_cos_q30 r = sin_cos(a), p = sin_cos(a + 7 * micro_degrees_per_turn), m = sin_cos(-a);
    ASSERT_EQ(r.s, p.s);
    ASSERT_EQ(r.c, p.c);
    ASSERT_NEAR(m.s, -r.s, 1);
    ASSERT_NEAR(m.c, r.c, 1);
  }
}

TEST(AngleAtFrame, ExactForHugeFrames) {
  auto exact = [](std::int64_t base, std::int64_t rate, std::uint64_t frame) {
    const i128 t = static_cast<i128>(base) + static_cast<i128>(rate) * static_cast<i128>(frame);
    i128 r = t % micro_degrees_per_turn;
    if (r < 0) r += micro_degrees_per_turn;
    return static_cast<std::int64_t>(r);
  };
  EXPECT_EQ(angle_at_frame(0, 3'000'000, 100'000), (3'000'000ll * 100'000) % micro_degrees_per_turn);
  EXPECT_EQ(angle_at_frame(0, 3'000'000, 120), 0);
  EXPECT_EQ(angle_at_frame(-1, 0, 0), micro_degrees_per_turn - 1);
  EXPECT_EQ(angle_at_frame(0, -1, 1), micro_degrees_per_turn - 1);
  EXPECT_EQ(angle_at_frame(0, 1, UINT64_MAX), exact(0, 1, UINT64_MAX));
  EXPECT_EQ(angle_at_frame(0, 1'000'000, UINT64_MAX), exact(0, 1'000'000, UINT64_MAX));
  EXPECT_EQ(angle_at_frame(INT64_MAX, INT64_MAX, UINT64_MAX), exact(INT64_MAX, INT64_MAX, UINT64_MAX));
  EXPECT_EQ(angle_at_frame(INT64_MIN, INT64_MIN, UINT64_MAX), exact(INT64_MIN, INT64_MIN, UINT64_MAX));
  std::mt19937_64 rng(9);
  for (int i = 0; i < 100000; ++i) {
    const auto base = static_cast<std::int64_t>(rng());
    const auto rate = static_cast<std::int64_t>(rng()) >> (rng() % 64);
    const std::uint64_t frame = rng() >> (rng() % 64);
    const std::int64_t a = angle_at_frame(base, rate, frame);
    ASSERT_EQ(a, exact(base, rate, frame)) << base << " + " << rate << " * " << frame;
  }
}

TEST(Isqrt, FloorOfTheSquareRoot) {
  for (std::uint64_t v = 0; v < 200000; ++v) {
    const std::uint64_t r = isqrt_u64(v);
    ASSERT_LE(r * r, v);
    ASSERT_GT((r + 1) * (r + 1), v);
  }
  std::mt19937_64 rng(10);
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t v = rng() >> (rng() % 64);
    const std::uint64_t r = isqrt_u64(v);
    ASSERT_LE(static_cast<i128>(r) * r, i128(v)) << v;
    ASSERT_GT(static_cast<i128>(r + 1) * (r + 1), i128(v)) << v;
  }
  EXPECT_EQ(isqrt_u64(UINT64_MAX), 4294967295u);
  EXPECT_EQ(isqrt_u64((std::uint64_t{1} << 62)), std::uint64_t{1} << 31);
  EXPECT_EQ(isqrt_u64((std::uint64_t{1} << 62) - 1), (std::uint64_t{1} << 31) - 1);
  for (std::uint64_t k = 1; k < (std::uint64_t{1} << 32); k = k * 3 + 1) {
    EXPECT_EQ(isqrt_u64(k * k), k);
    EXPECT_EQ(isqrt_u64(k * k - 1), k - 1);
  }
}

template <int FX, int FO, int Steps = 2>
double rsqrt_rel_error(std::uint64_t x) {
  const std::int64_t y = rsqrt_fixed<FX, FO, Steps>(x);
  const long double exact = std::ldexp(1.0L, FO) / std::sqrt(std::ldexp(static_cast<long double>(x), -FX));
  // beyond the result's own rounding to an integer (half an output LSB)
  const long double err = std::fabs(static_cast<long double>(y) - exact) - 0.5L;
  return err > 0 ? static_cast<double>(err / exact) : 0.0;
}

TEST(RsqrtFixed, RelativeErrorOverASweep) {
  double e60 = 0, e30 = 0, e1 = 0;
  std::mt19937_64 rng(11);
  // Q60 unit-length-ish inputs (renormalising interpolated normals), and Q30
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t x60 = (std::uint64_t{1} << 59) + rng() % (std::uint64_t{3} << 60);  // 0.5 .. 3.5
    e60 = std::max(e60, rsqrt_rel_error<60, 30>(x60));
    const std::uint64_t x30 = (rng() >> (rng() % 60)) | 1;  // any magnitude
    if (x30 >= (std::uint64_t{1} << 10)) e30 = std::max(e30, rsqrt_rel_error<30, 30>(x30));
    e1 = std::max(e1, rsqrt_rel_error<60, 30, 1>(x60));
  }
  // every seed cell edge
  for (std::uint64_t m = 64; m <= 256; ++m)
    for (int d = -1; d <= 1; ++d) {
      const std::uint64_t x = (m << 54) + static_cast<std::uint64_t>(d);
      if (x < (std::uint64_t{1} << 62)) e60 = std::max(e60, rsqrt_rel_error<60, 30>(x));
    }
  std::printf("rsqrt_fixed relative error: Q60 in %.3g (2^%.1f), Q30 in %.3g (2^%.1f), one Newton step %.3g\n", e60,
              std::log2(e60), e30, std::log2(e30), e1);
  // measured beyond the output's own rounding: 2^-29.2 (Q60 in), 2^-28.9 (Q30 in,
  // slightly above the 2^-29 the header states), 2.26e-5 with one Newton step
  EXPECT_LT(e60, std::ldexp(1.0, -28));
  EXPECT_LT(e30, std::ldexp(1.0, -28));
  EXPECT_LT(e1, 3e-5);
  EXPECT_EQ((rsqrt_fixed<60, 30>(0)), 0);
  EXPECT_NEAR(static_cast<double>(rsqrt_fixed<60, 30>(std::uint64_t{1} << 60)), two30, 1.0);
  EXPECT_NEAR(static_cast<double>(rsqrt_fixed<60, 30>(std::uint64_t{1} << 62)), two30 / 2, 1.0);
  EXPECT_NEAR(static_cast<double>(rsqrt_fixed<30, 30>(std::uint64_t{4} << 30)), two30 / 2, 1.0);
}

template <int FX, int FO>
double recip_rel_error(std::uint64_t x) {
  const std::int64_t y = reciprocal_fixed<FX, FO>(x);
  const long double exact = std::ldexp(1.0L, FO + FX) / static_cast<long double>(x);
  const long double err = std::fabs(static_cast<long double>(y) - exact) - 0.5L;  // beyond the output rounding
  return err > 0 ? static_cast<double>(err / exact) : 0.0;
}

TEST(ReciprocalFixed, RelativeErrorOverASweep) {
  double e = 0;
  std::mt19937_64 rng(12);
  for (int i = 0; i < 200000; ++i) {
    // Q16 denominators from 1/64 to 2^20 (attenuation 1 / (c0 + c1 d + c2 d^2))
    const std::uint64_t x = (std::uint64_t{1} << 10) + (rng() >> (rng() % 28 + 28));
    if (x > (std::uint64_t{1} << 36)) continue;
    e = std::max(e, recip_rel_error<16, 30>(x));
  }
  for (std::uint64_t m = 128; m <= 256; ++m)
    for (int d = -1; d <= 1; ++d) e = std::max(e, recip_rel_error<16, 30>(((m << 54) >> 30) + static_cast<std::uint64_t>(d)));
  std::printf("reciprocal_fixed<16,30> relative error: %.3g (2^%.1f)\n", e, std::log2(e));
  EXPECT_LT(e, std::ldexp(1.0, -28));  // measured 2^-29.5
  EXPECT_EQ((reciprocal_fixed<16, 30>(65536)), std::int64_t{1} << 30);
  EXPECT_EQ((reciprocal_fixed<16, 30>(0)), INT64_MAX);
  EXPECT_NEAR(static_cast<double>(reciprocal_fixed<16, 30>(3 * 65536)), two30 / 3, 1.0);
}

// The Newton steps of rsqrt_fixed and reciprocal_fixed with plain 64-bit
// products, as the header had them before its products became 32 x 32 -> 64
// ones (mul_u32_wide): the same integers for every seed cell's edges and
// 2,000,000 random mantissas each (a product past 32 bits would differ).
std::int64_t rsqrt_steps_wide(std::uint64_t m, int steps) {
  const auto r = static_cast<std::int64_t>(m >> 30);
  std::int64_t y = detail::rsqrt_seeds.v[static_cast<std::size_t>((m >> 54) - 64)];
  for (int step = 0; step < steps; ++step) {
    const std::int64_t y2 = shift_right_round(y * y, 30);
    const std::int64_t ry2 = shift_right_round(r * y2, 30);
    y = shift_right_round(y * ((std::int64_t{3} << 30) - ry2), 31);
  }
  return y;
}
std::int64_t recip_steps_wide(std::uint64_t m) {
  const auto r = static_cast<std::int64_t>(m >> 31);
  std::int64_t y = detail::recip_seeds.v[static_cast<std::size_t>((m >> 54) - 128)];
  for (int step = 0; step < 2; ++step) {
    const std::int64_t ry = shift_right_round(r * y, 30);
    y = shift_right_round(y * ((std::int64_t{2} << 30) - ry), 30);
  }
  return y;
}

TEST(RsqrtFixed, NarrowProductsGiveTheWideIntegers) {
  // x = m (Q60, mantissa in [2^60, 2^62)) gives y itself: s = 60 - 30 - 30 = 0
  auto check = [](std::uint64_t m) {
    ASSERT_EQ((rsqrt_fixed<60, 30>(m)), rsqrt_steps_wide(m, 2)) << m;
    ASSERT_EQ((rsqrt_fixed<60, 30, 1>(m)), rsqrt_steps_wide(m, 1)) << m;
  };
  for (std::uint64_t c = 64; c < 256; ++c)
    for (std::uint64_t d : {std::uint64_t{0}, std::uint64_t{1}, (std::uint64_t{1} << 54) - 1}) check((c << 54) + d);
  std::mt19937_64 rng(21);
  for (int i = 0; i < 2000000; ++i) check((std::uint64_t{1} << 60) + rng() % (std::uint64_t{3} << 60));
}

TEST(ReciprocalFixed, NarrowProductsGiveTheWideIntegers) {
  // x = m (mantissa in [2^61, 2^62)) with FX = 61, FO = 30 gives y: s = 91 - 61 - 30 = 0
  auto check = [](std::uint64_t m) { ASSERT_EQ((reciprocal_fixed<61, 30>(m)), recip_steps_wide(m)) << m; };
  for (std::uint64_t c = 128; c < 256; ++c)
    for (std::uint64_t d : {std::uint64_t{0}, std::uint64_t{1}, (std::uint64_t{1} << 54) - 1}) check((c << 54) + d);
  std::mt19937_64 rng(22);
  for (int i = 0; i < 2000000; ++i) check((std::uint64_t{1} << 61) + rng() % (std::uint64_t{1} << 61));
}

// span_reciprocal against floor((2^(61+e) + floor(w / 2)) / w) by the
// tests' own 128-bit division, and against the value span_between took
// before it (mul_div_round(2^62, 2^(e-1), w)): every width's edges (powers of
// two and their neighbours, the seed table's cell edges at every scale) and
// 2,000,000 random widths of random bit widths, 1 to 48.
std::uint64_t span_reciprocal_exact(std::uint64_t w) {
  const int e = bit_width_u64(w);
  const i128 n = (static_cast<i128>(1) << (61 + e)) + static_cast<i128>(w >> 1);
  return static_cast<std::uint64_t>(n / static_cast<i128>(w));
}

TEST(SpanReciprocal, TheExactQuotientWithoutADivision) {
  std::uint64_t checked = 0;
  auto check = [&](std::uint64_t w) {
    if (w == 0 || w >= (std::uint64_t{1} << 48)) return;
    ASSERT_EQ(span_reciprocal(w), span_reciprocal_exact(w)) << w;
    ++checked;
  };
  for (int e = 1; e <= 48; ++e) {
    const std::uint64_t lo = std::uint64_t{1} << (e - 1), hi = (std::uint64_t{1} << e) - 1;
    for (std::uint64_t d = 0; d < 3; ++d) { check(lo + d); check(hi - d); check(lo + (lo >> 1) + d - 1); }
    // the seed cells: w's top 8 bits change
    if (e >= 8)
      for (std::uint64_t c = 128; c < 256; ++c)
        for (int d = -1; d <= 1; ++d) check((c << (e - 8)) + static_cast<std::uint64_t>(d));
  }
  std::mt19937_64 rng(48);
  for (int i = 0; i < 2000000; ++i) {
    const int e = 1 + static_cast<int>(rng() % 48);
    check((std::uint64_t{1} << (e - 1)) | (rng() & ((std::uint64_t{1} << (e - 1)) - 1)));
  }
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t w = 1 + rng() % ((std::uint64_t{1} << 48) - 1);
    const int e = bit_width_u64(w);
    ASSERT_EQ(span_reciprocal(w), static_cast<std::uint64_t>(mul_div_round(std::int64_t{1} << 62, std::int64_t{1} << (e - 1),
                                                                           static_cast<std::int64_t>(w))))
        << w;
  }
  std::printf("span_reciprocal: %llu widths exact\n", static_cast<unsigned long long>(checked));
  EXPECT_GT(checked, 2000000u);
}

TEST(Dot, Q30AndQ60) {
  const vec3_q30 x{q30_one, 0, 0}, d{q30_one / 2, q30_one / 2, -q30_one / 2};
  EXPECT_EQ(dot_q30(x, x), q30_one);
  EXPECT_EQ(dot_q30(x, d), q30_one / 2);
  EXPECT_EQ(dot_q60(d, d), 3 * (std::int64_t{1} << 58));
  EXPECT_EQ(dot_q30(vec3_q30{1, 0, 0}, vec3_q30{-(1 << 29), 0, 0}), -1);  // -0.5 LSB -> -1 (away from zero)
}

}  // namespace
