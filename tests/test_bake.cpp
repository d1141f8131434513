// scanshade-bake: the baked header (tests/data/scene-load/full.toml, every key
// of the scene format, baked at build time by scanshade_bake()) renders the
// same pixels as the simulator's own load-and-quantise path, with the
// features and capacity the host derives; and a bad scene gives one error
// line, exit 2 and no output file.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "baked_scene.hpp"
#include "scanshade/core/frame_driver.hpp"
#include "scanshade/sim/frame_memory.hpp"
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/quantise.hpp"
#include "scanshade/sim/scene_desc.hpp"
#include "scratch_dir.hpp"
#include "target_program.hpp"

namespace fs = std::filesystem;
namespace core = scanshade::core;
using namespace scanshade::sim;

namespace {

const std::string full = std::string(SCANSHADE_TEST_DATA) + "/scene-load/full.toml";

// The baked scene through the core's frame driver, in memory sized by
// core::capacity from the baked limits (with a pool of `pool` set-ups).
std::vector<std::uint16_t> render_baked(std::uint64_t frame, std::uint32_t band_lines, std::uint32_t pool = 0) {
  constexpr core::features F = baked::features;
  core::scene_limits l = baked::limits(band_lines);
  l.active_polygons = pool;
  host_frame_memory work(l, F.format);
  core::frame_stats st{};
  std::vector<std::uint16_t> image(static_cast<std::size_t>(baked::width) * baked::height);
  core::render_frame<F>(baked::scene, frame, work.memory(), work.bands(), [&](const core::band_view& b) {
    for (int y = 0; y < b.lines; ++y) {
      const auto* row = static_cast<const std::uint16_t*>(b.pixels) + static_cast<std::ptrdiff_t>(y) * b.stride;
      std::copy(row, row + b.width, image.begin() + static_cast<std::ptrdiff_t>(b.y0 + y) * b.width);
    }
    return true;
  }, st);
  EXPECT_EQ(st.dropped, 0u);
  return image;
}

std::vector<std::uint16_t> render_host(std::uint64_t frame) {
  frame_renderer r(load_scene(full), render_options{});
  std::vector<std::uint16_t> image(static_cast<std::size_t>(r.width()) * r.height());
  r.render(frame, [&](const band_view& b) {
    const auto* p = static_cast<const std::uint16_t*>(b.pixels);
    std::copy(p, p + static_cast<std::ptrdiff_t>(b.lines) * b.width, image.begin() + static_cast<std::ptrdiff_t>(b.y0) * b.width);
  });
  return image;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

}  // namespace

TEST(Bake, FeaturesAndLimitsAreTheHostDerivation) {
  const quantised_scene q(load_scene(full));
  core::features need = q.needed_features(core::pixel_format::rgb565);
  need.span_lanes = baked::features.span_lanes;
  EXPECT_TRUE(baked::features == need);
  EXPECT_TRUE(baked::features.flat && baked::features.gouraud && baked::features.phong && baked::features.point &&
              baked::features.screen_polygons && baked::features.dither);
  // the baked limits are the host's (core::limits_of), but for the room for
  // clipping, which only a scene whose faces may clip keeps
  for (const std::uint32_t lines : {0u, 16u}) {
    core::scene_limits host = core::limits_of(q.scene(), lines);
    host.may_clip = need.clipping;
    EXPECT_TRUE(baked::limits(lines) == host);
  }
}

TEST(Bake, BakedSceneRendersTheHostsPixels) {
  for (const std::uint64_t frame : {0u, 7u}) {
    const std::vector<std::uint16_t> host = render_host(frame);
    std::size_t covered = 0;
    for (const std::uint16_t v : host) covered += v != host[0];
    EXPECT_GT(covered, 1000u) << "the scene draws something";
    for (const auto& [band_lines, pool] : {std::pair{0u, 0u}, {16u, 0u}, {16u, 3u}}) {
      const std::vector<std::uint16_t> baked = render_baked(frame, band_lines, pool);
      ASSERT_EQ(baked.size(), host.size());
      std::size_t differing = 0;
      for (std::size_t i = 0; i < host.size(); ++i) differing += baked[i] != host[i];
      EXPECT_EQ(differing, 0u) << "frame " << frame << ", bands of " << band_lines << ", pool " << pool;
    }
  }
}

// The bake emits fast Phong's tolerance and its feature, and the feature only
// where set-up can take the fast path: the microcontroller bench spheres
// (scenes/mcu: exact Phong, fast Phong at 1 LSB, Gouraud) and variants of
// the fast one (a tolerance inside the margin, a point light, a local viewer,
// Gouraud with a tolerance).
TEST(Bake, FastPhongOnlyWhereTheSceneAsksForIt) {
  const fs::path d = scanshade::test::scratch_dir("scanshade-bake-fast");  // empty; scratch_dir.hpp
  const fs::path mcu = fs::path(SCANSHADE_SOURCE_DIR) / "scenes" / "mcu";
  const std::string fast_scene = slurp(mcu / "bench-sphere-phong-fast.toml");
  ASSERT_NE(fast_scene.find("phong_tolerance = 1.0"), std::string::npos);
  auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = fast_scene;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << name;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    std::ofstream(d / (name + ".toml")) << text;
    return d / (name + ".toml");
  };
  struct bake_case {
    fs::path scene;
    bool fast;
    std::int32_t tolerance_q16;
  };
  const bake_case cases[] = {
      {mcu / "bench-sphere-phong-fast.toml", true, 65536},
      {mcu / "bench-sphere-phong.toml", false, 0},
      {mcu / "bench-sphere-gouraud.toml", false, 0},
      {variant("inside-margin", "phong_tolerance = 1.0", "phong_tolerance = 0.5"), false, 32768},
      {variant("gouraud", "shading = \"phong\"", "shading = \"gouraud\""), false, 65536},
      {variant("point", "kind = \"directional\"\ndirection = [-0.5, -0.5, -1.0]",
               "kind = \"point\"\nposition = [-2.0, -2.0, 4.0]"), false, 65536},
      {variant("local", "fov_y_deg = 36.87", "fov_y_deg = 36.87\nlocal_viewer = true"), false, 65536},
  };
  for (const bake_case& c : cases) {
    const fs::path out = d / (c.scene.stem().string() + ".hpp");
    const std::string line = scanshade::test::target_command(std::string("'") + SCANSHADE_BAKE + "'") + " '" + c.scene.string() +
                             "' -o '" + out.string() + "'";
    const int rc = std::system(line.c_str());
    ASSERT_TRUE(rc != -1 && WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << c.scene;
    const std::string h = slurp(out);
    EXPECT_NE(h.find(std::string("f.fast_phong = ") + (c.fast ? "true;" : "false;")), std::string::npos) << c.scene;
    EXPECT_NE(h.find(".fast_phong_tolerance_q16 = " + std::to_string(c.tolerance_q16) + ","), std::string::npos) << c.scene;
    // the host's derivation says the same
    EXPECT_EQ(quantised_scene(load_scene(c.scene.string())).needed_features(core::pixel_format::rgb565).fast_phong, c.fast) << c.scene;
  }
}

TEST(Bake, BadSceneOneErrorLineExit2NoOutput) {
  const fs::path d = scanshade::test::scratch_dir("scanshade-bake");  // empty: the listing below sees only this run
  {
    std::ofstream(d / "bad.toml") << "[output]\nwidth = 240\nheight = \"tall\"\n";
    std::ofstream(d / "kept.hpp") << "previous\n";
  }
  auto run = [&](const std::string& out) {
    const std::string line = scanshade::test::target_command(std::string("'") + SCANSHADE_BAKE + "'") + " '" +
                             (d / "bad.toml").string() + "' -o '" + out + "' 2>'" + (d / "err").string() + "'";
    const int rc = std::system(line.c_str());
    return rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  };
  EXPECT_EQ(run((d / "new.hpp").string()), 2);
  const std::string err = slurp(d / "err");
  EXPECT_EQ(err, "error: " + (d / "bad.toml").string() + ":3: [output]: height = \"tall\" must be an integer\n");
  EXPECT_FALSE(fs::exists(d / "new.hpp"));
  EXPECT_EQ(run((d / "kept.hpp").string()), 2);
  EXPECT_EQ(slurp(d / "kept.hpp"), "previous\n");
  for (const auto& e : fs::directory_iterator(d)) EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}
