// The kernels of the raster stage (core/setup.hpp, core/raster.hpp): which
// kernel set-up chooses for each kind of polygon, every kernel drawn, the
// RGB565 kernels (8 lanes and scalar) pixel for pixel against the general
// loops they stand in for, and a polygon drawn band by band (in order, and
// out of order) against the whole band at once.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "scanshade/core/features.hpp"
#include "scanshade/core/frame.hpp"
#include "scanshade/core/raster.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/core/setup.hpp"

namespace {

using namespace scanshade;
using core::kernel;
using core::screen_vertex;

constexpr core::features lanes_of(int lanes) {
  core::features f;
  f.format = core::pixel_format::rgb565;
  f.dither = false;
  f.span_lanes = lanes;
  return f;
}
constexpr core::features F8 = lanes_of(8);
constexpr core::features F1 = lanes_of(1);

constexpr int W = 96, H = 80;

screen_vertex vertex(std::int32_t x, std::int32_t y, std::uint32_t z, int r, int g, int b) {
  screen_vertex v{};
  v.x = x;
  v.y = y;
  v.z = z;
  v.rgb[0] = r << core::intensity_bits;
  v.rgb[1] = g << core::intensity_bits;
  v.rgb[2] = b << core::intensity_bits;
  return v;
}

core::polygon_record record(std::uint32_t n, core::shading mode) {
  core::polygon_record pr{};
  pr.count = n;
  pr.mode = mode;
  pr.lit = true;
  for (int c = 0; c < 3; ++c) pr.flat.c[c] = (40 + 70 * c) << core::intensity_bits;
  return pr;
}

struct image {
  std::vector<std::uint16_t> color = std::vector<std::uint16_t>(W * H, 0x1234);
  std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(W * H, 0xffff);
  std::uint64_t covered = 0, shaded = 0;
};

// Draws a set-up polygon into the rows [y0, y0 + lines) of img.
template <core::features F>
void draw(image& img, const core::polygon_record& pr, core::polygon_setup& ps, const std::vector<screen_vertex>& v,
          int y0, int lines) {
  core::scene sc{};
  sc.out.width = W;
  sc.out.height = H;
  core::frame_stats st{};
  const core::band_target t{img.color.data() + y0 * W, img.depth.data() + y0 * W, W, W, y0, lines};
  const core::raster_context ctx{&sc, t, &st};
  img.covered += core::draw_polygon<F>(ctx, pr, ps, v.data());
  img.shaded += st.pixels_shaded;
}

template <core::features F>
core::polygon_setup set_up(const core::polygon_record& pr, const std::vector<screen_vertex>& v) {
  core::scene sc{};
  sc.out.width = W;
  sc.out.height = H;
  core::polygon_setup ps{};
  core::setup_polygon<F>(ps, pr, sc, v.data());
  return ps;
}

void expect_same(const image& a, const image& b, const char* what, int trial) {
  EXPECT_EQ(a.covered, b.covered) << what << " trial " << trial;
  EXPECT_EQ(a.shaded, b.shaded) << what << " trial " << trial;
  int differ = 0;
  for (std::size_t i = 0; i < a.color.size(); ++i) differ += a.color[i] != b.color[i] || a.depth[i] != b.depth[i];
  EXPECT_EQ(differ, 0) << what << " trial " << trial;
}

// A random convex polygon: n points on an ellipse, in either winding, with
// colours and depths that keep the spans inside 0..255 or push some of them
// out (the clamping loop).
std::vector<screen_vertex> random_convex(std::mt19937& rng, int n, bool saturate) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double cx = 16 * (W * (0.2 + 0.6 * u(rng))), cy = 16 * (H * (0.2 + 0.6 * u(rng)));
  const double rx = 16 * (4 + 40 * u(rng)), ry = 16 * (4 + 40 * u(rng));
  const double phase = 6.2832 * u(rng);
  const bool reverse = u(rng) < 0.5;
  std::vector<screen_vertex> v;
  for (int i = 0; i < n; ++i) {
    const double a = phase + (reverse ? -1 : 1) * 6.2832 * (i + 0.3 * u(rng)) / n;
    const int hi = saturate ? 300 : 255;
    std::uniform_int_distribution<int> c(saturate ? -20 : 0, hi);
    v.push_back(vertex(static_cast<std::int32_t>(cx + rx * __builtin_cos(a)), static_cast<std::int32_t>(cy + ry * __builtin_sin(a)),
                       static_cast<std::uint32_t>(u(rng) * 4.0e9), std::max(0, std::min(255, c(rng))), c(rng) < 0 ? 0 : 128,
                       std::max(0, std::min(255, c(rng)))));
  }
  return v;
}

TEST(Kernels, SetUpChoosesByPolygon) {
  const std::vector<screen_vertex> tri = {vertex(100, 100, 0, 10, 20, 30), vertex(600, 200, 0, 10, 20, 30),
                                          vertex(300, 700, 0, 10, 20, 30)};
  const std::vector<screen_vertex> quad = {vertex(100, 100, 0, 1, 2, 3), vertex(700, 120, 0, 1, 2, 3),
                                           vertex(650, 800, 0, 1, 2, 3), vertex(120, 700, 0, 1, 2, 3)};
  // a quad with one vertex pushed inside: concave
  const std::vector<screen_vertex> dart = {vertex(100, 100, 0, 1, 2, 3), vertex(700, 120, 0, 1, 2, 3),
                                           vertex(300, 300, 0, 1, 2, 3), vertex(120, 700, 0, 1, 2, 3)};
  // a vertex 4096 px or more away: outside the planes' bounds
  const std::vector<screen_vertex> far = {vertex(100, 100, 0, 1, 2, 3), vertex(70000, 200, 0, 1, 2, 3),
                                          vertex(300, 700, 0, 1, 2, 3)};
  const std::vector<screen_vertex> line = {vertex(100, 100, 0, 1, 2, 3), vertex(200, 200, 0, 1, 2, 3),
                                           vertex(300, 300, 0, 1, 2, 3)};
  // a quad with a repeated vertex is a triangle
  const std::vector<screen_vertex> pole = {tri[0], tri[1], tri[1], tri[2]};
  using core::shading;
  EXPECT_EQ(set_up<F8>(record(3, shading::gouraud), tri).k, kernel::triangle_565);
  EXPECT_EQ(set_up<F8>(record(3, shading::flat), tri).k, kernel::triangle_565_flat);
  EXPECT_EQ(set_up<F8>(record(4, shading::gouraud), quad).k, kernel::convex_565);
  EXPECT_EQ(set_up<F8>(record(4, shading::flat), quad).k, kernel::convex);
  EXPECT_EQ(set_up<F8>(record(4, shading::gouraud), dart).k, kernel::concave);
  EXPECT_EQ(set_up<F8>(record(3, shading::gouraud), far).k, kernel::convex_565);
  EXPECT_EQ(set_up<F8>(record(3, shading::gouraud), line).k, kernel::none);
  EXPECT_EQ(set_up<F8>(record(4, shading::gouraud), pole).k, kernel::triangle_565);
  constexpr core::features rgb888 = core::generic_rgb888;
  EXPECT_EQ(set_up<rgb888>(record(3, shading::gouraud), tri).k, kernel::triangle);
  EXPECT_EQ(set_up<rgb888>(record(4, shading::gouraud), quad).k, kernel::convex);
}

// The RGB565 kernels against the general loops on the same set-up: the
// triangle's planes drawn by triangle_565 and by triangle, the quad's chains
// by convex_565 and by convex. A set without dither compiles no general loop
// for a flat or Gouraud triangle or a Gouraud convex polygon (set-up never
// gives it one), so those are drawn by the same set with dither allowed:
// the scene does not dither, so its general loops draw what F's would.
template <core::features F>
constexpr core::features with_general_loops() {
  core::features g = F;
  g.dither = true;
  return g;
}

template <core::features F>
void lean_equals_general() {
  constexpr core::features G = with_general_loops<F>();
  std::mt19937 rng(20261215);
  for (int trial = 0; trial < 400; ++trial) {
    const int n = trial % 2 == 0 ? 3 : 4 + trial % 5;
    const std::vector<screen_vertex> v = random_convex(rng, n, trial % 3 == 0);
    const core::shading mode = trial % 7 == 1 ? core::shading::flat : core::shading::gouraud;
    const core::polygon_record pr = record(static_cast<std::uint32_t>(n), mode);
    core::polygon_setup lean = set_up<F>(pr, v);
    if (lean.k == kernel::none || lean.k == kernel::concave) continue;
    core::polygon_setup general = lean;
    if (lean.k == kernel::triangle_565 || lean.k == kernel::triangle_565_flat) general.k = kernel::triangle;
    else if (lean.k == kernel::convex_565) general.k = kernel::convex;
    else ASSERT_EQ(lean.k, kernel::convex) << trial;
    image a, b;
    draw<F>(a, pr, lean, v, 0, H);
    draw<G>(b, pr, general, v, 0, H);
    expect_same(a, b, "lean against general", trial);
  }
}

TEST(Kernels, Lean565EqualsGeneralEightLanes) { lean_equals_general<F8>(); }
TEST(Kernels, Lean565EqualsGeneralScalar) { lean_equals_general<F1>(); }

// Bands of 7 rows, in order and bottom band first, against one band of the
// whole image: the stored edges are jumped exactly.
TEST(Kernels, BandsEqualTheWholeBand) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 3 + trial % 4;
    const std::vector<screen_vertex> v = random_convex(rng, n, trial % 4 == 0);
    const core::polygon_record pr = record(static_cast<std::uint32_t>(n), core::shading::gouraud);
    core::polygon_setup whole = set_up<F8>(pr, v);
    image a;
    draw<F8>(a, pr, whole, v, 0, H);
    constexpr int lines = 7;
    image in_order, reversed;
    core::polygon_setup ps = set_up<F8>(pr, v);
    for (int y0 = 0; y0 < H; y0 += lines) draw<F8>(in_order, pr, ps, v, y0, std::min(lines, H - y0));
    core::polygon_setup pr2 = set_up<F8>(pr, v);
    for (int y0 = (H - 1) / lines * lines; y0 >= 0; y0 -= lines) draw<F8>(reversed, pr, pr2, v, y0, std::min(lines, H - y0));
    expect_same(a, in_order, "bands in order", trial);
    expect_same(a, reversed, "bands bottom first", trial);
  }
}

// The kernels without a comparison above draw what the exact coverage says:
// a concave polygon and a triangle outside the planes' bounds cover pixels.
TEST(Kernels, ConcaveAndFarPolygonsDraw) {
  const std::vector<screen_vertex> dart = {vertex(100, 100, 0, 100, 20, 30), vertex(1400, 120, 0, 100, 20, 30),
                                           vertex(400, 400, 0, 100, 20, 30), vertex(120, 1200, 0, 100, 20, 30)};
  core::polygon_setup ps = set_up<F8>(record(4, core::shading::gouraud), dart);
  ASSERT_EQ(ps.k, kernel::concave);
  image a;
  draw<F8>(a, record(4, core::shading::gouraud), ps, dart, 0, H);
  EXPECT_GT(a.covered, 100u);
  EXPECT_EQ(a.covered, a.shaded);
  const std::vector<screen_vertex> far = {vertex(100, 100, 0, 1, 2, 3), vertex(70000, 200, 0, 1, 2, 3),
                                          vertex(300, 1000, 0, 1, 2, 3)};
  core::polygon_setup pf = set_up<F8>(record(3, core::shading::gouraud), far);
  ASSERT_EQ(pf.k, kernel::convex_565);
  image b;
  draw<F8>(b, record(3, core::shading::gouraud), pf, far, 0, H);
  EXPECT_GT(b.covered, 100u);
}

// A set of triangles only keeps no walk state in its set-up slots: a triangle
// outside the planes' bounds is walked from a set-up made again at each band.
// Far triangles and slivers too steep for the planes, drawn whole and in bands
// of 7 rows (in order and bottom first), against the walk a slot keeps.
template <int Lanes>
void triangles_walk_again() {
  constexpr core::features T = [] {
    core::features f = lanes_of(Lanes);
    f.clipping = false;
    f.polygon_vertices = 3;
    return f;
  }();
  constexpr core::features G = lanes_of(Lanes);
  static_assert(!core::stores_walk<core::polygon_setup_of<T>> && core::stores_walk<core::polygon_setup_of<G>>);
  core::scene sc{};
  sc.out.width = W;
  sc.out.height = H;
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> px(0, 16 * W), py(0, 16 * H);
  int walked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<screen_vertex> v;
    for (int k = 0; k < 3; ++k) v.push_back(vertex(px(rng), py(rng), static_cast<std::uint32_t>(rng()), 40 * k, 255 - 60 * k, 90));
    if (trial % 2 == 0) v[trial % 3].x = (trial % 4 == 0 ? 1 : -1) * (70000 + 997 * trial);  // beyond 2^16 (1/16 px)
    else v[2] = vertex(v[0].x + 1, v[0].y + 16 * H, 0u, 255, 0, 255);                        // a sliver: steep depth
    const core::polygon_record pr = record(3, trial % 3 == 0 ? core::shading::flat : core::shading::gouraud);
    core::polygon_setup_of<G> ref{};
    core::setup_polygon<G>(ref, pr, sc, v.data());
    if (ref.k != kernel::convex && ref.k != kernel::convex_565) continue;
    ++walked;
    image want;
    draw<G>(want, pr, ref, v, 0, H);
    auto run = [&](bool bottom_first) {
      core::polygon_setup_of<T> ps{};
      core::setup_polygon<T>(ps, pr, sc, v.data());
      EXPECT_EQ(ps.k, ref.k) << trial;
      image got;
      for (int b = 0; b < (H + 6) / 7; ++b) {
        const int y0 = 7 * (bottom_first ? (H + 6) / 7 - 1 - b : b);
        core::frame_stats st{};
        const core::band_target t{got.color.data() + y0 * W, got.depth.data() + y0 * W, W, W, y0, std::min(7, H - y0)};
        const core::raster_context ctx{&sc, t, &st};
        got.covered += core::draw_polygon<T>(ctx, pr, ps, v.data());
        got.shaded += st.pixels_shaded;
      }
      expect_same(want, got, bottom_first ? "triangle walk, bands bottom first" : "triangle walk, bands in order", trial);
    };
    run(false);
    run(true);
  }
  EXPECT_GT(walked, 100);  // 111 of the 200 take the walk (the rest fit the planes)
}
TEST(Kernels, TrianglesOnlyWalkAgainEachBandEightLanes) { triangles_walk_again<8>(); }
TEST(Kernels, TrianglesOnlyWalkAgainEachBandScalar) { triangles_walk_again<1>(); }

}  // namespace
