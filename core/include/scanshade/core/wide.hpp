// 64 x 64 -> 128-bit products for set-up and per-span work (never per pixel).
// Hosts with __int128 use it; others (Cortex-M0+) use a portable schoolbook
// product. Results are rounded to nearest and saturated to int64. The file
// includes nothing of the core (tests compile it a second time inside a
// namespace, without __int128), so it keeps its own rounding lines.
#pragma once

#include <cstdint>

namespace scanshade {

// ---- Products on a CPU that multiplies only 32 x 32 -> 32 -------------------
// ARMv6-M (Cortex-M0, M0+) has MULS and no long multiply: every product of
// two 64-bit values is a call of libgcc's __aeabi_lmul (about 41 instructions
// a call in Unicorn on the bench sphere, most of them on the 16-bit pieces of
// the 32 x 32 -> 64 product it needs). The products below say how wide their
// operands are, so that such a CPU does only the pieces it needs (the 32 x 32
// ones inline in the span loops, and one function of their own,
// mul_i32_wide_call, in the vertex stage and set-up; the 64 x 32 one a
// function of its own: inlined into the
// Cortex-M0+ row loop it spilled more than it saved, and it took 716 bytes
// more of the Gouraud bench sphere's ELF); elsewhere they are the plain
// products. The results are the same integers (exact products, or the same
// value modulo 2^64 where a caller's bounds keep the result inside int64): no
// pixel changes. SCANSHADE_WIDE_MUL16 selects the piecewise forms on any CPU
// (the host tests of the portable path, test_fixed_portable.cpp).
#if defined(__ARM_ARCH_6M__) || defined(SCANSHADE_WIDE_MUL16)
#define SCANSHADE_WIDE_INLINE [[gnu::always_inline]] inline
#define SCANSHADE_WIDE_CALL [[gnu::noinline]] inline
inline constexpr bool wide_mul16 = true;
#else
#define SCANSHADE_WIDE_INLINE inline
#define SCANSHADE_WIDE_CALL inline
inline constexpr bool wide_mul16 = false;
#endif

// A CPU without a 64-bit divide instruction (32-bit Arm: the Cortex-M0+ and
// M4, ARMv7-A) makes each 64-bit division a __aeabi_ldivmod / uldivmod call;
// div_by and isqrt_digits_u64 below avoid them there. SCANSHADE_WIDE_MUL16
// selects them on any CPU (the host tests).
#if defined(__ARM_ARCH_6M__) || defined(SCANSHADE_WIDE_MUL16) || (defined(__arm__) && !defined(__aarch64__))
inline constexpr bool wide_div_call = true;
#else
inline constexpr bool wide_div_call = false;
#endif


// a b, 32 x 32 -> 64 bits, exact: four 16 x 16 -> 32 products (each below 2^32).
SCANSHADE_WIDE_INLINE constexpr std::uint64_t mul_u32_wide(std::uint32_t a, std::uint32_t b) {
  if constexpr (!wide_mul16) {
    return std::uint64_t{a} * b;
  } else {
    const std::uint32_t al = a & 0xffffu, ah = a >> 16, bl = b & 0xffffu, bh = b >> 16;
    if (bh == 0) {  // b < 2^16 (a row, a column): two pieces
      const std::uint32_t ll = al * bl, hl = ah * bl;
      const std::uint32_t lo = ll + (hl << 16);
      return (std::uint64_t{(hl >> 16) + (lo < ll ? 1u : 0u)} << 32) | lo;
    }
    const std::uint32_t ll = al * bl, lh = al * bh, hl = ah * bl, hh = ah * bh;
    const std::uint32_t mid = lh + hl;                      // below 2^33: the carry is bit 48 of the product
    const std::uint32_t mid_carry = mid < lh ? 0x10000u : 0u;
    const std::uint32_t lo = ll + (mid << 16);
    const std::uint32_t hi = hh + (mid >> 16) + mid_carry + (lo < ll ? 1u : 0u);
    return (std::uint64_t{hi} << 32) | lo;
  }
}

// a^2, 32 -> 64 bits, exact: with a = 2^16 ah + al, a^2 = 2^32 ah^2 + 2^17
// ah al + al^2, three 16 x 16 products where wide_mul16 (mul_u32_wide takes four).
SCANSHADE_WIDE_INLINE constexpr std::uint64_t square_u32_wide(std::uint32_t a) {
  if constexpr (!wide_mul16) {
    return std::uint64_t{a} * a;
  } else {
    const std::uint32_t al = a & 0xffffu, ah = a >> 16;
    const std::uint32_t ll = al * al, m = ah * al, hh = ah * ah;
    const std::uint32_t lo = ll + (m << 17);
    return (std::uint64_t{hh + (m >> 15) + (lo < ll ? 1u : 0u)} << 32) | lo;
  }
}

// x^2 + y^2 + z^2 for int32 components, modulo 2^64 (below 3 2^62: exact
// in uint64): each square square_u32_wide's three pieces where wide_mul16 (a
// vector's length in fast Phong's set-up; there the plain products of the
// caller's int64 values are __aeabi_lmul calls).
SCANSHADE_WIDE_INLINE constexpr std::uint64_t sum_squares_i32(std::int32_t x, std::int32_t y, std::int32_t z) {
  // (|v| as uint32: 2^31 for INT32_MIN)
  auto mag = [](std::int32_t v) { return v < 0 ? 0u - static_cast<std::uint32_t>(v) : static_cast<std::uint32_t>(v); };
  return square_u32_wide(mag(x)) + square_u32_wide(mag(y)) + square_u32_wide(mag(z));
}

// ((l^2 >> 30) + 1) l >> 30, plus 1: l^3 in Q30 for l in Q30, rounded up,
// for l < 2^31 (l^2 >> 30, plus 1, is then below 2^32, and its product with l
// below 2^63): two 32 x 32 products (where wide_mul16 in pieces).
SCANSHADE_WIDE_INLINE constexpr std::int64_t cube_q30_up(std::uint32_t l) {
  const auto sq = static_cast<std::uint32_t>((square_u32_wide(l) >> 30) + 1);
  return static_cast<std::int64_t>(mul_u32_wide(sq, l) >> 30) + 1;
}

// a b, signed 32 x 32 -> 64 bits, exact. With a = 2^16 ah + al (ah = a >> 16
// signed, al = a & 0xffff), a b = 2^32 ah bh + 2^16 (ah bl + al bh) + al bl:
// ah bh within 2^30, the cross terms each inside int32 (|ah| <= 2^15, bl <
// 2^16), al bl below 2^32. Four multiplies and no carry tests.
SCANSHADE_WIDE_INLINE constexpr std::int64_t mul_i32_wide(std::int32_t a, std::int32_t b) {
  if constexpr (!wide_mul16) {
    return std::int64_t{a} * b;
  } else {
    const std::int32_t ah = a >> 16, bh = b >> 16;  // arithmetic shifts (C++20)
    const std::int32_t al = a & 0xffff, bl = b & 0xffff;
    const std::int32_t x = ah * bl, y = al * bh;
    const std::uint32_t ll = static_cast<std::uint32_t>(al) * static_cast<std::uint32_t>(bl);
    // in 32-bit words (64-bit shifts are library calls at -Os on ARMv6-M):
    // mid = x + y = 2^32 mh + ml, then 2^16 mid + ll + 2^32 ah bh
    const std::uint32_t ml = static_cast<std::uint32_t>(x) + static_cast<std::uint32_t>(y);
    const std::uint32_t mh = static_cast<std::uint32_t>((x >> 31) + (y >> 31)) + (ml < static_cast<std::uint32_t>(x) ? 1u : 0u);
    const std::uint32_t lo = ll + (ml << 16);
    const std::uint32_t hi = static_cast<std::uint32_t>(ah * bh) + (ml >> 16) + (mh << 16) + (lo < ll ? 1u : 0u);
    return static_cast<std::int64_t>((std::uint64_t{hi} << 32) | lo);
  }
}

// The same product as one function of its own where wide_mul16 (a call
// instead of the pieces inline): for the vertex stage and set-up, run per
// vertex, edge or polygon, where the pieces inlined at each product cost
// more code (1.2 KiB of the Cortex-M0+ flat core) than the call costs time.
SCANSHADE_WIDE_CALL constexpr std::int64_t mul_i32_wide_call(std::int32_t a, std::int32_t b) { return mul_i32_wide(a, b); }

// a b - c d, exact, for 32-bit operands (|a b - c d| < 2^63). Where
// wide_mul16 and every operand is below 2^15 in magnitude (a triangle's
// edges across a small panel's image: 240 px is 3840 in 1/16 px), each
// product is at most 2^30 and their difference below 2^31: the same integer
// in 32-bit words, without the two calls.
constexpr std::int64_t cross_i32(std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t d) {
  if constexpr (wide_mul16) {
    constexpr std::uint32_t half = 1u << 15;  // |v| < 2^15 exactly when v + 2^15 < 2^16 as unsigned
    const std::uint32_t any = (static_cast<std::uint32_t>(a) + half) | (static_cast<std::uint32_t>(b) + half) |
                              (static_cast<std::uint32_t>(c) + half) | (static_cast<std::uint32_t>(d) + half);
    if (any < (half << 1)) return a * b - c * d;
  }
  return mul_i32_wide_call(a, b) - mul_i32_wide_call(c, d);
}

// The unsigned 32 x 32 -> 64 product as one function of its own where
// wide_mul16, for a routine that makes several (span_reciprocal: its eight
// inlined took 0.5 KiB of a Cortex-M0+ core).
SCANSHADE_WIDE_CALL constexpr std::uint64_t mul_u32_wide_call(std::uint32_t a, std::uint32_t b) { return mul_u32_wide(a, b); }

// A CPU without a 32-bit divide instruction (ARMv6-M: each division an
// __aeabi_uidiv call, about 100 instructions in Unicorn). SCANSHADE_WIDE_MUL16
// selects the same path on any CPU (the host tests).
#if defined(__ARM_ARCH_6M__) || defined(SCANSHADE_WIDE_MUL16)
inline constexpr bool div32_call = true;
#else
inline constexpr bool div32_call = false;
#endif

// (n1 2^32 + n0) / d for d with bit 31 set and n1 < d (the quotient fits 32
// bits), where a 64-bit division is a library call of several hundred
// instructions (a Cortex-M0+, M4, ARMv7-A).
//
// Where a 32-bit division is a call too (div32_call), by d's reciprocal
// v = floor((2^64 - 1) / d) - 2^32, Moller and Granlund's ("Improved division
// by invariant integers", 2011): v, from a 32-byte seed table and three
// Newton steps, made exact by its remainder (reciprocal_word), then per
// quotient word one 32 x 32 -> 64 product, one 32-bit multiply back and at
// most two corrections (their algorithm 4). On a Cortex-M0+ in Unicorn a
// step takes about 50 instructions (Knuth's digits, which it replaced there,
// about 90 after an __aeabi_uidiv for v = floor((2^31 - 1) / d1)), and
// div_u64_u32 about 256 with the reciprocal and the normalising shift.
//
// Elsewhere two steps of Knuth's algorithm D in 16-bit digits, each digit
// floor(top / d1) (a division instruction) for d's top half d1, corrected at
// most twice. (The estimate is at most 2^16 + 1, so its product with d's low
// half stays below 2^32.)
struct quotient_u32 {
  std::uint32_t q, r;
};
namespace detail {
inline constexpr std::uint8_t reciprocal_seed[32] = {  // round(2^14 / (j + 1/2)) - 256 for j = d >> 26 = 32..63
    248, 233, 219, 206, 193, 181, 170, 159, 149, 139, 130, 121, 112, 104, 96, 89,
    82,  75,  68,  62,  56,  50,  45,  39,  34,  29,  24,  19,  15,  10,  6,  2};
}  // namespace detail
// floor(a b / 2^32), exact: four 16 x 16 products whose partial sums stay
// below 2^32 ((2^16 - 1)^2 + 2 (2^16 - 1) < 2^32), no carry tests.
SCANSHADE_WIDE_CALL constexpr std::uint32_t mul_high_u32(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t al = a & 0xffffu, ah = a >> 16, bl = b & 0xffffu, bh = b >> 16;
  const std::uint32_t t = ah * bl + ((al * bl) >> 16);
  const std::uint32_t u = al * bh + (t & 0xffffu);
  return ah * bh + (t >> 16) + (u >> 16);
}
// For d with bit 31 set, v = floor((2^64 - 1) / d) - 2^32 from a seed of
// 2^40 / d (the table on d's top five bits after the leading one, within
// 2^-6) and three Newton steps y + y e, e = 1 - d y: the first two in 32-bit
// words on d's top 16 and 21 bits (their scaled e at most 2^18 and below 2^25
// in magnitude, so each taken modulo 2^32 is exact); the third on all of d,
// its e = 2^48 - ceil(y d / 2) modulo 2^32 (the paper's trick: y within 2 to
// 4 below 2^49 / d keeps y d / 2 within 2^32 below 2^48; the 21 bits rounded
// up and every step flooring keep it below). Checked for every d in
// [2^31, 2^32) on the host: each e in those bounds, the third y in its
// window, v exact or one short; the exact remainder says which, and is
// returned: r = 2^64 - (2^32 + v) d, in [1, d] (r - 1 is (2^64 - 1) mod d).
struct word_reciprocal {
  std::uint32_t v, r;  // v = floor((2^64 - 1) / d) - 2^32; r = 2^64 - (2^32 + v) d, in [1, d]
};
SCANSHADE_WIDE_INLINE constexpr word_reciprocal reciprocal_word(std::uint32_t d) {
  const std::uint32_t y0 = 256u + detail::reciprocal_seed[(d >> 26) - 32u];  // 2^40 / d
  const auto e0 = static_cast<std::int32_t>((1u << 24) - (d >> 16) * y0);   // 2^24 - d16 y0
  const std::uint32_t y1 = (y0 << 8) + static_cast<std::uint32_t>((static_cast<std::int32_t>(y0) * e0) >> 16);  // 2^48/d
  const std::uint32_t d21 = (d >> 11) + 1u;
  const auto e1 = static_cast<std::int32_t>(0u - d21 * y1);  // 2^37 - d21 y1
  // 2^49 / d
  const std::uint32_t y2 = 2u * y1 + static_cast<std::uint32_t>((static_cast<std::int32_t>(y1) * (e1 >> 12)) >> 24);
  const std::uint32_t e2 = 0u - y2 * (d >> 1) - ((d & 1u) != 0 ? (y2 + 1u) >> 1 : 0u);  // 2^48 - ceil(y2 d / 2)
  std::uint32_t v = (y2 << 15) + (mul_high_u32(y2, e2) >> 1);  // 2^15 y2 + floor(y2 e2 / 2^33), less 2^32
  // 2^64 - 1 - (2^32 + v) d = ~(2^32 (d + p1) + p0) for v d = 2^32 p1 + p0: below 2 d, its high word 0 or 1
  const std::uint32_t high = ~(d + mul_high_u32(v, d));
  std::uint32_t r = ~(v * d);
  if (high != 0 || r >= d) {
    ++v;
    r -= d;
  }
  return {v, r + 1u};
}

// div_2by1_u32's v for d: reciprocal_word's where div32_call (one function: three callers), else unused
SCANSHADE_WIDE_CALL constexpr std::uint32_t digit_reciprocal(std::uint32_t d) { return div32_call ? reciprocal_word(d).v : 0u; }
// the s that normalises d > 0 (d 2^s has bit 31 set): where div32_call by
// halving (__builtin_clz is a __clzsi2 call there)
constexpr int normalise_shift(std::uint32_t d) {
  if constexpr (div32_call) {
    int s = 0;
    if ((d >> 16) == 0) { d <<= 16; s = 16; }
    if ((d >> 24) == 0) { d <<= 8; s += 8; }
    if ((d >> 28) == 0) { d <<= 4; s += 4; }
    if ((d >> 30) == 0) { d <<= 2; s += 2; }
    if ((d >> 31) == 0) s += 1;
    return s;
  } else {
    return __builtin_clz(d);
  }
}
// the bits of v (0 for 0), by normalise_shift: math.hpp's bit_width_u64
// where div32_call (there __builtin_clzll is a __clzdi2 call, and its
// __clzsi2: 0.1 KiB of a Cortex-M0+ ELF)
constexpr int bit_width_u64_words(std::uint64_t v) {
  const auto hi = static_cast<std::uint32_t>(v >> 32), lo = static_cast<std::uint32_t>(v);
  if (hi != 0) return 64 - normalise_shift(hi);
  return lo == 0 ? 0 : 32 - normalise_shift(lo);
}
// (v: digit_reciprocal(d))
constexpr quotient_u32 div_2by1_u32(std::uint32_t n1, std::uint32_t n0, std::uint32_t d, std::uint32_t v) {
  if constexpr (div32_call) {
    // Moller and Granlund's division by v (their algorithm 4): the estimate
    // from v n1 + (n1, n0), one multiply back, at most two corrections
    const std::uint64_t p = mul_u32_wide(v, n1);
    const auto pl = static_cast<std::uint32_t>(p);
    const std::uint32_t q0 = pl + n0;
    std::uint32_t q1 = static_cast<std::uint32_t>(p >> 32) + n1 + (q0 < pl ? 1u : 0u) + 1u;
    std::uint32_t r = n0 - q1 * d;
    if (r > q0) {
      --q1;
      r += d;
    }
    if (r >= d) {  // (rare)
      ++q1;
      r -= d;
    }
    return {q1, r};
  } else {
    const std::uint32_t d1 = d >> 16, d0 = d & 0xffffu;
    (void)v;
    auto digit = [=](std::uint32_t top, std::uint32_t next, std::uint32_t& q) {
      q = top / d1;
      std::uint32_t r = top - q * d1;
      const std::uint32_t m = q * d0;
      r = (r << 16) | next;
      if (r < m) {
        --q;
        r += d;
        if (r >= d && r < m) {  // (no carry out of r + d, and still short)
          --q;
          r += d;
        }
      }
      return r - m;
    };
    std::uint32_t q1 = 0, q0 = 0;
    const std::uint32_t r1 = digit(n1, n0 >> 16, q1);
    const std::uint32_t r0 = digit(r1, n0 & 0xffffu, q0);
    return {(q1 << 16) | q0, r0};
  }
}
constexpr quotient_u32 div_2by1_u32(std::uint32_t n1, std::uint32_t n0, std::uint32_t d) {
  return div_2by1_u32(n1, n0, d, digit_reciprocal(d));
}

// n / d for a 64-bit n and 0 < d < 2^32: quotient and remainder by
// div_2by1_u32 on d normalised (d 2^s has bit 31 set; n 2^s is three words,
// the top one below 2^s <= d 2^s), two digit steps and one 32-bit division
// where that is a call: the 64-bit division's integers, without its library
// call (__aeabi_uldivmod, about 580 instructions in Unicorn on a Cortex-M0+).
struct quotient_u64 {
  std::uint64_t q;
  std::uint32_t r;
};
constexpr quotient_u64 div_u64_u32(std::uint64_t n, std::uint32_t d) {
  const int s = normalise_shift(d);
  const std::uint32_t dn = d << s;
  const auto hi = static_cast<std::uint32_t>(n >> 32), lo = static_cast<std::uint32_t>(n);
  // n 2^s = n2 2^64 + n1 2^32 + n0 (the shifts by 32 - s in two steps: none by 32)
  const std::uint32_t n2 = (hi >> 1) >> (31 - s), n1 = (hi << s) | ((lo >> 1) >> (31 - s)), n0 = lo << s;
  const std::uint32_t v = digit_reciprocal(dn);
  const quotient_u32 a = div_2by1_u32(n2, n1, dn, v);
  const quotient_u32 b = div_2by1_u32(a.r, n0, dn, v);
  return {(std::uint64_t{a.q} << 32) | b.q, b.r >> s};
}
// n / d for 64-bit n and d >= 2^32 (the quotient below 2^32; no caller's
// common case: a plane of a triangle with twice its area above 2^32 / 256
// px^2, the 1/w of a vertex 256 units away): 32 steps of restoring division,
// each a shift of the remainder in 64 bits, a comparison and a subtraction.
// Before step i the remainder is n's top 32 + i bits less a multiple of d,
// below 2^63, so its shift carries nothing out. The 64-bit division's
// integers in a few words of code, the common cases' divisions being
// div_u64_u32's.
struct quotient_wide {
  std::uint64_t q, r;
};
constexpr quotient_wide div_u64_wide(std::uint64_t n, std::uint64_t d) {
  std::uint64_t r = n >> 32;  // below d: the quotient fits 32 bits
  auto low = static_cast<std::uint32_t>(n);
  std::uint32_t q = 0;
  for (int i = 0; i < 32; ++i) {
    r = (r << 1) | (low >> 31);
    low <<= 1;
    q <<= 1;
    if (r >= d) {
      r -= d;
      q |= 1u;
    }
  }
  return {q, r};
}
// n / d and n mod d for 64-bit n and d > 0 (div_u64_by, mod_u64_by): where
// no division is an instruction (div32_call: ARMv6-M), div_u64_u32 or
// div_u64_wide, so that no library division is linked; elsewhere the
// division (a CPU with a 32-bit divide instruction, a Cortex-M4 or ARMv7-A,
// runs libgcc's 64-bit routine on it faster: the Cortex-M4 quad sphere took
// 7% more instructions through the digit steps).
constexpr std::uint64_t div_u64_by(std::uint64_t n, std::uint64_t d) {
  if constexpr (div32_call) {
    if ((d >> 32) == 0) return div_u64_u32(n, static_cast<std::uint32_t>(d)).q;
    return div_u64_wide(n, d).q;
  }
  return n / d;
}
constexpr std::uint64_t mod_u64_by(std::uint64_t n, std::uint64_t d) {
  if constexpr (div32_call) {
    if ((d >> 32) == 0) return div_u64_u32(n, static_cast<std::uint32_t>(d)).r;
    return div_u64_wide(n, d).r;
  }
  return n % d;
}

// a b for 64-bit operands whose values fit 32 bits (a caller's bounds): the
// 32 x 32 product (mul_i32_wide_call) where wide_mul16, else the plain one
// (a 64-bit host multiplies the 64-bit values as they are: narrowing them
// first only adds sign extensions).
SCANSHADE_WIDE_INLINE constexpr std::int64_t mul_narrow(std::int64_t a, std::int64_t b) {
  if constexpr (wide_mul16) return mul_i32_wide_call(static_cast<std::int32_t>(a), static_cast<std::int32_t>(b));
  else return a * b;
}

// a x for a 64-bit a and a 32-bit x, for callers whose bounds keep the
// product inside int64 (as a plain product needs): with a = 2^32 ah + al (al
// unsigned), a x = al x + 2^32 (ah x) modulo 2^64, and al x = al ux - 2^32 al [x < 0].
SCANSHADE_WIDE_CALL constexpr std::int64_t mul_i64_i32(std::int64_t a, std::int32_t x) {
  if constexpr (!wide_mul16) {
    return a * x;
  } else {
    const auto ua = static_cast<std::uint64_t>(a);
    const auto al = static_cast<std::uint32_t>(ua), ah = static_cast<std::uint32_t>(ua >> 32);
    const auto ux = static_cast<std::uint32_t>(x);
    const std::uint32_t high = ah * ux - (x < 0 ? al : 0u);  // modulo 2^32, as the result's upper half needs
    return static_cast<std::int64_t>(mul_u32_wide(al, ux) + (std::uint64_t{high} << 32));
  }
}

// a x - b y for 64-bit a, b and 32-bit x, y (a plane's gradient numerator:
// attribute differences times coordinate differences), modulo 2^64 as the
// plain products (the callers' bounds keep it inside int64). Where
// wide_mul16, a and b fit int32 and |x|, |y| < 2^14 (an intensity or depth
// difference across a triangle of a small panel's image: 240 px is 3840 in
// 1/16 px), in 32-bit words without the two mul_i64_i32 calls: with a =
// 2^16 ah + al (ah = a >> 16, |ah| < 2^15; 0 <= al < 2^16), a x - b y =
// 2^16 (ah x - bh y) + (al x - bl y), each product below 2^30 in magnitude
// and each difference inside int32.
SCANSHADE_WIDE_CALL constexpr std::int64_t cross_i64_i32(std::int64_t a, std::int32_t x, std::int64_t b, std::int32_t y) {
  if constexpr (wide_mul16) {
    constexpr std::uint32_t half = 1u << 14;  // |v| < 2^14 exactly when v + 2^14 < 2^15 as unsigned
    const bool small = ((static_cast<std::uint32_t>(x) + half) | (static_cast<std::uint32_t>(y) + half)) < (half << 1);
    if (small && a == static_cast<std::int32_t>(a) && b == static_cast<std::int32_t>(b)) {
      const auto a32 = static_cast<std::int32_t>(a), b32 = static_cast<std::int32_t>(b);
      const std::int32_t hi = (a32 >> 16) * x - (b32 >> 16) * y;          // arithmetic shifts (C++20)
      const std::int32_t lo = (a32 & 0xffff) * x - (b32 & 0xffff) * y;
      // 2^16 hi + lo in 32-bit words (64-bit shifts are library calls at -Os on ARMv6-M)
      const std::uint32_t hl = static_cast<std::uint32_t>(hi) << 16;
      const std::uint32_t rl = hl + static_cast<std::uint32_t>(lo);
      const std::uint32_t rh = static_cast<std::uint32_t>(hi >> 16) + static_cast<std::uint32_t>(lo >> 31) + (rl < hl ? 1u : 0u);
      return static_cast<std::int64_t>((std::uint64_t{rh} << 32) | rl);
    }
  }
  return mul_i64_i32(a, x) - mul_i64_i32(b, y);
}

// a x for a 64-bit a and 0 <= x < 2^16 (a pixel column: images are at
// most 4096 wide), modulo 2^64 as a plain product (callers whose bounds keep
// it inside int64): where wide_mul16 three 32-bit multiplies inline, a = 2^32
// ah + 2^16 am + al, a x = al x + 2^16 (am x) + 2^32 (ah x) (mul_i64_i32's
// call takes about 70 instructions on a Cortex-M0+)
SCANSHADE_WIDE_INLINE constexpr std::int64_t mul_i64_u16(std::int64_t a, std::uint32_t x) {
  if constexpr (!wide_mul16) {
    return a * static_cast<std::int64_t>(x);
  } else {
    const auto ua = static_cast<std::uint64_t>(a);
    const auto lo = static_cast<std::uint32_t>(ua), hi = static_cast<std::uint32_t>(ua >> 32);
    const std::uint32_t p0 = (lo & 0xffffu) * x, p1 = (lo >> 16) * x;  // each below 2^32
    // in 32-bit words (64-bit shifts are library calls at -Os on ARMv6-M)
    const std::uint32_t rl = p0 + (p1 << 16);
    const std::uint32_t rh = hi * x + (p1 >> 16) + (rl < p0 ? 1u : 0u);
    return static_cast<std::int64_t>((std::uint64_t{rh} << 32) | rl);
  }
}

// s v for a sign s of +1 or -1 (negative: s < 0), without a multiply (on
// ARMv6-M a 64-bit product by a sign is an __aeabi_lmul call)
constexpr std::int64_t times_sign(std::int64_t v, std::int64_t s) {
  const std::int64_t m = s < 0 ? -1 : 0;
  return (v ^ m) - m;
}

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
  const auto a0 = static_cast<std::uint32_t>(a), a1 = static_cast<std::uint32_t>(a >> 32);
  const auto b0 = static_cast<std::uint32_t>(b), b1 = static_cast<std::uint32_t>(b >> 32);
  // (an operand below 2^32, as a span's fraction is, skips two of the four
  // pieces; a high word below 2^16 is each product's second factor, where
  // mul_u32_wide takes two 16-bit pieces instead of four)
  const std::uint64_t p00 = mul_u32_wide(a0, b0), p01 = b1 != 0 ? mul_u32_wide(a0, b1) : 0u,
                      p10 = a1 != 0 ? mul_u32_wide(b0, a1) : 0u, p11 = a1 != 0 && b1 != 0 ? mul_u32_wide(a1, b1) : 0u;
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

namespace detail {
// bits [r, r + 32) of the 64-bit value b:a, 0 <= r < 32 (the second shift
// in two steps: no shift by 32 when r = 0)
SCANSHADE_WIDE_INLINE constexpr std::uint32_t join_words(std::uint32_t a, std::uint32_t b, int r) {
  return (a >> r) | ((b << (31 - r)) << 1);
}
}  // namespace detail

// The product's magnitude as four 32-bit words, shifted right by s - 1 (a
// word at a time, then within words), one added and one more bit shifted
// out: round(p / 2^s) = (floor(p / 2^(s-1)) + 1) >> 1 for p >= 0. Every
// shift by a variable count is of a 32-bit word (a 64-bit one is a library
// call on 32-bit Arm, __aeabi_llsr / llsl).
constexpr std::int64_t mul_shift_round(std::int64_t a, std::int64_t b, int s) {
  const bool neg = (a < 0) != (b < 0);
  const std::uint64_t ma = detail::magnitude(a), mb = detail::magnitude(b);
  // (mul_u64's product, the one mul_div_round takes: one copy of the pieces)
  const detail::u128 p = detail::mul_u64(ma, mb);  // magnitudes below 2^63: below 2^126
  std::uint32_t w0 = static_cast<std::uint32_t>(p.lo), w1 = static_cast<std::uint32_t>(p.lo >> 32);
  std::uint32_t w2 = static_cast<std::uint32_t>(p.hi), w3 = static_cast<std::uint32_t>(p.hi >> 32);
  const int u = s > 0 ? s - 1 : 0;  // 0..126
  if ((u & 64) != 0) { w0 = w2; w1 = w3; w2 = 0; w3 = 0; }
  if ((u & 32) != 0) { w0 = w1; w1 = w2; w2 = w3; w3 = 0; }
  const int r = u & 31;
  w0 = detail::join_words(w0, w1, r);
  w1 = detail::join_words(w1, w2, r);
  w2 = detail::join_words(w2, w3, r);
  w3 >>= r;
  if (s > 0) {  // + 1 (below 2^127 before: no carry out), then one more bit
    w0 += 1u;
    const std::uint32_t c0 = w0 == 0 ? 1u : 0u;
    w1 += c0;
    const std::uint32_t c1 = c0 != 0 && w1 == 0 ? 1u : 0u;
    w2 += c1;
    w3 += c1 != 0 && w2 == 0 ? 1u : 0u;
    w0 = (w0 >> 1) | (w1 << 31);
    w1 = (w1 >> 1) | (w2 << 31);
    w2 = (w2 >> 1) | (w3 << 31);
    w3 >>= 1;
  }
  if ((w1 >> 31) != 0 || w2 != 0 || w3 != 0) return neg ? -INT64_MAX : INT64_MAX;
  const auto m = static_cast<std::int64_t>((std::uint64_t{w1} << 32) | w0);
  return neg ? -m : m;
}

// A product below 2^63 (every set-up call but span_between's reciprocal) is
// divided in 64 bits, the same quotient as the 128-bit long division (its
// sum with c / 2 < 2^63 cannot carry): one __aeabi_uldivmod instead of 128
// restoring steps, each a 64-bit shift call on ARMv6-M (about 4,000
// instructions a call in Unicorn; fast Phong's set-up makes three a triangle).
constexpr std::int64_t mul_div_round(std::int64_t a, std::int64_t b, std::int64_t c) {
  const bool neg = (a < 0) != (b < 0);
  detail::u128 p = detail::mul_u64(detail::magnitude(a), detail::magnitude(b));
  const auto half = static_cast<std::uint64_t>(c / 2);
  if (p.hi == 0 && (p.lo >> 63) == 0) {
    const std::uint64_t q = div_u64_by(p.lo + half, static_cast<std::uint64_t>(c));
    return neg && q != 0 ? -static_cast<std::int64_t>(q) : static_cast<std::int64_t>(q);
  }
  p = detail::div_u64(detail::add_u64(p, half), static_cast<std::uint64_t>(c));
  return detail::signed_saturate(p, neg && (p.hi | p.lo) != 0);
}
SCANSHADE_WIDE_INLINE constexpr std::int64_t mul_shift_half_up(std::int64_t a, std::int64_t b, int s) {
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

#if !defined(__SIZEOF_INT128__)
namespace detail {
// x y for x < 2^32 and y < 2^64, below 2^96: bits 0..63 in lo, 64..95 in hi,
// from two 32 x 32 -> 64 pieces (the narrow roads below)
struct u96 {
  std::uint64_t lo;
  std::uint32_t hi;
};
SCANSHADE_WIDE_INLINE constexpr u96 mul_u32_u64(std::uint32_t x, std::uint64_t y) {
  const std::uint64_t p0 = mul_u32_wide(x, static_cast<std::uint32_t>(y));
  const std::uint64_t p1 = mul_u32_wide(x, static_cast<std::uint32_t>(y >> 32));
  const std::uint64_t t = (p0 >> 32) + (p1 & 0xffffffffu);  // below 2^33
  return {(t << 32) | (p0 & 0xffffffffu), static_cast<std::uint32_t>((p1 >> 32) + (t >> 32))};
}
}  // namespace detail
#endif

// mul_shift_round at a constant shift S (2..64). NarrowB, for a caller whose
// b is mostly below 2^32 in magnitude (a span's fraction, Q30), where there
// are no 128-bit integers: the product of such a b with a, below 2^95, in a
// 64-bit word lo and a 32-bit word hi from two 32 x 32 -> 64 pieces, shifted
// by the constant in those words, rounded and saturated as mul_shift_round:
// the same integer, without mul_u64's four pieces and four words.
template <int S, bool NarrowB = false>
SCANSHADE_WIDE_CALL constexpr std::int64_t mul_shift_round(std::int64_t a, std::int64_t b) {
  static_assert(S >= 2 && S <= 64);
#if !defined(__SIZEOF_INT128__)
  if constexpr (NarrowB) {
    const std::uint64_t mb = detail::magnitude(b);
    if ((mb >> 32) == 0) {
      const bool neg = (a < 0) != (b < 0);
      const auto [lo, hi] = detail::mul_u32_u64(static_cast<std::uint32_t>(mb), detail::magnitude(a));
      // q = floor(P / 2^(S-1)) in qhi:qlo, then (q + 1) >> 1, saturated beyond int64
      constexpr int u = S - 1;  // 1..63
      std::uint64_t qlo = (std::uint64_t{hi} << (64 - u)) | (lo >> u);
      std::uint32_t qhi = 0;
      if constexpr (u < 32) qhi = hi >> u;
      qlo += 1u;
      if (qlo == 0) ++qhi;
      const std::uint64_t m = (qlo >> 1) | (std::uint64_t{qhi & 1u} << 63);
      if ((qhi >> 1) != 0 || (m >> 63) != 0) return neg ? -INT64_MAX : INT64_MAX;
      return neg ? -static_cast<std::int64_t>(m) : static_cast<std::int64_t>(m);
    }
  }
#endif
  return mul_shift_round(a, b, S);
}

// mul_shift_half_up by a constant shift (every caller's): where wide_mul16,
// one function a shift, whose 64-bit shifts by the constant are inline
// (by a variable count each is an __aeabi_llsl / llsr call); the same integer.
//
// NarrowA, for a caller whose a is mostly below 2^32 in magnitude (a small
// triangle's gradient numerator), where there are no 128-bit integers: the
// product of such an a with b, below 2^95, in a 64-bit word lo and a 32-bit
// word hi from two 32 x 32 -> 64 pieces, the half added (less one for a
// negative product, as above) and shifted by the constant in those words:
// the same integer, without mul_u64's four pieces and 128-bit value (on a
// Cortex-M0+ about a third of the instructions; in one function of words
// shifted by a variable count, more branches took most of that back).
template <int S, bool NarrowA = false>
SCANSHADE_WIDE_CALL constexpr std::int64_t mul_shift_half_up(std::int64_t a, std::int64_t b) {
  static_assert(S >= 1 && S < 127);
#if !defined(__SIZEOF_INT128__)
  if constexpr (NarrowA && S < 96) {
    const std::uint64_t ma = detail::magnitude(a);
    if ((ma >> 32) == 0) {
      const bool neg = (a < 0) != (b < 0);
      auto [lo, hi] = detail::mul_u32_u64(static_cast<std::uint32_t>(ma), detail::magnitude(b));
      const bool minus = neg && (lo | hi) != 0;
      if constexpr (S - 1 < 64) {
        const std::uint64_t h = (std::uint64_t{1} << (S - 1)) - (minus ? 1u : 0u);
        const std::uint64_t sum = lo + h;
        hi += sum < lo ? 1u : 0u;
        lo = sum;
      } else {
        hi += std::uint32_t{1} << (S - 1 - 64);  // (S < 96: a bit of hi)
        if (minus) {
          if (lo == 0) --hi;
          --lo;
        }
      }
      std::uint64_t m = 0;
      if constexpr (S < 64) m = (std::uint64_t{hi} << (64 - S)) | (lo >> S);
      else m = hi >> (S - 64);
      return minus ? -static_cast<std::int64_t>(m) : static_cast<std::int64_t>(m);
    }
  }
#endif
  return mul_shift_half_up(a, b, S);
}

// ---- Square root without division ------------------------------------------
// floor(sqrt(v)) digit by digit, two bits of v a step from the top. The floor
// is unique, so this is isqrt_u64's integer (math.hpp), whose Newton steps are
// each a 64-bit division: a __aeabi_uldivmod call on ARMv6-M (about 500
// instructions in Unicorn; wide_div_call). After k steps the root r has k
// bits and the remainder (v's top 2k bits less r^2) is at most 2 r, so the
// next step's 4 rem + 2 bits is below 2^(k+3): 32-bit words for the first 30
// steps, 64 bits for the last two only (on a Cortex-M0+ about 560
// instructions; all 32 steps in 64 bits took about 1,000).
constexpr std::uint64_t isqrt_digits_u64(std::uint64_t v) {
  std::uint32_t root = 0, rem = 0;
  // one step on w's top two bits (w: the bits of v still to come, from its top)
  auto step = [&](std::uint32_t& w) __attribute__((always_inline)) {
    rem = (rem << 2) | (w >> 30);
    w <<= 2;
    const std::uint32_t t = (root << 2) | 1u;  // (2 r + 1)^2 - (2 r)^2
    root <<= 1;
    if (rem >= t) {
      rem -= t;
      root |= 1u;
    }
  };
  auto w = static_cast<std::uint32_t>(v >> 32);
  for (int k = 0; k < 16; ++k) step(w);
  w = static_cast<std::uint32_t>(v);
  for (int k = 0; k < 14; ++k) step(w);
  std::uint64_t r = root, m = rem;  // w: v's last 4 bits, at its top
  for (int k = 0; k < 2; ++k) {
    m = (m << 2) | (w >> 30);
    w <<= 2;
    const std::uint64_t t = (r << 2) | 1u;
    r <<= 1;
    if (m >= t) {
      m -= t;
      r |= 1u;
    }
  }
  return r;
}

// ---- One divisor, many quotients --------------------------------------------
// n / d truncated (C++ division) for a 32-bit d > 0 that divides several
// numerators. On a CPU without a 64-bit divide (wide_div_call) each 64-bit
// division is a __aeabi_ldivmod call (about 500 instructions in Unicorn on
// the Cortex-M0+);
// there the divisor's reciprocal inv = floor((2^64 - 1) / d), one division,
// gives each quotient by a high product and one correction: with m = |n|,
// q' = floor(m inv / 2^64) satisfies m / d - 1 < q' <= m / d (inv is within
// 1 + 1/d of 2^64 / d and m < 2^64 / 2), so q' is q or q - 1, and the
// remainder m - q' d says which: the same integer as the division.
// Elsewhere (a CPU that divides 64-bit integers: wide_div_call false) it is
// the division.
struct divisor_u32 {
  std::uint32_t d;
  std::uint64_t inv;  // floor((2^64 - 1) / d) where wide_div_call (0 elsewhere)
};
constexpr divisor_u32 divisor_of(std::uint32_t d) { return {d, wide_div_call ? div_u64_u32(~std::uint64_t{0}, d).q : 0}; }


// floor(2^62 / w) for 0 < w < 2^32: w normalised to d = w 2^s, and 2^(62+s) / d.
//
// Where div32_call (ARMv6-M), by d's reciprocal: with R = 2^32 + v and
// r = 2^64 - R d (in [1, d], so the low word of -v d), 2^(62+s) / d =
// 2^t (R + r / d) for t = s - 2 >= 0 (w < 2^30), and 2^t r / d is
// 2^t r R / 2^64 and less than 2^(t-32) more (2^64 / d - R = r / d <= 1); so
// 2^t R + floor(2^t r R / 2^64) is the quotient or one short, and the
// remainder 2^62 - q w, below 2 w < 2^32, says which: its low word, one
// multiply. On a Cortex-M0+ in Unicorn about 165 instructions (the 16-bit
// digits this replaced there took 333: a __clzsi2 call, an __aeabi_uidiv and
// two digit steps). A w from 2^30 (no caller's common case: a vertex 64
// units away, a triangle of 2^21 px^2) takes div_u64_u32.
//
// Elsewhere, 2^(62+s) in two 32-bit quotient words (div_2by1_u32).
constexpr std::int64_t reciprocal_62_u32(std::uint32_t w) {
  const int s = normalise_shift(w);
  const std::uint32_t d = w << s;
  if constexpr (div32_call) {
    if ((w >> 30) != 0) return static_cast<std::int64_t>(div_u64_u32(std::uint64_t{1} << 62, w).q);
    const int t = s - 2;
    const std::uint32_t v = digit_reciprocal(d);
    const std::uint32_t r = 0u - v * d;
    // 2^t R in two words (the shifts by 32 - t in two steps: none by 32), the
    // fraction's floor (below 2^t) in its low word's zero bits
    const std::uint32_t h = r + mul_high_u32(r, v);  // floor(r R / 2^32)
    std::uint32_t hi = (1u << t) | ((v >> 1) >> (31 - t));
    std::uint32_t lo = (v << t) | ((h >> 1) >> (31 - t));
    if (0u - lo * w >= w) {  // 2^62 - q w modulo 2^32
      ++lo;
      hi += lo == 0 ? 1u : 0u;
    }
    return static_cast<std::int64_t>((std::uint64_t{hi} << 32) | lo);
  } else {
    const int p = 62 + s;  // 2^p: 62..93, in words n2 n1 (n0 = 0); n2 <= 2^29 < d
    const std::uint32_t n2 = p >= 64 ? std::uint32_t{1} << (p - 64) : 0u;
    const std::uint32_t n1 = p >= 64 ? 0u : std::uint32_t{1} << (p - 32);
    const std::uint32_t v = digit_reciprocal(d);  // (0: each digit a division instruction)
    const quotient_u32 hi = div_2by1_u32(n2, n1, d, v);
    const quotient_u32 lo = div_2by1_u32(hi.r, 0u, d, v);
    return static_cast<std::int64_t>((std::uint64_t{hi.q} << 32) | lo.q);
  }
}

// floor(2^62 / w) for w > 0 (a set-up's plane reciprocal, a vertex's 1/w):
// reciprocal_62_u32 where a 64-bit division is a library call and w fits 32
// bits, else the division. The same integer either way.
constexpr std::int64_t reciprocal_62(std::int64_t w) {
  if constexpr (wide_div_call) {
    if (w < (std::int64_t{1} << 32)) return reciprocal_62_u32(static_cast<std::uint32_t>(w));
  }
  return static_cast<std::int64_t>(div_u64_by(std::uint64_t{1} << 62, static_cast<std::uint64_t>(w)));
}

// floor(a b / 2^64), by four 32 x 32 products
SCANSHADE_WIDE_INLINE constexpr std::uint64_t mul_u64_high(std::uint64_t a, std::uint64_t b) {
  const auto a0 = static_cast<std::uint32_t>(a), a1 = static_cast<std::uint32_t>(a >> 32);
  const auto b0 = static_cast<std::uint32_t>(b), b1 = static_cast<std::uint32_t>(b >> 32);
  const std::uint64_t p00 = mul_u32_wide(a0, b0), p01 = mul_u32_wide(a0, b1), p10 = mul_u32_wide(a1, b0),
                      p11 = mul_u32_wide(a1, b1);
  const std::uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
  return p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
}

// n / d, truncated toward zero, for |n| < 2^63
SCANSHADE_WIDE_CALL constexpr std::int64_t div_by(std::int64_t n, const divisor_u32& dv) {
  if constexpr (!wide_div_call) {
    return n / static_cast<std::int64_t>(dv.d);
  } else {
    const std::uint64_t m = n < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(n) : static_cast<std::uint64_t>(n);
    std::uint64_t q = mul_u64_high(m, dv.inv);
    // q d modulo 2^64 (it is at most m): the low half's wide product and the high half's low word
    const std::uint64_t qd = mul_u32_wide(static_cast<std::uint32_t>(q), dv.d) +
                             (std::uint64_t{static_cast<std::uint32_t>(q >> 32) * dv.d} << 32);
    if (m - qd >= dv.d) ++q;
    return n < 0 ? -static_cast<std::int64_t>(q) : static_cast<std::int64_t>(q);
  }
}

}  // namespace scanshade
