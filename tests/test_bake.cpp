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
#include <vector>

#include "baked_scene.hpp"
#include "scanshade/core/render.hpp"
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/quantise.hpp"
#include "scanshade/sim/scene_desc.hpp"
#include "target_program.hpp"

namespace fs = std::filesystem;
namespace core = scanshade::core;
using namespace scanshade::sim;

namespace {

const std::string full = std::string(SCANSHADE_TEST_DATA) + "/scene-load/full.toml";

std::vector<std::uint16_t> render_baked(std::uint64_t frame, std::uint32_t band_lines) {
  constexpr core::features F = baked::features;
  std::vector<core::transformed_vertex> tv(baked::vertex_capacity);
  std::vector<core::screen_vertex> sv(baked::screen_vertex_capacity);
  std::vector<core::polygon_record> pr(baked::polygon_capacity);
  std::vector<core::polygon_setup> ps(baked::polygon_capacity);
  std::vector<std::uint32_t> bins(baked::bin_entry_capacity(band_lines)), starts(baked::band_count(band_lines) + 1);
  core::frame_memory mem{tv.data(), static_cast<std::uint32_t>(tv.size()), sv.data(), static_cast<std::uint32_t>(sv.size()),
                         pr.data(), static_cast<std::uint32_t>(pr.size()), ps.data(), bins.data(),
                         static_cast<std::uint32_t>(bins.size()), starts.data(), baked::band_count(band_lines)};
  core::frame_stats st{};
  const core::frame_geometry geo = core::build_frame<F>(baked::scene, frame, mem, band_lines, st);
  EXPECT_EQ(st.dropped, 0u);
  std::vector<std::uint16_t> image(static_cast<std::size_t>(baked::width) * baked::height);
  std::vector<std::uint16_t> depth(static_cast<std::size_t>(baked::width) * geo.band_lines);
  for (std::uint32_t b = 0; b < geo.band_count; ++b) {
    const int y0 = static_cast<int>(b * geo.band_lines);
    const int lines = std::min(static_cast<int>(geo.band_lines), baked::height - y0);
    const core::band_target t{image.data() + static_cast<std::size_t>(y0) * baked::width, depth.data(), baked::width,
                              baked::width, y0, lines};
    core::render_band<F>(baked::scene, mem, geo, b, t, st);
  }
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

TEST(Bake, FeaturesAndCapacityAreTheHostDerivation) {
  const quantised_scene q(load_scene(full));
  core::features need = q.needed_features(core::pixel_format::rgb565);
  need.span_lanes = baked::features.span_lanes;
  EXPECT_TRUE(baked::features == need);
  EXPECT_TRUE(baked::features.flat && baked::features.gouraud && baked::features.phong && baked::features.point &&
              baked::features.screen_polygons && baked::features.dither);
  const frame_capacity cap = q.capacity();
  EXPECT_EQ(baked::vertex_capacity, cap.vertices);
  EXPECT_EQ(baked::screen_vertex_capacity, cap.screen_vertices);
  EXPECT_EQ(baked::polygon_capacity, cap.polygons);
  EXPECT_EQ(baked::band_count(16), frame_capacity::bands(baked::height, 16));
}

TEST(Bake, BakedSceneRendersTheHostsPixels) {
  for (const std::uint64_t frame : {0u, 7u}) {
    const std::vector<std::uint16_t> host = render_host(frame);
    std::size_t covered = 0;
    for (const std::uint16_t v : host) covered += v != host[0];
    EXPECT_GT(covered, 1000u) << "the scene draws something";
    for (const std::uint32_t band_lines : {0u, 16u}) {
      const std::vector<std::uint16_t> baked = render_baked(frame, band_lines);
      ASSERT_EQ(baked.size(), host.size());
      std::size_t differing = 0;
      for (std::size_t i = 0; i < host.size(); ++i) differing += baked[i] != host[i];
      EXPECT_EQ(differing, 0u) << "frame " << frame << ", bands of " << band_lines;
    }
  }
}

TEST(Bake, BadSceneOneErrorLineExit2NoOutput) {
  const fs::path d = fs::path(testing::TempDir()) / ("scanshade-bake-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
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
  fs::remove_all(d);
}
