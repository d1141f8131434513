// The RGB565 fast path (the triangle_565 and convex_565 kernels and the eight-lane spans of
// span_lanes.hpp) against the general path. Every example scene at several
// frames, and fields of random overlapping screen triangles (spans clipped
// at both screen edges, spans longer than a block, depth ties, pixels the
// depth test rejects), are rendered three ways:
//   - RGB565 with eight lanes per block,
//   - RGB565 with the scalar loop (span_lanes 1, what a Cortex-M0+ runs),
//   - the generic RGB888 path, packed to RGB565 afterwards.
// All three must agree on every pixel and every depth value: the fast path
// computes the same integers, so the bound is 0 differing pixels.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "scanshade/core/pixel.hpp"
#include "scanshade/core/render.hpp"
#include "scanshade/sim/quantise.hpp"
#include "scanshade/sim/scene_desc.hpp"

#include "render_frame.hpp"

namespace core = scanshade::core;
namespace sim = scanshade::sim;
namespace fs = std::filesystem;

namespace {

using scanshade_test::differing;
using scanshade_test::frame_out;
using scanshade_test::render_frame;

constexpr core::features with_lanes(int lanes) {
  core::features f;
  f.format = core::pixel_format::rgb565;
  f.span_lanes = lanes;
  return f;
}
constexpr core::features lanes8 = with_lanes(8);
constexpr core::features lanes1 = with_lanes(1);

void check_three_ways(const sim::scene_desc& d, std::uint64_t frame, const std::string& name) {
  const sim::quantised_scene q(d);
  const frame_out v8 = render_frame<lanes8>(q, frame);
  const frame_out v1 = render_frame<lanes1>(q, frame);
  const frame_out g = render_frame<core::generic_rgb888>(q, frame);
  ASSERT_GT(v1.pixels_shaded, 0u) << name;
  EXPECT_EQ(differing(v8.color, v1.color), 0u) << name << ": eight lanes against the scalar loop";
  EXPECT_EQ(differing(v8.depth, v1.depth), 0u) << name << ": depth, eight lanes against the scalar loop";
  EXPECT_EQ(v8.pixels_shaded, v1.pixels_shaded) << name;
  EXPECT_EQ(differing(v1.color, g.color), 0u) << name << ": RGB565 fast path against RGB888 packed";
  EXPECT_EQ(differing(v1.depth, g.depth), 0u) << name << ": depth, RGB565 fast path against RGB888";
  EXPECT_EQ(v1.pixels_shaded, g.pixels_shaded) << name;
}

}  // namespace

TEST(Span565, ExampleScenesMatchTheGeneralPath) {
  const fs::path dir = fs::path(SCANSHADE_SOURCE_DIR) / "scenes";
  int scenes = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    ++scenes;
    for (const auto mode : {sim::shading_mode::flat, sim::shading_mode::gouraud}) {
      sim::scene_desc d = sim::load_scene(e.path().string());
      sim::override_shading(d, mode);
      for (const std::uint64_t frame : {0ull, 45ull, 1000ull})
        check_three_ways(d, frame, e.path().stem().string() + (mode == sim::shading_mode::flat ? " flat" : " gouraud") +
                                       " frame " + std::to_string(frame));
    }
  }
  EXPECT_GE(scenes, 5);
}

// A set without the depth test (a scene of one convex object, [render]
// depth_test = false): the eight-lane and scalar RGB565 loops and the general
// path draw the same pixels, for the bench sphere as triangles (the plane
// kernels) and as quads (the convex walk), flat and Gouraud.
TEST(Span565, WithoutTheDepthTestTheLoopsAgree) {
  constexpr auto no_depth = [](core::features f) {
    f.depth_test = false;
    return f;
  };
  constexpr core::features n8 = no_depth(lanes8), n1 = no_depth(lanes1), ng = no_depth(core::generic_rgb888);
  const fs::path bench = fs::path(SCANSHADE_SOURCE_DIR) / "scenes" / "bench-sphere.toml";
  // the same sphere as quads: the scene file with triangulate = false
  const fs::path quads = fs::temp_directory_path() / "scanshade-test-span565-quads.toml";
  {
    std::FILE* in = std::fopen(bench.string().c_str(), "r");
    std::FILE* out = std::fopen(quads.string().c_str(), "w");
    ASSERT_TRUE(in != nullptr && out != nullptr);
    char line[512];
    while (std::fgets(line, sizeof line, in) != nullptr)
      std::fputs(std::string(line).rfind("triangulate", 0) == 0 ? "triangulate = false\n" : line, out);
    std::fclose(in);
    std::fclose(out);
  }
  for (const fs::path& file : {bench, quads}) {
    for (const auto mode : {sim::shading_mode::flat, sim::shading_mode::gouraud}) {
      sim::scene_desc d = sim::load_scene(file.string());
      sim::override_shading(d, mode);
      d.render.depth_test = false;
      const sim::quantised_scene q(d);
      ASSERT_FALSE(q.needed_features(core::pixel_format::rgb565).depth_test);
      for (const std::uint64_t frame : {0ull, 45ull, 1000ull}) {
        const std::string name = file.stem().string() + (mode == sim::shading_mode::flat ? " flat" : " gouraud") +
                                 " frame " + std::to_string(frame);
        const frame_out v8 = render_frame<n8>(q, frame), v1 = render_frame<n1>(q, frame), g = render_frame<ng>(q, frame);
        ASSERT_GT(v1.pixels_shaded, 0u) << name;
        EXPECT_EQ(differing(v8.color, v1.color), 0u) << name << ": eight lanes against the scalar loop";
        EXPECT_EQ(differing(v1.color, g.color), 0u) << name << ": RGB565 loops against RGB888 packed";
        EXPECT_EQ(v8.pixels_shaded, v1.pixels_shaded) << name;
        EXPECT_EQ(v1.pixels_shaded, g.pixels_shaded) << name;
      }
    }
  }
}

// Random Gouraud and flat triangles over a small screen, overlapping at
// random depths, many of them crossing the left or right edge.
TEST(Span565, RandomOverlappingTrianglesMatchTheGeneralPath) {
  std::mt19937 rng(565);
  std::uniform_real_distribution<double> xs(-20.0, 61.0), ys(-4.0, 36.0), zs(0.0, 1.0), cs(0.0, 255.0);
  for (int field = 0; field < 40; ++field) {
    sim::scene_desc d;
    d.path = "random";
    d.output.width = 41 + field % 7;  // widths that end mid-block and on a block
    d.output.height = 32;
    for (int i = 0; i < 60; ++i) {
      sim::screen_polygon_desc p;
      p.shading = i % 3 == 0 ? sim::shading_mode::flat : sim::shading_mode::gouraud;
      const double z = i % 5 == 0 ? 0.5 : zs(rng);  // some equal depths: ties keep the first drawn
      for (int k = 0; k < 3; ++k)
        p.vertices.push_back({xs(rng), ys(rng), i % 5 == 0 ? z : zs(rng), {cs(rng), cs(rng), cs(rng)}, {0, 0, 1}});
      p.flat_intensity = p.vertices[0].intensity;
      d.polygons.push_back(p);
    }
    check_three_ways(d, 0, "random field " + std::to_string(field));
  }
}

// A flat triangle of a set without the depth test has no plane (setup.hpp,
// may_walk), so one with a corner beyond the planes' bounds (4096 px) takes
// the triangle kernel instead of the convex walk, and the walk is absent from
// such a set: the same pixels as the walk, which a set with the depth test
// takes for it (its depth plane is out of bounds), for random triangles
// reaching far into the guard band, each drawn alone.
TEST(Span565, FlatTrianglesBeyondThePlanesBoundsNeedNoWalk) {
  static constexpr core::features no_planes = [] {
    core::features f = lanes1;
    f.gouraud = f.phong = f.fast_phong = f.specular = f.blinn = f.phong_specular = false;
    f.depth_test = false;
    f.clipping = false;
    f.polygon_vertices = 3;
    return f;
  }();
  static constexpr core::features walks = [] {
    core::features f = no_planes;
    f.depth_test = true;
    return f;
  }();
  static_assert(!core::may_walk(no_planes) && core::may_walk(walks));
  std::mt19937 rng(4096);
  std::uniform_real_distribution<double> near_x(-8.0, 56.0), near_y(-8.0, 40.0), far(-12000.0, 12000.0), cs(0.0, 255.0);
  int drawn = 0;
  for (int i = 0; i < 400; ++i) {
    sim::scene_desc d;
    d.path = "far";
    d.output.width = 48;
    d.output.height = 32;
    sim::screen_polygon_desc p;
    p.shading = sim::shading_mode::flat;
    // one or two corners far out, the others near the screen
    const int far_corners = 1 + i % 2;
    for (int k = 0; k < 3; ++k) {
      const bool out = k < far_corners;
      const double x = out && (i % 3 != 1) ? far(rng) : near_x(rng), y = out && (i % 3 != 2) ? far(rng) : near_y(rng);
      p.vertices.push_back({x, y, 0.5, {cs(rng), cs(rng), cs(rng)}, {0, 0, 1}});
    }
    p.flat_intensity = {cs(rng), cs(rng), cs(rng)};
    d.polygons.push_back(p);
    const sim::quantised_scene q(d);
    const frame_out a = render_frame<no_planes>(q, 0), b = render_frame<walks>(q, 0);
    EXPECT_EQ(differing(a.color, b.color), 0u) << "triangle " << i;
    EXPECT_EQ(a.pixels_shaded, b.pixels_shaded) << "triangle " << i;
    drawn += a.pixels_shaded > 0 ? 1 : 0;
  }
  EXPECT_GT(drawn, 100);  // (most of them reach the screen)
}

// The comparisons above run both loops whatever the target; this says which
// of them the target's programs run by default (features.hpp), so that a
// cross build's passing run is known to have covered it: the eight lanes
// wherever there are vector registers. On aarch64 those are NEON's (always
// there; GCC lowers the generic vector types of span_lanes.hpp to NEON
// instructions, scripts/cross-test.sh counts them in this binary). Debian
// armhf (ARMv7, VFPv3-D16, no NEON) keeps the scalar loop by default.
TEST(Span565, TheTargetsDefaultSpansAreComparedAbove) {
#if defined(__ARM_NEON)
  constexpr bool neon = true;
#else
  constexpr bool neon = false;
#endif
#if defined(__aarch64__)
  const char* target = "aarch64";
  EXPECT_TRUE(neon) << "aarch64 without __ARM_NEON";
  EXPECT_EQ(SCANSHADE_SPAN_LANES, 8);
#elif defined(__x86_64__)
  const char* target = "x86-64";
  EXPECT_EQ(SCANSHADE_SPAN_LANES, 8);
#elif defined(__arm__)
  const char* target = "arm (32-bit)";
  EXPECT_EQ(SCANSHADE_SPAN_LANES, neon ? 8 : 1);
#else
  const char* target = "other";
#endif
  EXPECT_EQ(core::generic_rgb565.span_lanes, SCANSHADE_SPAN_LANES);
  EXPECT_TRUE(SCANSHADE_SPAN_LANES == lanes8.span_lanes || SCANSHADE_SPAN_LANES == lanes1.span_lanes);
  std::printf("[ measured ] %s: default span lanes %d, __ARM_NEON %s\n", target, SCANSHADE_SPAN_LANES,
              neon ? "defined" : "not defined");
}
