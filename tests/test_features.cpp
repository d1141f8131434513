// A scene's features (issue 9, item 2): what the scene loader derives from a
// scene, that the derivation is sound in every frame (a scene said to need no
// clipper is never clipped, no polygon has more vertices than said), and what
// the core does with a polygon whose mode its feature set excludes (draws
// nothing, counts it as dropped).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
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
    r.most_vertices = std::max(r.most_vertices, core::record_of<F>(s, b.mem, i).count);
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

namespace {

// A scene file of one object in front of the bench camera, [render]
// depth_test = false, the object's table (primitive, pose) given as TOML
// lines and `extra` after it (another object, say).
fs::path one_object_file(const std::string& object, const std::string& name, const std::string& extra = "") {
  const fs::path dir = fs::temp_directory_path() / "scanshade-test-features";
  fs::create_directories(dir);
  const fs::path p = dir / (name + ".toml");
  std::FILE* f = std::fopen(p.string().c_str(), "w");
  std::fprintf(f,
               "[output]\nwidth = 160\nheight = 128\n[camera]\neye = [0.0, 0.0, 4.0]\nfov_y_deg = 40.0\n"
               "[render]\ndepth_test = false\n[ambient]\nintensity = [0.2, 0.2, 0.2]\n"
               "[[light]]\nkind = \"directional\"\ndirection = [-0.5, -0.5, -1.0]\nintensity = [1.0, 1.0, 1.0]\n"
               "[[material]]\nname = \"m\"\ncolor = [204, 77, 51]\nkd = 0.8\nks = 0.5\nshininess = 32.0\n"
               "[[object]]\nmaterial = \"m\"\n%s\n%s",
               object.c_str(), extra.c_str());
  std::fclose(f);
  return p;
}
sim::scene_desc one_object(const std::string& object, const std::string& name) {
  return sim::load_scene(one_object_file(object, name).string());
}

constexpr core::features no_depth = [] {
  core::features f = core::generic_rgb565;
  f.depth_test = false;
  return f;
}();

// The 5- or 6-bit codes of two RGB565 pixels differ by at most one.
bool within_one_code(std::uint16_t a, std::uint16_t b) {
  auto close = [](int x, int y) { return x - y <= 1 && y - x <= 1; };
  return close(a >> 11, b >> 11) && close((a >> 5) & 63, (b >> 5) & 63) && close(a & 31, b & 31);
}

}  // namespace

// `[render] depth_test = false` (issue 10, item 1: a scene that needs no depth
// test carries none) is taken for one convex object, culled, and nothing
// else, whose front faces cannot overlap before snapping; any other scene is
// an error naming the line.
TEST(Features, DepthTestOffIsTakenOnlyForOneConvexObject) {
  auto needs_depth = [](const sim::scene_desc& d) {
    return sim::quantised_scene(d).needed_features(core::pixel_format::rgb565).depth_test;
  };
  EXPECT_TRUE(needs_depth(bench_sphere()));  // the default
  sim::scene_desc d = bench_sphere();
  d.render.depth_test = false;
  EXPECT_FALSE(needs_depth(d));
  EXPECT_FALSE(needs_depth(one_object("primitive = \"sphere\"\nsegments = 7\nrings = 3\ntriangulate = false", "quads")));
  EXPECT_FALSE(needs_depth(one_object("primitive = \"cylinder\"\nsegments = 9", "cylinder")));
  EXPECT_FALSE(needs_depth(one_object("primitive = \"cylinder\"\ncapped = false", "open")));  // part of a convex surface
  EXPECT_FALSE(needs_depth(one_object("primitive = \"plane\"\nsubdivisions = 4", "plane")));
  EXPECT_FALSE(needs_depth(one_object("primitive = \"cube\"\nscale = [-1.0, 0.5, 2.0]", "mirrored")));
  const std::string second = "[[object]]\nmaterial = \"m\"\nprimitive = \"cube\"\ntranslate = [1.5, 0.0, 0.0]\n";
  const std::vector<std::pair<fs::path, std::string>> refused = {
      {one_object_file("primitive = \"torus\"", "torus"), "not convex"},
      {one_object_file("primitive = \"cube\"\ntwo_sided = true", "two-sided"), "two-sided"},
      {one_object_file("primitive = \"sphere\"", "two", second), "more than one object"},
      {one_object_file("primitive = \"sphere\"\nsegments = 256\nrings = 128", "large"), "too large to check"},
  };
  for (const auto& [file, why] : refused) {
    const sim::scene_desc bad = sim::load_scene(file.string());
    try {
      const sim::quantised_scene q(bad);
      ADD_FAILURE() << file << ": taken";
    } catch (const sim::input_error& e) {
      EXPECT_EQ(e.line(), 8) << file;  // depth_test = false
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
}

// Without the depth test a convex object is drawn as with it, but where
// snapping folds a nearly edge-on face over another at the outline: there
// the later face is drawn, not the nearer. Measured over every frame of a
// turn (the bench sphere, coarse and fine spheres, quads, a cube scaled
// unequally and mirrored, a cylinder, a sphere so near that it is clipped):
// at most 1 pixel in 100,000 differs, by at most one 5- or 6-bit code.
TEST(Features, WithoutTheDepthTestAConvexObjectDiffersOnlyWhereSnappingFolds) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"coarse", "primitive = \"sphere\"\nsegments = 5\nrings = 3\nspin_deg_per_frame = [0.7, 1.3, 0.3]"},
      {"fine", "primitive = \"sphere\"\nsegments = 64\nrings = 32\nspin_deg_per_frame = [1.1, 0.9, 0.0]"},
      {"quads", "primitive = \"sphere\"\nsegments = 12\nrings = 6\ntriangulate = false\nspin_deg_per_frame = [0.5, 1.0, 1.5]"},
      {"cube", "primitive = \"cube\"\nscale = [-1.0, 0.4, 1.7]\nspin_deg_per_frame = [1.0, 2.0, 0.5]"},
      {"cylinder", "primitive = \"cylinder\"\nsegments = 11\nspin_deg_per_frame = [2.0, 0.3, 1.0]"},
      {"near", "primitive = \"sphere\"\nsegments = 16\nrings = 8\ntranslate = [0.3, 0.2, 2.6]\nspin_deg_per_frame = [0.0, 1.0, 0.4]"},
  };
  std::vector<std::pair<std::string, sim::scene_desc>> scenes = {{"bench-sphere", bench_sphere()}};
  scenes.back().second.render.depth_test = false;
  for (const auto& [name, object] : cases) scenes.emplace_back(name, one_object(object, name));
  std::uint64_t all = 0, all_differ = 0;
  for (const auto& [name, desc] : scenes) {
    const sim::quantised_scene q(desc);
    ASSERT_FALSE(q.needed_features(core::pixel_format::rgb565).depth_test) << name;
    frame_buffers with(q), without(q);
    std::uint64_t shaded = 0, twice = 0, differ = 0;
    for (std::uint64_t frame = 0; frame < 360; ++frame) {
      const frame_result a = render<core::generic_rgb565>(q, with, frame);
      const frame_result b = render<no_depth>(q, without, frame);
      ASSERT_GE(b.stats.pixels_shaded, a.stats.pixels_shaded) << name << " frame " << frame;
      twice += b.stats.pixels_shaded - a.stats.pixels_shaded;
      for (std::size_t k = 0; k < with.color.size(); ++k) {
        if (with.color[k] == without.color[k]) continue;
        ++differ;
        EXPECT_TRUE(within_one_code(with.color[k], without.color[k]))
            << name << " frame " << frame << " pixel " << k << ": " << with.color[k] << " against " << without.color[k];
      }
      shaded += a.stats.pixels_shaded;
    }
    std::printf("%s: 360 frames, %llu pixels drawn, %llu drawn twice without the depth test, %llu differ\n", name.c_str(),
                static_cast<unsigned long long>(shaded), static_cast<unsigned long long>(twice),
                static_cast<unsigned long long>(differ));
    EXPECT_GT(shaded, 0u) << name;
    EXPECT_LE(differ * 100000, shaded) << name;
    all += shaded;
    all_differ += differ;
  }
  std::printf("all: %llu pixels, %llu differ\n", static_cast<unsigned long long>(all), static_cast<unsigned long long>(all_differ));
}
