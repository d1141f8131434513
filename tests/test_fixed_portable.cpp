// The portable (no __int128, Cortex-M0+) path of core/wide.hpp, compiled with
// __SIZEOF_INT128__ hidden and SCANSHADE_WIDE_MUL16 set (the 16-bit-piece
// products of a CPU without a long multiply; see tests/CMakeLists.txt) inside
// its own namespace so that it cannot be confused with the native path at
// link time. Tested by test_fixed.cpp (Wide/*.Portable) and below.
#include <gtest/gtest.h>

#include <cstdint>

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

// Edge values of each width and a deterministic sweep (an LCG), against the
// plain products of the host (exact: the operands are 32-bit, or the 64 x 32
// product is taken modulo 2^64 on both sides).
TEST(WidePieces, NarrowProductsMatchThePlainProducts) {
  static_assert(w::wide_mul16, "the 16-bit-piece products are the ones under test");
  const std::uint32_t edges[] = {0u, 1u, 2u, 0xffffu, 0x10000u, 0x10001u, 0x7fffffffu, 0x80000000u, 0xfffeffffu,
                                 0xffff0000u, 0xffffffffu, 240u, 4095u};
  std::uint64_t state = 0x9e3779b97f4a7c15u;
  auto next = [&state] {
    state = state * 6364136223846793005u + 1442695040888963407u;
    return state;
  };
  std::uint32_t values[13 + 2000];
  std::size_t count = 0;
  for (std::uint32_t e : edges) values[count++] = e;
  for (int i = 0; i < 2000; ++i) {
    const std::uint64_t r = next();
    values[count++] = static_cast<std::uint32_t>(r >> (32 + (r & 31)));  // every magnitude
  }
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t j = i; j < count; j += 1 + (j % 37)) {
      const std::uint32_t a = values[i], b = values[j];
      ASSERT_EQ(w::mul_u32_wide(a, b), std::uint64_t{a} * b) << a << " * " << b;
      ASSERT_EQ(w::mul_u32_wide(b, a), std::uint64_t{a} * b) << b << " * " << a;
      const auto sa = static_cast<std::int32_t>(a), sb = static_cast<std::int32_t>(b);
      ASSERT_EQ(w::mul_i32_wide(sa, sb), std::int64_t{sa} * sb) << sa << " * " << sb;
      const auto big = static_cast<std::int64_t>(next());
      const auto want =
          static_cast<std::int64_t>(static_cast<std::uint64_t>(big) * static_cast<std::uint64_t>(std::int64_t{sb}));
      ASSERT_EQ(w::mul_i64_i32(big, sb), want) << big << " * " << sb;
    }
  }
}
}  // namespace
