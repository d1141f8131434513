// The RGB565 + depth span loops eight pixels at a time, for hosts with SIMD
// registers (SSE2, NEON: features.span_lanes 8); targets without them
// (Cortex-M0+) keep the scalar loops in raster.hpp (span_lanes 1). Written with the compiler's generic vector types;
// the register width decides only how they are held (span32: one 256-bit
// register with AVX2, two 128-bit ones with SSE2 or NEON) and how the upper
// halves are taken out (SSE2's one intrinsic, a signed pack), never a value.
//
// The values are the scalar loop's, exactly: lane i of a block starting at
// pixel x holds v + (x - x0 + i) dv, which is what stepping v by dv pixel by
// pixel gives (integers, no rounding), and each block steps every lane by
// 8 dv. Pixels past the span's end are masked: the block reads them and
// writes back what it read. A block never reads past the row's end (the
// caller runs the scalar loop there).
//
// Packing uses the nearest 5- and 6-bit codes, (v 31 + 131) >> 8 and
// (v 63 + 129) >> 8, which equal pixel.hpp's tables for every v in 0..255
// (tests/test_pixel.cpp checks all 256).
#pragma once

#include <bit>
#include <cstdint>
#if defined(__SSE2__) && !defined(__AVX2__)
#include <emmintrin.h>
#endif


namespace scanshade::core::lanes {

inline constexpr int width = 8;

// 32-bit lanes are unsigned: a lane past the span's end may step out of
// range, and unsigned arithmetic wraps where signed would be undefined; the
// lanes inside the span hold values in 0..2^31, where the two agree.
typedef std::uint32_t u32x8 __attribute__((vector_size(32)));
typedef std::int16_t i16x8 __attribute__((vector_size(16)));
typedef std::uint16_t u16x8 __attribute__((vector_size(16)));
typedef std::uint16_t u16x16 __attribute__((vector_size(32)));

// The nearest 5-bit and 6-bit codes of 8-bit values (0..255). The span
// writes the same expressions on whole vectors. (No function here takes or
// returns a 32-byte vector: without AVX that is an ABI GCC warns about.)
// (of an int, or of each lane of a vector of 16-bit lanes)
template <class T>
constexpr T code5(T v) { return (v * 31 + 131) >> 8; }
template <class T>
constexpr T code6(T v) { return (v * 63 + 129) >> 8; }

// Per-triangle lane constants: lane i's offset i dv, and the block step 8 dv.
struct steps {
  u32x8 lz, lr, lg, lb;
  u32x8 bz, br, bg, bb;
  u16x16 round5, round6;  // the codes' rounding terms: operands in memory, not registers held across rows
};

inline void set_steps(steps& s, std::int32_t dz, std::int32_t dr, std::int32_t dg, std::int32_t db) {
  const u32x8 lane = {0, 1, 2, 3, 4, 5, 6, 7};
  const auto z = static_cast<std::uint32_t>(dz), r = static_cast<std::uint32_t>(dr);
  const auto g = static_cast<std::uint32_t>(dg), b = static_cast<std::uint32_t>(db);
  s.lz = lane * z;
  s.lr = lane * r;
  s.lg = lane * g;
  s.lb = lane * b;
  s.bz = u32x8{} + width * z;
  s.br = u32x8{} + width * r;
  s.bg = u32x8{} + width * g;
  s.bb = u32x8{} + width * b;
  s.round5 = u16x16{} + 131;
  s.round6 = u16x16{} + 129;
}

// The upper 16-bit half of each 32-bit lane. With AVX2 a shuffle of the
// halves (two byte shuffles and a lane permute); elsewhere a shift and a
// narrowing conversion (the 128-bit SIMD targets take span32's below).
[[gnu::always_inline]] inline u16x8 upper_halves(u32x8 v) {
#if defined(__AVX2__)
  const auto h = reinterpret_cast<u16x16>(v);
  if constexpr (std::endian::native == std::endian::little) return __builtin_shufflevector(h, h, 1, 3, 5, 7, 9, 11, 13, 15);
  else return __builtin_shufflevector(h, h, 0, 2, 4, 6, 8, 10, 12, 14);
#else
  return __builtin_convertvector(v >> 16, u16x8);
#endif
}

// A span's eight 32-bit values as the loop holds them: with AVX2 one
// register (u32x8); with 128-bit registers (SSE2 without AVX2, NEON) two
// native halves, which GCC 12 keeps in registers from block to block (a
// u32x8 it kept on the stack there, loaded and stored at every block).
#if defined(__AVX2__) || !(defined(__SSE2__) || defined(__ARM_NEON))
using span32 = u32x8;
[[gnu::always_inline]] inline const u32x8& span32_of(const u32x8& v) { return v; }
#else
typedef std::uint32_t u32x4 __attribute__((vector_size(16)));
struct span32 {
  u32x4 a, b;  // lanes 0..3 and 4..7
  friend span32 operator+(const span32& x, const span32& y) { return {x.a + y.a, x.b + y.b}; }
  friend span32 operator<<(const span32& x, int k) { return {x.a << k, x.b << k}; }
  friend span32 operator>>(const span32& x, int k) { return {x.a >> k, x.b >> k}; }
  span32& operator+=(const span32& y) {
    a += y.a;
    b += y.b;
    return *this;
  }
  std::uint32_t operator[](int i) const { return i < 4 ? a[i] : b[i - 4]; }
};
[[gnu::always_inline]] inline span32 span32_of(const u32x8& v) {
  span32 w;
  __builtin_memcpy(&w.a, &v, sizeof w.a);
  __builtin_memcpy(&w.b, reinterpret_cast<const char*>(&v) + sizeof w.a, sizeof w.b);
  return w;
}
// upper_halves of the two halves: the same lanes in the same order
[[gnu::always_inline]] inline u16x8 upper_halves(const span32& v) {
#if defined(__SSE2__)
  // the arithmetic shift by 16 leaves each lane in [-2^15, 2^15), where the
  // signed saturating pack keeps its low 16 bits, the upper half: two shifts
  // and one pack (GCC 12 makes the narrowing conversion five unpacks)
  typedef std::int32_t i32x4_ __attribute__((vector_size(16)));
  const auto lo = reinterpret_cast<__m128i>(reinterpret_cast<i32x4_>(v.a) >> 16);
  const auto hi = reinterpret_cast<__m128i>(reinterpret_cast<i32x4_>(v.b) >> 16);
  return reinterpret_cast<u16x8>(_mm_packs_epi32(lo, hi));
#else
  const auto a = reinterpret_cast<u16x8>(v.a), b = reinterpret_cast<u16x8>(v.b);
  if constexpr (std::endian::native == std::endian::little) return __builtin_shufflevector(a, b, 1, 3, 5, 7, 9, 11, 13, 15);
  else return __builtin_shufflevector(a, b, 0, 2, 4, 6, 8, 10, 12, 14);
#endif
}
#endif

constexpr i16x8 splat16(std::int16_t v) { return i16x8{v, v, v, v, v, v, v, v}; }

inline u16x8 load(const std::uint16_t* p) {
  u16x8 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline void store(std::uint16_t* p, u16x8 v) { __builtin_memcpy(p, &v, sizeof v); }

// Pixels written, counted per lane across many spans and summed now and
// then: each block adds -1 to the lanes that kept their old value (lanes
// outside the span included), so the pixels written are 8 per block plus the
// lane sum. 16-bit lanes hold 32767 blocks.
struct counter {
  i16x8 kept{};
  std::int32_t blocks = 0;
  std::uint64_t total = 0;
  void flush() {
    std::int64_t k = 0;
    for (int i = 0; i < width; ++i) k += kept[i];
    total += static_cast<std::uint64_t>(std::int64_t{width} * blocks + k);
    kept = i16x8{};
    blocks = 0;
  }
  std::uint64_t sum() {
    flush();
    return total;
  }
};

// A span's first values z, r, g, b, one in each 64-bit lane's upper word
// (the lower word is below the span's precision: raster.hpp's walks carry
// each plane moved up so that its span value is that word, with no shift
// per span).
typedef std::uint64_t u64x4 __attribute__((vector_size(32)));

// Pixels [x, x + n) of a row, n >= 1, x + n <= row_end (the row's width);
// v: the values at pixel x, as above. Counts the pixels written into `written`. Swap is
// a compile-time byte swap of the packed value (the panel's order).
//
// Depth: a lane outside the span gets 0xffff, which never passes; the new
// depth is min(z, old), and a lane passed where that differs from the old
// value (nearer wins, ties keep what was drawn first). Without Depth (a set
// without the depth test: depth is null, never read) every lane inside the
// span passes.
template <int Sb, int Zb, bool Gouraud, bool Swap, bool Depth = true>
[[gnu::always_inline]] inline void span(std::uint16_t* color, std::uint16_t* depth, int x, int n, const u64x4& v,
                                        const steps& st, std::uint16_t flat_pixel, int row_end, counter& written) {
  static_assert(Sb >= 16 && Sb <= 24, "8-bit values below 2^(Sb + 8) <= 2^32");
  static_assert(Zb <= 16, "16-bit depth below 2^(Zb + 16) <= 2^32");
  const i16x8 lane = {0, 1, 2, 3, 4, 5, 6, 7};
  // lane k of the 64-bit vector is elements 2k and 2k + 1 of the 32-bit view, its upper
  // word 2k + hi (hi 1 where the target is little-endian)
  const auto v32 = reinterpret_cast<u32x8>(v);
  constexpr int hi = std::endian::native == std::endian::little ? 1 : 0;
  span32 vz = span32_of(__builtin_shufflevector(v32, v32, hi, hi, hi, hi, hi, hi, hi, hi) + st.lz);
  span32 vr{}, vg{}, vb{};
  if constexpr (Gouraud) {
    constexpr int r = 2 + hi, g = 4 + hi, b = 6 + hi;
    vr = span32_of(__builtin_shufflevector(v32, v32, r, r, r, r, r, r, r, r) + st.lr);
    vg = span32_of(__builtin_shufflevector(v32, v32, g, g, g, g, g, g, g, g) + st.lg);
    vb = span32_of(__builtin_shufflevector(v32, v32, b, b, b, b, b, b, b, b) + st.lb);
  }
  if (written.blocks > 32000 - 512) written.flush();  // a row has at most 512 blocks
  for (;;) {
    if (x + width > row_end) {
      // the row's last pixels one at a time (n < 8 here): no read past its end
      for (int i = 0; i < n; ++i, ++x) {
        bool pass = true;
        if constexpr (Depth) {
          const auto zz = static_cast<std::uint16_t>(vz[i] >> Zb);
          pass = zz < depth[x];
          if (pass) depth[x] = zz;
        }
        if (pass) {
          if constexpr (Gouraud) {
            auto p = static_cast<std::uint16_t>((code5(static_cast<int>(vr[i] >> Sb)) << 11) |
                                                (code6(static_cast<int>(vg[i] >> Sb)) << 5) | code5(static_cast<int>(vb[i] >> Sb)));
            if constexpr (Swap) p = static_cast<std::uint16_t>((p << 8) | (p >> 8));
            color[x] = p;
          } else {
            color[x] = flat_pixel;
          }
          ++written.total;
        }
      }
      return;
    }
    const u16x8 outside = reinterpret_cast<u16x8>(lane >= splat16(static_cast<std::int16_t>(n)));
    i16x8 keep;
    if constexpr (Depth) {
      const u16x8 z16 = upper_halves(vz << (16 - Zb)) | outside;  // vz >> Zb: in-span lanes are below 2^(16 + Zb)
      const u16x8 old_z = load(depth + x);
      const u16x8 new_z = z16 < old_z ? z16 : old_z;
      store(depth + x, new_z);
      keep = reinterpret_cast<i16x8>(new_z == old_z);
    } else {
      keep = reinterpret_cast<i16x8>(outside);
    }
    u16x8 px;
    if constexpr (Gouraud) {
#if defined(__AVX2__)
      // v >> Sb (below 256) is the upper 16-bit half of v >> (Sb - 16): the
      // codes are computed on 16-bit halves of one 256-bit register (the
      // lower ones are ignored) and the upper halves taken out once
      const auto r8 = reinterpret_cast<u16x16>(vr >> (Sb - 16));
      const auto g8 = reinterpret_cast<u16x16>(vg >> (Sb - 16));
      const auto b8 = reinterpret_cast<u16x16>(vb >> (Sb - 16));
      const u16x16 p16 = (((r8 * 31 + st.round5) >> 8) << 11) | (((g8 * 63 + st.round6) >> 8) << 5) | ((b8 * 31 + st.round5) >> 8);
      px = upper_halves(reinterpret_cast<u32x8>(p16));
#else
      // with 128-bit registers (SSE2, NEON) each channel's upper halves are
      // taken out first and the codes computed on one register of eight, not
      // on two of sixteen halves: 3 narrowings and 13 operations, against 26
      // and one (bench sphere Gouraud without AVX2: 8% of the frame)
      const u16x8 r8 = upper_halves(vr >> (Sb - 16)), g8 = upper_halves(vg >> (Sb - 16)), b8 = upper_halves(vb >> (Sb - 16));
      px = (code5(r8) << 11) | (code6(g8) << 5) | code5(b8);
#endif
      if constexpr (Swap) px = (px << 8) | (px >> 8);
    } else {
      px = u16x8{flat_pixel, flat_pixel, flat_pixel, flat_pixel, flat_pixel, flat_pixel, flat_pixel, flat_pixel};
    }
    const u16x8 old_c = load(color + x);
    store(color + x, keep ? old_c : px);
    written.kept += keep;  // kept lanes are -1
    ++written.blocks;
    n -= width;
    if (n <= 0) return;
    x += width;
    if constexpr (Depth) vz += span32_of(st.bz);
    if constexpr (Gouraud) {
      vr += span32_of(st.br);
      vg += span32_of(st.bg);
      vb += span32_of(st.bb);
    }
  }
}

}  // namespace scanshade::core::lanes
