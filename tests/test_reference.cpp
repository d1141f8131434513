// The double-precision references: coverage by the fill rule on a hand-made
// case, values against hand-computed ones, and the fixed-point core against
// the references on every scene in scenes/ with asserted bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "scanshade/core/frame.hpp"
#include "scanshade/sim/reference.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace fs = std::filesystem;
using namespace scanshade;
using namespace scanshade::sim;

namespace {

// Screen polygons given directly as core records, with the scene_desc the
// reference reads their values from. Coordinates in 1/16 px.
struct hand_case {
  scene_desc scene;
  std::vector<core::polygon_record> records;
  std::vector<core::screen_vertex> vertices;

  explicit hand_case(int w, int h) {
    scene.output.width = w;
    scene.output.height = h;
  }
  void add(const std::vector<std::array<std::int32_t, 2>>& xy, const std::vector<glm::dvec3>& rgb, sim::shading_mode mode) {
    screen_polygon_desc pd;
    pd.shading = mode;
    pd.lit = false;
    glm::dvec3 mean(0.0);
    for (std::size_t k = 0; k < xy.size(); ++k) {
      screen_polygon_desc::vertex v{xy[k][0] / 16.0, xy[k][1] / 16.0, 0.5, rgb[k], {0.0, 0.0, 1.0}};
      pd.vertices.push_back(v);
      mean += rgb[k];
    }
    pd.flat_intensity = mean / static_cast<double>(xy.size());
    std::uint32_t first_source = 0;
    for (const auto& p : scene.polygons) first_source += static_cast<std::uint32_t>(p.vertices.size());
    core::polygon_record r{};
    r.first_vertex = static_cast<std::uint32_t>(vertices.size());
    r.count = static_cast<std::uint32_t>(xy.size());
    r.mode = mode == sim::shading_mode::flat ? core::shading::flat : core::shading::gouraud;
    r.lit = false;
    r.object = static_cast<std::uint32_t>(scene.polygons.size());  // no objects: object_count + polygon index
    for (std::size_t k = 0; k < xy.size(); ++k) {
      core::screen_vertex sv{};
      sv.x = xy[k][0];
      sv.y = xy[k][1];
      sv.z = core::depth_far_raw / 2;
      sv.source = first_source + static_cast<std::uint32_t>(k);
      vertices.push_back(sv);
    }
    records.push_back(r);
    scene.polygons.push_back(pd);
  }
  reference_frame render() const {
    frame_geometry_view g;
    g.polygons = records.data();
    g.polygon_count = static_cast<std::uint32_t>(records.size());
    g.vertices = vertices.data();
    return render_reference(scene, g, 0);
  }
};

const std::vector<glm::dvec3> grey3(3, glm::dvec3(100.0));

}  // namespace

// A square with its corners on pixel centres (1,1)..(4,4), cut along a
// diagonal: the top-left rule gives the upper-left triangle the 6 pixels
// strictly above the diagonal (centre on the right edge: excluded) and the
// lower-right one the 3 on and below it; each pixel exactly once, 9 in all.
TEST(ReferenceCoverage, SharedDiagonalCoversEachPixelOnce) {
  const std::int32_t a = 24, b = 72;  // centres of pixels 1 and 4
  hand_case upper(6, 6), lower(6, 6), both(6, 6);
  upper.add({{{a, a}}, {{b, a}}, {{a, b}}}, grey3, sim::shading_mode::gouraud);
  lower.add({{{b, a}}, {{b, b}}, {{a, b}}}, grey3, sim::shading_mode::gouraud);
  both.add({{{a, a}}, {{b, a}}, {{a, b}}}, grey3, sim::shading_mode::gouraud);
  both.add({{{b, a}}, {{b, b}}, {{a, b}}}, grey3, sim::shading_mode::gouraud);
  const reference_frame u = upper.render(), l = lower.render(), t = both.render();
  std::vector<std::uint8_t> expect_u(36, 0), expect_l(36, 0);
  for (int j = 1; j <= 3; ++j)
    for (int i = 1; i <= 3; ++i) (i + j < 5 ? expect_u : expect_l)[static_cast<std::size_t>(6 * j + i)] = 1;
  EXPECT_EQ(u.covered, expect_u);
  EXPECT_EQ(l.covered, expect_l);
  int total = 0;
  for (std::size_t p = 0; p < 36; ++p) {
    EXPECT_LE(u.covered[p] + l.covered[p], 1) << "pixel " << p;
    total += t.covered[p];
  }
  EXPECT_EQ(total, 9);
}

// Vertex winding does not matter; a centre exactly on a top edge is in, on a
// bottom edge out.
TEST(ReferenceCoverage, WindingAndHorizontalEdges) {
  hand_case cw(4, 4), ccw(4, 4);
  // rectangle from y = 8 (row 0's centre line: top edge, in) to y = 40 (row 2's: bottom edge, out), x 0..64
  cw.add({{{0, 8}}, {{64, 8}}, {{64, 40}}, {{0, 40}}}, std::vector<glm::dvec3>(4, glm::dvec3(50.0)), sim::shading_mode::flat);
  ccw.add({{{0, 40}}, {{64, 40}}, {{64, 8}}, {{0, 8}}}, std::vector<glm::dvec3>(4, glm::dvec3(50.0)), sim::shading_mode::flat);
  const reference_frame a = cw.render(), b = ccw.render();
  EXPECT_EQ(a.covered, b.covered);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) EXPECT_EQ(a.covered[static_cast<std::size_t>(4 * j + i)], (j <= 1) ? 1 : 0) << i << "," << j;
  EXPECT_DOUBLE_EQ(a.same_model[0], 50.0);
}

// Gouraud of given intensities on a triangle is planar: R = 10 x, G = 20 y
// (x, y in pixels) on (0,0), (10,0), (0,10).
TEST(ReferenceValues, TrianglePlanarInterpolation) {
  hand_case c(12, 12);
  c.add({{{0, 0}}, {{160, 0}}, {{0, 160}}}, {{0, 0, 7}, {100, 0, 7}, {0, 200, 7}}, sim::shading_mode::gouraud);
  const reference_frame r = c.render();
  const std::size_t p = 3 * (2 * 12 + 3);  // pixel (3, 2), centre (3.5, 2.5)
  ASSERT_EQ(r.covered[2 * 12 + 3], 1);
  EXPECT_NEAR(r.same_model[p + 0], 35.0, 1e-9);
  EXPECT_NEAR(r.same_model[p + 1], 50.0, 1e-9);
  EXPECT_NEAR(r.same_model[p + 2], 7.0, 1e-9);
  // unlit: the ideal is the same interpolation
  EXPECT_NEAR(r.ideal[p + 0], 35.0, 1e-9);
}

// A quadrilateral the classic way: values at the two edge crossings of the
// scan line, then linear between them. Square (0,0)-(10,10) px with R = 100 at
// (10,0) only: R(x, y) = (x/10) * 100 (1 - y/10), not planar.
TEST(ReferenceValues, QuadClassicScanLineInterpolation) {
  hand_case c(12, 12);
  c.add({{{0, 0}}, {{160, 0}}, {{160, 160}}, {{0, 160}}}, {{0, 0, 0}, {100, 0, 0}, {0, 0, 0}, {0, 0, 0}},
        sim::shading_mode::gouraud);
  const reference_frame r = c.render();
  auto red = [&](int i, int j) { return r.same_model[3 * static_cast<std::size_t>(12 * j + i)]; };
  EXPECT_NEAR(red(3, 2), 0.35 * 75.0, 1e-9);
  EXPECT_NEAR(red(9, 0), 0.95 * 95.0, 1e-9);
  EXPECT_NEAR(red(0, 9), 0.05 * 5.0, 1e-9);
  // flat: the mean of the vertex intensities
  hand_case f(12, 12);
  f.add({{{0, 0}}, {{160, 0}}, {{160, 160}}, {{0, 160}}}, {{0, 0, 0}, {100, 0, 0}, {0, 0, 0}, {0, 0, 0}},
        sim::shading_mode::flat);
  EXPECT_NEAR(f.render().same_model[3 * (12 * 5 + 5)], 25.0, 1e-12);
}

// The illumination model of the scene format, by hand.
TEST(ReferenceValues, IlluminationModel) {
  material_desc m;
  m.color = {200.0, 100.0, 50.0};
  m.ka = 0.2;
  m.kd = 0.5;
  m.ks = 0.5;
  m.shininess = 10.0;
  m.specular = sim::specular_model::phong;
  eye_light l;
  l.l = {0.0, 0.0, 1.0};
  const glm::dvec3 ambient(0.5);
  // N = L = V: ambient 0.2*0.5*Od + diffuse 0.5*Od + specular 0.5*255
  glm::dvec3 i = illuminate_double(m, ambient, {l}, false, {0, 0, 1}, {0, 0, 0});
  EXPECT_NEAR(i.x, 20.0 + 100.0 + 127.5, 1e-9);
  EXPECT_NEAR(i.y, 10.0 + 50.0 + 127.5, 1e-9);
  EXPECT_NEAR(i.z, 5.0 + 25.0 + 127.5, 1e-9);
  // N 60 degrees off L: N.L = 0.5, R.V = 2 * 0.5 * 0.5 - 1 < 0: no specular
  const double s = std::sqrt(3.0) / 2.0;
  i = illuminate_double(m, ambient, {l}, false, {s, 0, 0.5}, {0, 0, 0});
  EXPECT_NEAR(i.x, 20.0 + 50.0, 1e-9);
  // Blinn, N = H halfway between L = z and V = z rotated: N.H = 1
  m.specular = sim::specular_model::blinn;
  i = illuminate_double(m, ambient, {l}, false, {0, 0, 1}, {0, 0, 0});
  EXPECT_NEAR(i.z, 157.5, 1e-9);
  // saturation at 255, and a point light with attenuation 1 / (1 + d), d = 3
  eye_light pl;
  pl.point = true;
  pl.position = {0.0, 0.0, 3.0};
  pl.attenuation = {1.0, 1.0, 0.0};
  m.ks = 0.0;
  i = illuminate_double(m, ambient, {pl}, false, {0, 0, 1}, {0, 0, 0});
  EXPECT_NEAR(i.x, 20.0 + 100.0 / 4.0, 1e-9);
  pl.intensity = glm::dvec3(100.0);
  EXPECT_DOUBLE_EQ(illuminate_double(m, ambient, {pl}, false, {0, 0, 1}, {0, 0, 0}).x, 255.0);
}

// The core against the references on every scene of the project. Bounds: a
// core that rounds the exact value at the end reaches 0.5 LSB; the budget is
// 1 LSB for flat and Gouraud and 2 for Phong, with exactly the same coverage.
// (If a bound fails, it is a finding about the core, not a reason to widen it.)
//
// (This test found the n-gon span bug fixed in d5db6b9: 246 LSB streaks on
// thin quads near silhouettes.)
TEST(ReferenceVsCore, ScenesWithinBounds) {
  const fs::path dir = fs::path(SCANSHADE_SOURCE_DIR) / "scenes";
  std::vector<fs::path> scenes;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".toml") scenes.push_back(e.path());
  std::sort(scenes.begin(), scenes.end());
  ASSERT_FALSE(scenes.empty());
  const std::pair<const char*, sim::shading_mode> modes[] = {
      {"flat", sim::shading_mode::flat}, {"gouraud", sim::shading_mode::gouraud}, {"phong", sim::shading_mode::phong}};
  for (const fs::path& path : scenes) {
    const scene_desc loaded = load_scene(path.string());
    for (const auto& [name, mode] : modes) {
      scene_desc s = loaded;
      override_shading(s, mode);
      const double bound = mode == sim::shading_mode::phong ? 2.0 : 1.0;
      for (std::uint64_t frame : {std::uint64_t{0}, std::uint64_t{100000}}) {
        const reference_comparison c = compare_with_reference(s, numeric_config{}, frame);
        SCOPED_TRACE(path.filename().string() + " " + name + " frame " + std::to_string(frame));
        EXPECT_GT(c.same_model.compared_pixels, 0u);
        EXPECT_LE(c.same_model.max_abs_err, bound) << "rmse " << c.same_model.rmse;
        EXPECT_EQ(c.same_model.coverage_mismatch, 0u);
        // the 16-bit depths the depth test takes from the core: rounded, within 1/16 LSB more
        EXPECT_LE(c.reference.depth_max_err, 0.5 + 1.0 / 16.0);
        std::printf("[ measured ] %s %s frame %llu: max_abs_err %.4f rmse %.4f coverage_mismatch %llu model_max_abs_err %.3f "
                    "depth_max_err %.6f\n",
                    path.filename().string().c_str(), name, static_cast<unsigned long long>(frame), c.same_model.max_abs_err,
                    c.same_model.rmse, static_cast<unsigned long long>(c.same_model.coverage_mismatch), c.model.max_abs_err,
                    c.reference.depth_max_err);
      }
    }
  }
}

// A split polygon's coverage comes from its outline, not its parts: the
// issue-13 ring (80 x 80, a 40 x 40 hole) given with a wrong part (its outer
// square, 6,400 px) or with a part that covers only its left 20 columns
// still covers the ring's 4,800 px, so the core drawing those parts shows up
// as 1,600 and 3,200 pixels of coverage_mismatch.
TEST(ReferenceCoverage, SplitPolygonCoverageFromItsOutline) {
  const std::vector<glm::dvec2> ring{{10, 10}, {10, 90}, {90, 90}, {90, 10}, {50, 10}, {50, 30},
                                     {70, 30}, {70, 70}, {30, 70}, {30, 30}, {50, 30}, {50, 10}};
  const auto outline = std::make_shared<const std::vector<glm::dvec2>>(ring);
  const std::vector<glm::dvec3> grey4(4, glm::dvec3(100.0));
  auto count = [](const reference_frame& f) { return std::count(f.covered.begin(), f.covered.end(), 1); };
  hand_case whole(100, 100);
  whole.add({{160, 160}, {160, 1440}, {1440, 1440}, {1440, 160}}, grey4, sim::shading_mode::gouraud);
  EXPECT_EQ(count(whole.render()), 6400);
  whole.scene.polygons[0].outline = outline;
  EXPECT_EQ(count(whole.render()), 4800);
  hand_case left(100, 100);
  left.add({{160, 160}, {160, 1440}, {480, 1440}, {480, 160}}, grey4, sim::shading_mode::gouraud);
  left.scene.polygons[0].outline = outline;
  EXPECT_EQ(count(left.render()), 4800);
}
