// What a scene needs, as a compile-time value. Every per-frame function takes
// it as a template argument and `if constexpr` removes what is not needed: a
// path that a set excludes is absent from the binary (test_feature_kernels
// checks by symbol). The `generic` sets serve any scene. A polygon whose
// shading mode its set excludes is drawn by no code: the vertex stage drops
// it and counts it in frame_stats::dropped (the scene loader never pairs such
// a scene with such a set: sim/render/src/frame_renderer.cpp checks it).
#pragma once

#include <cstdint>

// Pixels per block of the RGB565 span loops (span_lanes.hpp): eight where the
// target has SIMD registers, else one (the scalar loops; Cortex-M0+).
#if !defined(SCANSHADE_SPAN_LANES)
#if defined(__SSE2__) || defined(__ARM_NEON) || defined(__aarch64__)
#define SCANSHADE_SPAN_LANES 8
#else
#define SCANSHADE_SPAN_LANES 1
#endif
#endif

// Forced inlining of the small steps that set-up and the walkers repeat
// (edge steps, plane set-up, row loops): where the build optimises for speed.
// A build for size (-Os, a Cortex-M0+) lets the compiler call them instead,
// one copy each. The values are the same either way.
#if defined(__OPTIMIZE_SIZE__)
#define SCANSHADE_HOT
#define SCANSHADE_HOT_LAMBDA
#else
#define SCANSHADE_HOT [[gnu::always_inline]]
#define SCANSHADE_HOT_LAMBDA __attribute__((always_inline))
#endif

namespace scanshade::core {

// A build for size (-Os: the microcontrollers, whose code runs from flash
// with no instruction cache to keep warm)
#if defined(__OPTIMIZE_SIZE__)
inline constexpr bool build_for_size = true;
#else
inline constexpr bool build_for_size = false;
#endif

// rgb565: 16-bit values in host order (R in bits 15..11); rgb565_be: the
// same values stored big-endian, the panel's byte order on the SPI wire, so
// a band can go to DMA as it is; rgb888: three bytes, R first.
enum class pixel_format : std::uint8_t { rgb565, rgb565_be, rgb888 };

constexpr bool is_rgb565(pixel_format f) { return f == pixel_format::rgb565 || f == pixel_format::rgb565_be; }

struct features {
  bool flat = true;           // any flat polygon
  bool gouraud = true;        // any Gouraud polygon (or unlit Phong screen polygon: intensities interpolated)
  bool phong = true;          // any lit Phong polygon
  bool specular = true;       // any material with ks > 0
  bool blinn = true;          // any material with N.H specular
  bool phong_specular = true; // any material with R.V specular
  bool directional = true;    // any directional light
  bool point = true;          // any point light
  bool local_viewer = true;   // camera local_viewer may be true
  bool color = true;          // false: every colour, light and ambient is grey; one channel
  bool depth_test = true;
  bool dither = true;         // dither may be on (rgb565)
  bool screen_polygons = true;
  bool two_sided = true;          // an object drawn from both sides (back faces lit with flipped normals)
  bool non_uniform_scale = true;  // an object scaled unequally along its axes (normals renormalised)
  bool clipping = true;       // a polygon may cross a clip plane in some frame (false: no clipper)
  int polygon_vertices = 64;  // the most vertices of any polygon, after clipping (3: triangles only)
  bool fast_phong = true;     // the scene may set a Phong tolerance (span_phong_fast.hpp)
  bool wide_indices = true;   // 65,535 polygons or more, or more than 256 objects (false: a polygon's ref in 4 bytes, no rows, and 16-bit active entries, frame.hpp)
  pixel_format format = pixel_format::rgb565;
  // Numeric configuration (the error-against-run-time report varies these).
  int span_bits = 16;         // fraction bits of intensities stepped along spans (8..20)
  int renormalise_newton = 2; // Newton steps of the per-pixel 1/sqrt (0..2)
  int span_lanes = SCANSHADE_SPAN_LANES;  // 1 or 8: the same values either way

  constexpr bool operator==(const features&) const = default;
};

inline constexpr features generic_rgb565{};
inline constexpr features generic_rgb888 = [] {
  features f;
  f.format = pixel_format::rgb888;
  f.dither = false;
  return f;
}();

}  // namespace scanshade::core
