// A scene's features (issue 9, item 2): what the scene loader derives from a
// scene, that the derivation is sound in every frame (a scene said to need no
// clipper is never clipped, no polygon has more vertices than said), and what
// the core does with a polygon whose mode its feature set excludes (draws
// nothing, counts it as dropped).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "scanshade/core/render.hpp"
#include "scanshade/sim/frame_memory.hpp"
#include "scanshade/sim/quantise.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace {

namespace fs = std::filesystem;
using namespace scanshade;

const fs::path scenes_dir = fs::path(SCANSHADE_SOURCE_DIR) / "scenes";

// Frame memory for a whole-frame band, sized as the host tools size it (sim::host_frame_memory).
struct frame_buffers {
  sim::host_frame_memory work;
  core::frame_memory& mem;
  std::vector<std::uint16_t> color, depth;

  explicit frame_buffers(const sim::quantised_scene& q)
      : work(core::limits_of(q.scene(), 0), core::pixel_format::rgb565), mem(work.memory()) {
    const auto pixels = static_cast<std::size_t>(q.scene().out.width) * static_cast<std::size_t>(q.scene().out.height);
    color.resize(pixels);
    depth.resize(pixels);
  }
};

struct frame_result {
  core::frame_stats stats;
  std::uint32_t most_vertices = 0;  // of the polygon records emitted
};

template <core::features F>
frame_result render(const sim::quantised_scene& q, frame_buffers& b, std::uint64_t frame) {
  const core::scene& s = q.scene();
  frame_result r;
  core::frame_geometry geo = core::build_frame<F>(s, frame, b.mem, 0, r.stats);
  for (std::uint32_t i = 0; i < geo.polygon_count; ++i)
    r.most_vertices = std::max(r.most_vertices, core::record_of<F>(s, b.mem, b.mem.refs[i]).count);
  const core::band_target t{b.color.data(), b.depth.data(), s.out.width, s.out.width, 0, s.out.height};
  core::render_band<F>(s, b.mem, geo, 0, t, r.stats);
  return r;
}

sim::scene_desc bench_sphere() { return sim::load_scene((scenes_dir / "bench-sphere.toml").string()); }

}  // namespace

TEST(Features, BenchSphereNeedsGouraudTrianglesAndNoClipper) {
  const sim::quantised_scene q(bench_sphere());
  const core::features f = q.needed_features(core::pixel_format::rgb565);
  EXPECT_FALSE(f.flat);
  EXPECT_TRUE(f.gouraud);
  EXPECT_FALSE(f.phong);
  EXPECT_FALSE(f.two_sided);
  EXPECT_FALSE(f.non_uniform_scale);
  EXPECT_FALSE(f.clipping);  // a unit sphere 4 units in front of the eye, turning in place
  EXPECT_EQ(f.polygon_vertices, 3);
}

// Moved to straddle the eye, the sphere crosses the near plane: the clipper
// is needed, and clipping a triangle by six planes can give nine vertices.
TEST(Features, AnObjectThroughTheNearPlaneNeedsTheClipper) {
  sim::scene_desc d = bench_sphere();
  d.objects.at(0).translate.z = 3.5;
  const sim::quantised_scene q(d);
  const core::features f = q.needed_features(core::pixel_format::rgb565);
  EXPECT_TRUE(f.clipping);
  EXPECT_EQ(f.polygon_vertices, 3 + static_cast<int>(core::clip_planes));
  frame_buffers b(q);
  const frame_result r = render<core::generic_rgb565>(q, b, 0);
  EXPECT_GT(r.stats.clipped, 0u);  // and the core does clip it
}

TEST(Features, NonUniformScaleAndTwoSidedAreDerived) {
  sim::scene_desc d = bench_sphere();
  d.objects.at(0).scale = {1.0, 0.5, 1.0};
  d.objects.at(0).two_sided = true;
  const sim::quantised_scene q(d);
  const core::features f = q.needed_features(core::pixel_format::rgb565);
  EXPECT_TRUE(f.non_uniform_scale);
  EXPECT_TRUE(f.two_sided);
}

// Every example scene, over frames spread across a turn: what the loader
// derived holds in each frame the generic core draws.
TEST(Features, DerivedFeaturesHoldInEveryFrame) {
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(scenes_dir)) {
    if (entry.path().extension() != ".toml") continue;
    ++scenes;
    const sim::quantised_scene q(sim::load_scene(entry.path().string()));
    const core::features f = q.needed_features(core::pixel_format::rgb565);
    frame_buffers b(q);
    for (const std::uint64_t frame : {0, 1, 17, 45, 90, 135, 180, 225, 270, 359}) {
      const frame_result r = render<core::generic_rgb565>(q, b, frame);
      const std::string what = entry.path().filename().string() + " frame " + std::to_string(frame);
      if (!f.clipping) {
        EXPECT_EQ(r.stats.clipped, 0u) << what;
      }
      EXPECT_LE(r.most_vertices, static_cast<std::uint32_t>(f.polygon_vertices)) << what;
      EXPECT_EQ(r.stats.dropped, 0u) << what;
    }
  }
  EXPECT_GE(scenes, 5);
}

// A feature set without Gouraud has no code for the Gouraud sphere: the
// vertex stage drops every face (counted), and nothing is drawn.
TEST(Features, ASetDrawsNothingOfAModeItExcludes) {
  constexpr core::features flat_only = [] {
    core::features f = core::generic_rgb565;
    f.gouraud = f.phong = false;
    return f;
  }();
  const sim::quantised_scene q(bench_sphere());
  frame_buffers b(q);
  const frame_result none = render<flat_only>(q, b, 0);
  EXPECT_GT(none.stats.polygons, 0u);
  EXPECT_EQ(none.stats.dropped, none.stats.polygons);
  EXPECT_EQ(none.stats.polygons_emitted, 0u);
  EXPECT_EQ(none.stats.pixels_shaded, 0u);
  const frame_result all = render<core::generic_rgb565>(q, b, 0);
  EXPECT_EQ(all.stats.dropped, 0u);
  EXPECT_GT(all.stats.pixels_shaded, 0u);
}
