// The tests' two-half int128 (int128_reference.hpp), which stands in for
// __int128 in the exact references on a target without one (armhf): against
// the compiler's __int128 where the target has it, and on every target by
// identities that need no wider type (the division identity, shifts as
// products by powers of two, distributivity, known products).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "int128_reference.hpp"

namespace {

using test_ref::int128;

// operands of every width: random halves shifted right by a random amount,
// negated half the time, and the edges
std::vector<int128> operands(std::uint64_t seed, int n) {
  std::vector<int128> v;
  const int128 one = 1;
  const int128 min = one << 127, max = ~min;
  for (const int128 e : {int128(0), int128(1), int128(-1), int128(2), int128(-2), int128(INT64_MAX), int128(INT64_MIN),
                         int128(UINT64_MAX), one << 63, one << 64, (one << 64) - 1, (one << 64) + 1, -(one << 64), min, max,
                         min + 1, max - 1})
    v.push_back(e);
  std::mt19937_64 rng(seed);
  for (int i = 0; i < n; ++i) {
    const int128 r = int128::from_halves(rng(), rng()) >> static_cast<int>(rng() % 128);
    v.push_back((rng() & 1) ? -r : r);
  }
  return v;
}

bool magnitude_less(int128 a, int128 b) {  // |a| < |b|, b not the minimum
  const int128 ma = a.negative() ? -a : a, mb = b.negative() ? -b : b;
  return ma < mb;
}

TEST(Int128Reference, KnownValues) {
  const int128 m = int128(UINT64_MAX) * int128(UINT64_MAX);  // 2^128 - 2^65 + 1
  EXPECT_EQ(m.high(), UINT64_MAX - 1);
  EXPECT_EQ(m.low(), 1u);
  const int128 n = int128(INT64_MIN) * int128(INT64_MIN);  // 2^126
  EXPECT_EQ(n.high(), std::uint64_t{1} << 62);
  EXPECT_EQ(n.low(), 0u);
  const int128 p = int128(-3) * int128(INT64_MAX);  // -3 (2^63 - 1)
  EXPECT_TRUE(p.negative());
  EXPECT_EQ(-p, int128(INT64_MAX) + int128(INT64_MAX) + int128(INT64_MAX));
  EXPECT_EQ(int128(-7) / 2, -3);
  EXPECT_EQ(int128(-7) % 2, -1);
  EXPECT_EQ(int128(7) / -2, -3);
  EXPECT_EQ(int128(7) % -2, 1);
  EXPECT_EQ(int128(-7) >> 1, -4);
  EXPECT_EQ(int128(-1) >> 127, -1);
  EXPECT_EQ(int128(1) << 127 >> 127, -1);
  EXPECT_EQ((int128(5) << 100) / (int128(1) << 100), 5);
  EXPECT_EQ(((int128(5) << 100) + 3) % (int128(1) << 100), 3);
  EXPECT_LT(int128(-1), int128(0));
  EXPECT_LT(int128(1) << 127, int128(INT64_MIN));
  EXPECT_LT(int128(UINT64_MAX), int128(1) << 64);
  EXPECT_EQ(static_cast<std::int64_t>(int128(-5) * int128(3)), -15);
}

TEST(Int128Reference, DivisionIdentity) {
  const std::vector<int128> v = operands(1, 400);
  const int128 min = int128(1) << 127;
  long checked = 0;
  for (const int128 a : v)
    for (const int128 b : v) {
      if (b == 0 || b == min || (a == min && b == -1)) continue;
      const int128 q = a / b, r = a % b;
      ASSERT_EQ(q * b + r, a);
      ASSERT_TRUE(magnitude_less(r, b));
      ASSERT_TRUE(r == 0 || r.negative() == a.negative());
      ++checked;
    }
  std::printf("[ measured ] %ld quotients checked\n", checked);
}

TEST(Int128Reference, ShiftsAreProductsByPowersOfTwo) {
  for (const int128 a : operands(2, 2000))
    for (int s = 0; s < 128; s += 7) {
      const int128 p = int128(1) << s;
      ASSERT_EQ(a << s, a * p) << s;
      const int128 f = a >> s;  // floor(a / 2^s): 0 <= a - f 2^s < 2^s
      const int128 rest = a - (f << s);
      ASSERT_FALSE(rest.negative()) << s;
      if (s < 127) {
        ASSERT_LT(rest, p) << s;
      }
    }
}

TEST(Int128Reference, ProductsDistribute) {
  const std::vector<int128> v = operands(3, 3000);
  for (std::size_t i = 0; i + 2 < v.size(); ++i) {
    const int128 a = v[i], b = v[i + 1], c = v[i + 2];
    ASSERT_EQ(a * (b + c), a * b + a * c);
    ASSERT_EQ(a * b, b * a);
    ASSERT_EQ((a + b) - b, a);
  }
}

#if SCANSHADE_TEST_NATIVE_INT128
__extension__ typedef __int128 native;
__extension__ typedef unsigned __int128 unative;
native to_native(int128 a) { return static_cast<native>((static_cast<unative>(a.high()) << 64) | a.low()); }

TEST(Int128Reference, MatchesTheCompilersInt128) {
  const std::vector<int128> v = operands(4, 600);
  const native min = to_native(int128(1) << 127);
  for (const int128 a : v)
    for (const int128 b : v) {
      const native na = to_native(a), nb = to_native(b);
      const auto wrap = [](native x, native y, int op) {  // modulo 2^128, as the class computes
        const auto ux = static_cast<unative>(x), uy = static_cast<unative>(y);
        return static_cast<native>(op == 0 ? ux + uy : op == 1 ? ux - uy : ux * uy);
      };
      ASSERT_EQ(to_native(a + b), wrap(na, nb, 0));
      ASSERT_EQ(to_native(a - b), wrap(na, nb, 1));
      ASSERT_EQ(to_native(a * b), wrap(na, nb, 2));
      ASSERT_EQ(a < b, na < nb);
      ASSERT_EQ(a == b, na == nb);
      if (nb != 0 && !(na == min && nb == -1)) {
        ASSERT_EQ(to_native(a / b), na / nb);
        ASSERT_EQ(to_native(a % b), na % nb);
      }
    }
  for (const int128 a : v)
    for (int s = 0; s < 128; ++s) {
      ASSERT_EQ(to_native(a >> s), to_native(a) >> s) << s;
      ASSERT_EQ(to_native(a << s), static_cast<native>(static_cast<unative>(to_native(a)) << s)) << s;
    }
}
#endif

}  // namespace
