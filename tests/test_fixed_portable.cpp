// The portable (no __int128, Cortex-M0+) path of core/wide.hpp, compiled with
// __SIZEOF_INT128__ hidden (see tests/CMakeLists.txt) inside its own namespace
// so that it cannot be confused with the native path at link time. Tested by
// test_fixed.cpp (Wide/*.Portable).
#include <cstdint>

#include "wide_reference.hpp"

#if defined(__SIZEOF_INT128__)
#error "this file must be compiled with -U__SIZEOF_INT128__"
#endif

namespace portable {
#include "scanshade/core/wide.hpp"
}  // namespace portable

wide_fns_portable portable_wide() {
  return {[](std::int64_t a, std::int64_t b, int s) { return portable::scanshade::mul_shift_round(a, b, s); },
          [](std::int64_t a, std::int64_t b, std::int64_t c) { return portable::scanshade::mul_div_round(a, b, c); },
          [](std::int64_t a, std::int64_t b, int s) { return portable::scanshade::mul_shift_half_up(a, b, s); }};
}
