// Pixel targets: RGB565 codes, the panel byte order, ordered dither.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "scanshade/core/pixel.hpp"
#include "scanshade/core/render.hpp"
#include "scanshade/sim/frame_memory.hpp"
#include "scanshade/sim/quantise.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace core = scanshade::core;
namespace sim = scanshade::sim;

namespace {

int expand5(int c) { return (c << 3) | (c >> 2); }
int expand6(int c) { return (c << 2) | (c >> 4); }

// A screen-space Gouraud triangle over a small image.
sim::scene_desc gradient_scene(bool dither) {
  sim::scene_desc d;
  d.path = "test";
  d.output.width = 32;
  d.output.height = 16;
  d.output.dither = dither;
  sim::screen_polygon_desc p;
  p.vertices = {{0.0, 0.0, 0.5, {0, 0, 0}, {0, 0, 1}},
                {32.0, 0.0, 0.5, {255, 128, 30}, {0, 0, 1}},
                {0.0, 16.0, 0.5, {40, 255, 200}, {0, 0, 1}}};
  d.polygons.push_back(p);
  return d;
}

template <core::features F>
std::vector<std::uint16_t> render565(const sim::quantised_scene& q) {
  const core::scene& sc = q.scene();
  const auto n = static_cast<std::size_t>(sc.out.width * sc.out.height);
  sim::host_frame_memory work(core::limits_of(sc, 0), F.format);
  core::frame_memory& mem = work.memory();
  core::frame_stats st{};
  core::frame_geometry geo = core::build_frame<F>(sc, 0, mem, 0, st);
  std::vector<std::uint16_t> color(n), depth(n);
  const core::band_target t{color.data(), depth.data(), sc.out.width, sc.out.width, 0, sc.out.height};
  core::render_band<F>(sc, mem, geo, 0, t, st);
  return color;
}

constexpr core::features host_order = [] { core::features f; f.format = core::pixel_format::rgb565; return f; }();
constexpr core::features wire_order = [] { core::features f; f.format = core::pixel_format::rgb565_be; return f; }();

}  // namespace

TEST(Pixel, Rgb565CodeIsTheNearestExpansion) {
  for (int v = 0; v < 256; ++v) {
    const std::uint16_t p = core::pack_rgb565(v, v, v);
    const int r = p >> 11, g = (p >> 5) & 63, b = p & 31;
    EXPECT_EQ(r, b);
    for (int c = 0; c < 32; ++c) EXPECT_LE(std::abs(expand5(r) - v), std::abs(expand5(c) - v)) << v;
    for (int c = 0; c < 64; ++c) EXPECT_LE(std::abs(expand6(g) - v), std::abs(expand6(c) - v)) << v;
  }
  EXPECT_EQ(core::pack_rgb565(255, 255, 255), 0xffff);
  EXPECT_EQ(core::pack_rgb565(0, 0, 0), 0x0000);
  EXPECT_EQ(core::pack_rgb565(255, 0, 0), 0xf800);
}

// span_lanes.hpp packs with arithmetic instead of the tables
TEST(Pixel, LaneCodesEqualTheTables) {
  for (int v = 0; v < 256; ++v) {
    EXPECT_EQ(core::lanes::code5(v) << 11, core::pack_rgb565(v, 0, 0)) << v;
    EXPECT_EQ(core::lanes::code6(v) << 5, core::pack_rgb565(0, v, 0)) << v;
    EXPECT_EQ(core::lanes::code5(v), core::pack_rgb565(0, 0, v)) << v;
  }
}

TEST(Pixel, UnpackIsThePngExpansion) {
  std::uint8_t out[3];
  core::unpack_rgb565(0xf81f, out);
  EXPECT_EQ(out[0], 255);
  EXPECT_EQ(out[1], 0);
  EXPECT_EQ(out[2], 255);
  core::unpack_rgb565(static_cast<std::uint16_t>((16 << 11) | (32 << 5) | 1), out);
  EXPECT_EQ(out[0], expand5(16));
  EXPECT_EQ(out[1], expand6(32));
  EXPECT_EQ(out[2], expand5(1));
}

TEST(Pixel, PanelByteOrderIsBigEndianInMemory) {
  const sim::quantised_scene q(gradient_scene(false));
  const std::vector<std::uint16_t> host = render565<host_order>(q);
  const std::vector<std::uint16_t> wire = render565<wire_order>(q);
  ASSERT_EQ(host.size(), wire.size());
  std::size_t non_symmetric = 0;
  for (std::size_t i = 0; i < host.size(); ++i) {
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(&wire[i]);
    EXPECT_EQ(bytes[0], host[i] >> 8) << i;    // RRRRRGGG first on the wire
    EXPECT_EQ(bytes[1], host[i] & 0xff) << i;  // then GGGBBBBB
    non_symmetric += (host[i] >> 8) != (host[i] & 0xff);
  }
  EXPECT_GT(non_symmetric, host.size() / 4);  // the triangle (half the image) has distinct bytes
}

TEST(Pixel, OrderedDitherKeepsTheMeanOfFlatAreas) {
  // a flat value between two 5-bit codes: dithered 4x4 blocks average closer to it
  for (int v : {3, 70, 131, 200, 250}) {
    double sum = 0.0;
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) sum += expand5(core::pack_rgb565_dithered(v, v, v, x, y) >> 11);
    const double plain = expand5(core::pack_rgb565(v, v, v) >> 11);
    EXPECT_LE(std::abs(sum / 16.0 - v), std::abs(plain - v) + 1e-9) << v;
    EXPECT_LT(std::abs(sum / 16.0 - v), 2.0) << v;
  }
}
