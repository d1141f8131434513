// The stiff and extreme suite: the fixed-point core against the same-model
// double-precision reference on geometry and numbers at the edges of what a
// scene may say. Every case asserts the default bounds (flat and Gouraud
// max_abs_err <= 1 LSB, Phong <= 2 LSB, coverage_mismatch == 0) unless it says
// otherwise, and prints what it measured ("[ measured ]" lines).
//
// Screen-space polygons are built in code as scene_desc entries (exact
// geometry, no loader in between); object scenes and the malformed inputs
// live in tests/data/extreme/. Bounds are never widened to fit the core: a
// failing case is a finding about the core (see the comment at the case).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "scanshade/core/render.hpp"
#include "scanshade/sim/frame_memory.hpp"
#include "scanshade/sim/frame_image.hpp"
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/quantise.hpp"
#include "scanshade/sim/reference.hpp"
#include "scanshade/sim/scene_desc.hpp"
#include "target_program.hpp"

namespace fs = std::filesystem;
using namespace scanshade;
using namespace scanshade::sim;

namespace {

const fs::path data_dir = fs::path(SCANSHADE_TEST_DATA) / "extreme";

struct pt {
  double x, y;
};

scene_desc screen_scene(int w, int h) {
  scene_desc s;
  s.path = "<extreme>";
  s.output.width = w;
  s.output.height = h;
  s.output.background = {0, 0, 0};
  s.ambient = glm::dvec3(0.2);
  return s;
}

// An unlit polygon with given per-vertex intensities (any winding, convex).
void add_unlit(scene_desc& s, const std::vector<pt>& p, const std::vector<glm::dvec3>& rgb,
               shading_mode mode = shading_mode::gouraud, double depth = 0.5) {
  screen_polygon_desc pd;
  pd.shading = mode;
  pd.lit = false;
  pd.source = "<extreme polygon " + std::to_string(s.polygons.size()) + ">";
  glm::dvec3 sum(0.0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    screen_polygon_desc::vertex v{p[k].x, p[k].y, depth, rgb[k], {0.0, 0.0, 1.0}};
    pd.vertices.push_back(v);
    sum += rgb[k];
  }
  pd.flat_intensity = sum / static_cast<double>(p.size());
  s.polygons.push_back(pd);
}

// A lit polygon with per-vertex eye-space normals (normalised here, the flat
// normal as the loader makes it).
void add_lit(scene_desc& s, const std::vector<pt>& p, const std::vector<glm::dvec3>& normals, int material,
             shading_mode mode = shading_mode::phong, double depth = 0.5) {
  screen_polygon_desc pd;
  pd.shading = mode;
  pd.lit = true;
  pd.material = material;
  pd.source = "<extreme polygon " + std::to_string(s.polygons.size()) + ">";
  glm::dvec3 sum(0.0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    screen_polygon_desc::vertex v{p[k].x, p[k].y, depth, glm::dvec3(0.0), glm::normalize(normals[k])};
    pd.vertices.push_back(v);
    sum += v.normal;
  }
  const double len = glm::length(sum);
  pd.flat_normal = len > 1e-12 * static_cast<double>(p.size()) ? sum / len : pd.vertices[0].normal;
  s.polygons.push_back(pd);
}

int add_material(scene_desc& s, material_desc m) {
  if (m.name.empty()) m.name = "m" + std::to_string(s.materials.size());
  s.materials.push_back(m);
  return static_cast<int>(s.materials.size() - 1);
}

light_desc directional_towards(glm::dvec3 l, glm::dvec3 intensity = glm::dvec3(1.0)) {
  light_desc d;
  d.kind = light_kind::directional;
  d.direction = -l;  // `direction` is the travel direction: opposite to L
  d.intensity = intensity;
  return d;
}

// A scene of screen polygons lit by one light from the viewer's side, with one
// shiny material: the common set-up of the lit cases.
scene_desc lit_scene(int w, int h, int& material) {
  scene_desc s = screen_scene(w, h);
  s.lights.push_back(directional_towards(glm::normalize(glm::dvec3(0.3, -0.2, 1.0))));
  material_desc m;
  m.color = {210.0, 160.0, 90.0};
  m.ka = 0.3;
  m.kd = 0.6;
  m.ks = 0.5;
  m.shininess = 20.0;
  material = add_material(s, m);
  return s;
}

double bound_for(shading_mode m) { return m == shading_mode::phong ? 2.0 : 1.0; }
const char* mode_name(shading_mode m) {
  return m == shading_mode::flat ? "flat" : m == shading_mode::gouraud ? "gouraud" : "phong";
}

// The core against the same-model reference, bounds asserted, figures printed.
reference_comparison check(const scene_desc& s, const std::string& name, double bound, std::uint64_t frame = 0) {
  reference_comparison c = compare_with_reference(s, numeric_config{}, frame);
  const error_stats& e = c.same_model;
  std::printf("[ measured ] %s: max_abs_err %.4f rmse %.4f coverage_mismatch %llu compared_pixels %llu (bound %.0f)\n",
              name.c_str(), e.max_abs_err, e.rmse, static_cast<unsigned long long>(e.coverage_mismatch),
              static_cast<unsigned long long>(e.compared_pixels), bound);
  EXPECT_TRUE(std::isfinite(e.max_abs_err)) << name;
  EXPECT_LE(e.max_abs_err, bound) << name << ": rmse " << e.rmse;
  EXPECT_EQ(e.coverage_mismatch, 0u) << name;
  for (std::size_t i = 0; i < c.reference.same_model.size(); ++i)
    if (!std::isfinite(c.reference.same_model[i])) {
      ADD_FAILURE() << name << ": reference value " << i << " is not finite";
      break;
    }
  return c;
}

// The same geometry in each of the ways a screen polygon can be shaded:
// unlit flat and Gouraud, lit flat, Gouraud and Phong.
using geometry_fn = std::function<void(scene_desc&, bool lit, int material, shading_mode)>;
void check_all_modes(int w, int h, const std::string& name, const geometry_fn& build,
                     const std::function<void(const reference_comparison&, const std::string&)>& extra = {}) {
  for (bool lit : {false, true}) {
    for (shading_mode mode : {shading_mode::flat, shading_mode::gouraud, shading_mode::phong}) {
      if (!lit && mode == shading_mode::phong) continue;
      int material = 0;
      scene_desc s = lit_scene(w, h, material);
      build(s, lit, material, mode);
      const std::string n = name + (lit ? " lit " : " unlit ") + mode_name(mode);
      SCOPED_TRACE(n);
      const reference_comparison c = check(s, n, bound_for(mode));
      EXPECT_GT(c.same_model.compared_pixels, 0u) << n << ": the case covers no pixel";
      if (extra) extra(c, n);
    }
  }
}

// Vertex values of the generic cases: intensities and normals as smooth
// functions of the position relative to (cx, cy) over a radius r.
glm::dvec3 intensity_at(pt p, pt c, double r) {
  const double u = std::clamp(0.5 + (p.x - c.x) / (2 * r), 0.0, 1.0), v = std::clamp(0.5 + (p.y - c.y) / (2 * r), 0.0, 1.0);
  return {255.0 * u, 255.0 * (1.0 - u) * v, 37.0 + 180.0 * v};
}
glm::dvec3 normal_at(pt p, pt c, double r) {
  return glm::normalize(glm::dvec3(0.7 * (p.x - c.x) / r, -0.7 * (p.y - c.y) / r, 1.0));
}
void add_generic(scene_desc& s, const std::vector<pt>& p, bool lit, int material, shading_mode mode, pt c, double r) {
  if (lit) {
    std::vector<glm::dvec3> n;
    for (const pt& q : p) n.push_back(normal_at(q, c, r));
    add_lit(s, p, n, material, mode);
  } else {
    std::vector<glm::dvec3> i;
    for (const pt& q : p) i.push_back(intensity_at(q, c, r));
    add_unlit(s, p, i, mode);
  }
}

// Maximum channel error against the same-model reference over the pixels both
// cover inside [x0, x1) x [y0, y1).
double max_err_in(const reference_comparison& c, int x0, int x1, int y0, int y1) {
  double m = 0.0;
  const int w = c.core.width;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const auto p = static_cast<std::size_t>(y * w + x);
      if (!c.core_covered[p] || !c.reference.covered[p]) continue;
      for (std::size_t k = 0; k < 3; ++k)
        m = std::max(m, std::abs(double(c.core.rgb[3 * p + k]) - c.reference.same_model[3 * p + k]));
    }
  return m;
}

std::uint64_t count(const std::vector<std::uint8_t>& v) {
  std::uint64_t n = 0;
  for (auto b : v) n += b != 0;
  return n;
}

// The core's own frame statistics (which the sim facade does not pass on):
// the vertex stage of frame `frame` run directly on the quantised scene.
core::frame_stats core_vertex_stats(const scene_desc& d, std::uint64_t frame) {
  quantised_scene q(d);
  sim::host_frame_memory work(core::limits_of(q.scene(), 0), core::pixel_format::rgb888);
  core::frame_stats st{};
  core::build_frame<core::generic_rgb888>(q.scene(), frame, work.memory(), 0, st);
  return st;
}

}  // namespace

// ---- slivers and needles ---------------------------------------------------

// Wedges and parallelograms under 1/16 px high across 200 px, at several
// slopes and sub-pixel offsets against the pixel centre rows: some lie on a
// row of centres (top edge: in), some just above or below one.
TEST(Extreme, Slivers) {
  check_all_modes(220, 120, "slivers", [](scene_desc& s, bool lit, int material, shading_mode mode) {
    const double offsets[] = {0.4375, 0.5, 0.5625, 0.46875, 0.0};
    const double slopes[] = {0.0, 0.0625, 0.5, 3.0, -2.3125};
    double y = 4.0;
    for (double dy : slopes)
      for (double off : offsets) {
        const double y0 = std::floor(y) + off;
        const pt c{105.0, y0};
        // parallelogram of vertical thickness 1/32 (the grid makes it 0 or 1/16 thick at each end)
        add_generic(s, {{5.0, y0}, {205.0, y0 + dy}, {205.0, y0 + dy + 0.03125}, {5.0, y0 + 0.03125}}, lit, material, mode, c, 100.0);
        // wedge: 1/16 high at the left end, nothing at the right
        add_generic(s, {{5.0, y0 + 2.0}, {205.0, y0 + 2.0 + dy}, {5.0, y0 + 2.0625}}, lit, material, mode, c, 100.0);
        y += 4.5 + std::abs(dy);
      }
  });
}

// The same, turned on its side: 1/16 px wide, 200 px tall.
TEST(Extreme, Needles) {
  check_all_modes(120, 220, "needles", [](scene_desc& s, bool lit, int material, shading_mode mode) {
    const double offsets[] = {0.4375, 0.5, 0.5625, 0.46875, 0.0};
    const double slopes[] = {0.0, 0.0625, 0.5, 3.0, -2.3125};
    double x = 4.0;
    for (double dx : slopes)
      for (double off : offsets) {
        const double x0 = std::floor(x) + off;
        const pt c{x0, 105.0};
        add_generic(s, {{x0, 5.0}, {x0 + 0.0625, 5.0}, {x0 + dx + 0.0625, 205.0}, {x0 + dx, 205.0}}, lit, material, mode, c, 100.0);
        add_generic(s, {{x0 + 2.0, 5.0}, {x0 + 2.0625, 5.0}, {x0 + 2.0 + dx, 205.0}}, lit, material, mode, c, 100.0);
        x += 4.5 + std::abs(dx);
      }
  });
}

// ---- huge coordinates ------------------------------------------------------

// Screen polygons reaching +-R px around a 240 x 240 view: a triangle over
// the whole view, a thin wedge along the diagonal, and a quad whose edges
// cross the view at odd slopes. Values are functions of the position over
// the polygon's own extent, so the visible part sees small, exact gradients.
void huge_polygons(scene_desc& s, bool lit, int material, shading_mode mode, double r) {
  const pt c{120.0, 120.0};
  add_generic(s, {{-r, -r}, {r, -0.5 * r}, {-0.3 * r, r}}, lit, material, mode, c, r);
  add_generic(s, {{-r, -r + 3.3125}, {r, r + 40.0}, {r, r}}, lit, material, mode, c, r);
  add_generic(s, {{-r, 150.3}, {r, 1e-3 * r + 230.7}, {r, r}, {-r, r}}, lit, material, mode, c, r);
}

TEST(Extreme, HugeScreenCoordinates1e6) {
  check_all_modes(240, 240, "huge 1e6", [](scene_desc& s, bool lit, int material, shading_mode mode) {
    huge_polygons(s, lit, material, mode, 1e6);
  });
}

TEST(Extreme, HugeScreenCoordinates32768CoverageExact) {
  check_all_modes(240, 240, "huge 32768", [](scene_desc& s, bool lit, int material, shading_mode mode) {
    huge_polygons(s, lit, material, mode, 32768.0);
  });
}

// Object geometry far outside the view: a plane 200 units across one unit in
// front of the eye (x/w up to 100: beyond the guard band), and a floor that
// runs behind the eye with a row of vertices at w = 0. No crash, the bounds
// hold, and the core's clip path ran.
//
// At a clip vertex the Gouraud value is interpolated along the clipped edge
// (vertex.hpp clip_polygon); the reference takes it from the triangle's
// barycentric weights, or for a longer polygon the core's own clip-vertex
// value, since an n-gon's vertex values are not a plane.
TEST(Extreme, ObjectsBeyondGuardBandAndNearPlane) {
  for (const char* file : {"guard-band.toml", "guard-band-triangles.toml", "near-plane.toml"}) {
    const scene_desc loaded = load_scene((data_dir / file).string());
    for (shading_mode mode : {shading_mode::flat, shading_mode::gouraud, shading_mode::phong}) {
      scene_desc s = loaded;
      override_shading(s, mode);
      const std::string n = std::string(file) + " " + mode_name(mode);
      SCOPED_TRACE(n);
      const reference_comparison c = check(s, n, bound_for(mode));
      EXPECT_GT(c.same_model.compared_pixels, 0u);
      const core::frame_stats st = core_vertex_stats(s, 0);
      std::printf("[ measured ] %s: core stats polygons %u emitted %u clipped %u dropped %u\n", n.c_str(), st.polygons,
                  st.polygons_emitted, st.clipped, st.dropped);
      EXPECT_GT(st.clipped, 0u) << n << ": the clip path was not used";
      EXPECT_EQ(st.dropped, 0u);
    }
  }
}

// ---- sub-pixel, zero-area, repeated and collinear ----------------------------

// Polygons that cover nothing: inside one pixel away from its centre, zero
// area (collinear, all vertices equal), zero-height along a row of centres,
// zero-width along a column of centres.
TEST(Extreme, ZeroAreaAndSubpixelDrawNothing) {
  const std::vector<std::vector<pt>> cases = {
      {{10.0625, 10.0625}, {10.375, 10.0625}, {10.0625, 10.375}},  // sub-pixel, off centre
      {{30.0, 30.0}, {60.0, 45.0}, {90.0, 60.0}},                  // collinear
      {{20.5, 20.5}, {20.5, 20.5}, {20.5, 20.5}},                  // one point, on a centre
      {{10.0, 50.5}, {100.0, 50.5}, {50.0, 50.5}},                 // zero height on a row of centres
      {{70.5, 5.0}, {70.5, 95.0}, {70.5, 40.0}, {70.5, 5.0}},      // zero width on a column of centres
      {{5.5, 5.5}, {90.5, 90.5}},                                  // two vertices
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    for (bool lit : {false, true})
      for (shading_mode mode : {shading_mode::flat, shading_mode::gouraud, shading_mode::phong}) {
        int material = 0;
        scene_desc s = lit_scene(100, 100, material);
        add_generic(s, cases[k], lit, material, mode, {50.0, 50.0}, 50.0);
        const std::string n = "draws nothing, case " + std::to_string(k) + (lit ? " lit " : " unlit ") + mode_name(mode);
        SCOPED_TRACE(n);
        const reference_comparison c = check(s, n, bound_for(mode));
        EXPECT_EQ(count(c.core_covered), 0u) << n;
        EXPECT_EQ(count(c.reference.covered), 0u) << n;
      }
  }
}

// Sub-pixel polygons that cover exactly the pixel whose centre they hold,
// including centres on the top and left edges (in) and on the bottom and
// right edges (out), and the same triangles given with repeated and
// collinear vertices: the same coverage and values as the plain triangle.
TEST(Extreme, SubpixelRepeatedAndCollinearVertices) {
  struct tcase {
    std::vector<pt> p;
    std::uint64_t pixels;
  };
  const std::vector<tcase> cases = {
      {{{20.4375, 20.4375}, {20.5625, 20.4375}, {20.5, 20.5625}}, 1},  // centre inside
      {{{30.4375, 30.5}, {30.5625, 30.5}, {30.5, 30.5625}}, 1},        // centre on the top edge
      {{{40.5, 40.4375}, {40.5625, 40.5}, {40.5, 40.5625}}, 1},        // centre on the left edge
      {{{50.4375, 50.4375}, {50.5625, 50.4375}, {50.5, 50.5}}, 0},     // centre at the bottom vertex
      {{{60.4375, 60.4375}, {60.5, 60.5}, {60.4375, 60.5625}}, 0},     // centre at the right vertex
      {{{70.4375, 70.4375}, {70.5, 70.4375}, {70.5, 70.5625}}, 0},     // centre on the right edge
  };
  for (std::size_t k = 0; k < cases.size(); ++k)
    for (shading_mode mode : {shading_mode::flat, shading_mode::gouraud}) {
      scene_desc s = screen_scene(100, 100);
      add_generic(s, cases[k].p, false, 0, mode, {50.0, 50.0}, 50.0);
      const std::string n = "sub-pixel case " + std::to_string(k) + " " + mode_name(mode);
      SCOPED_TRACE(n);
      const reference_comparison c = check(s, n, bound_for(mode));
      EXPECT_EQ(count(c.reference.covered), cases[k].pixels) << n;
      EXPECT_EQ(count(c.core_covered), cases[k].pixels) << n;
    }

  // A triangle, then the same with repeated vertices and with vertices on its edges.
  const pt a{12.3, 8.7}, b{88.1, 30.2}, cc{25.6, 91.4};
  const pt ab{(a.x + b.x) / 2, (a.y + b.y) / 2}, bc{b.x + 0.25 * (cc.x - b.x), b.y + 0.25 * (cc.y - b.y)};
  const std::vector<std::vector<pt>> variants = {
      {a, b, cc}, {a, a, b, cc}, {a, b, b, b, cc, cc}, {a, ab, b, cc}, {a, ab, b, bc, cc, a}, {a, ab, ab, b, bc, cc}};
  for (bool lit : {false, true})
    for (shading_mode mode : {shading_mode::flat, shading_mode::gouraud, shading_mode::phong}) {
      if (!lit && mode == shading_mode::phong) continue;
      std::vector<std::uint8_t> plain;
      for (std::size_t k = 0; k < variants.size(); ++k) {
        int material = 0;
        scene_desc s = lit_scene(100, 100, material);
        // values linear in the position: every variant describes the same planar function
        if (lit) {
          std::vector<glm::dvec3> nrm;
          for (const pt& q : variants[k]) nrm.push_back(glm::dvec3(0.004 * (q.x - 50.0), -0.004 * (q.y - 50.0), 1.0));
          // the flat normal of a lit variant is the sum of its vertex normals: only the plain triangle's is comparable
          add_lit(s, variants[k], nrm, material, mode);
        } else {
          std::vector<glm::dvec3> rgb;
          for (const pt& q : variants[k]) rgb.push_back(glm::dvec3(2.5 * q.x, 2.5 * q.y, 200.0 - q.x - q.y));
          add_unlit(s, variants[k], rgb, mode);
        }
        const std::string n = "repeated/collinear variant " + std::to_string(k) + (lit ? " lit " : " unlit ") + mode_name(mode);
        SCOPED_TRACE(n);
        const reference_comparison c = check(s, n, bound_for(mode));
        if (k == 0) {
          plain = c.reference.covered;
        } else {
          EXPECT_EQ(c.core_covered, plain) << n << ": coverage differs from the plain triangle's";
        }
      }
    }
}

// ---- long spans and long edges ---------------------------------------------

// Spans of 4096 pixels (output 4096 x 4) and edges of 4096 scan lines (output
// 4 x 4096): Gouraud intensity gradients and Phong across the whole length,
// and no drift: at most 1 LSB off over the last 64 pixels of the far end.
void long_case(bool spans, bool lit, shading_mode mode) {
  const int len = 4096, thick = 4;
  int material = 0;
  scene_desc s = lit_scene(spans ? len : thick, spans ? thick : len, material);
  s.materials[static_cast<std::size_t>(material)].shininess = 8.0;
  auto P = [&](double along, double across) { return spans ? pt{along, across} : pt{across, along}; };
  const std::vector<pt> quad = {P(0.0, 0.0), P(len, 0.0), P(len, thick), P(0.0, thick)};
  if (lit) {
    const glm::dvec3 first(-0.6, 0.1, 0.8), last(0.6, -0.1, 0.8);
    auto N = [&](const glm::dvec3& v) { return spans ? v : glm::dvec3(v.y, v.x, v.z); };
    add_lit(s, quad, {N(first), N(last), N(last), N(first)}, material, mode);
  } else {
    add_unlit(s, quad, {{0, 255, 37}, {255, 0, 200}, {255, 0, 200}, {0, 255, 37}}, mode);
  }
  const std::string n = std::string(spans ? "span 4096" : "edge 4096") + (lit ? " lit " : " unlit ") + mode_name(mode);
  SCOPED_TRACE(n);
  const reference_comparison c = check(s, n, bound_for(mode));
  EXPECT_EQ(c.same_model.compared_pixels, static_cast<std::uint64_t>(len * thick));
  const double near_end = spans ? max_err_in(c, 0, 64, 0, thick) : max_err_in(c, 0, thick, 0, 64);
  const double far_end = spans ? max_err_in(c, len - 64, len, 0, thick) : max_err_in(c, 0, thick, len - 64, len);
  std::printf("[ measured ] %s: near end max_abs_err %.4f, far end %.4f (bound 1)\n", n.c_str(), near_end, far_end);
  EXPECT_LE(far_end, 1.0) << n << ": drift at the far end";
}

TEST(Extreme, Spans4096) {
  long_case(true, false, shading_mode::gouraud);
  long_case(true, true, shading_mode::gouraud);
  long_case(true, true, shading_mode::phong);
}

TEST(Extreme, Edges4096) {
  long_case(false, false, shading_mode::gouraud);
  long_case(false, true, shading_mode::gouraud);
  long_case(false, true, shading_mode::phong);
}

// ---- steep gradients ---------------------------------------------------------

// 255 LSB over 1/16 px: parallelograms 1/16 px thick (vertically, or
// horizontally for the needles) with 255 on one long side and 0 on the
// other, sloped so that pixel centres fall at every depth inside them; and
// normals turning by 90 degrees over the same 1/16 px for Phong.
TEST(Extreme, Gradient255Over1_16Pixel) {
  for (bool lit : {false, true})
    for (shading_mode mode : {shading_mode::gouraud, shading_mode::phong}) {
      if (!lit && mode == shading_mode::phong) continue;
      int material = 0;
      scene_desc s = lit_scene(240, 240, material);
      const glm::dvec3 hi(255.0, 0.0, 128.0), lo(0.0, 255.0, 128.0);
      const glm::dvec3 nh = glm::normalize(glm::dvec3(-0.7, 0.2, 0.7)), nl = glm::normalize(glm::dvec3(0.7, -0.2, 0.7));
      auto add = [&](const std::vector<pt>& p, const std::vector<int>& high) {
        if (lit) {
          std::vector<glm::dvec3> n;
          for (int h : high) n.push_back(h ? nh : nl);
          add_lit(s, p, n, material, mode);
        } else {
          std::vector<glm::dvec3> i;
          for (int h : high) i.push_back(h ? hi : lo);
          add_unlit(s, p, i, mode);
        }
      };
      const double slopes[] = {0.6875, 3.0, 7.3125, 13.0};
      for (int k = 0; k < 4; ++k) {
        const double y0 = 10.0 + 25.0 * k, d = slopes[k];
        add({{10.0, y0}, {230.0, y0 + d}, {230.0, y0 + d + 0.0625}, {10.0, y0 + 0.0625}}, {1, 1, 0, 0});
        // the same split into triangles
        const double y1 = y0 + 100.0;
        add({{10.0, y1}, {230.0, y1 + d}, {230.0, y1 + d + 0.0625}}, {1, 1, 0});
        add({{10.0, y1}, {230.0, y1 + d + 0.0625}, {10.0, y1 + 0.0625}}, {1, 0, 0});
      }
      for (int k = 0; k < 4; ++k) {  // needles: across x
        const double x0 = 10.0 + 8.0 * k + 0.25 * k, d = slopes[k];
        add({{x0 + 200.0, 10.0}, {x0 + 200.0 + d, 230.0}, {x0 + 200.0 + d + 0.0625, 230.0}, {x0 + 200.0 + 0.0625, 10.0}},
            {1, 1, 0, 0});
      }
      const std::string n = std::string("gradient 255/(1/16 px)") + (lit ? " lit " : " unlit ") + mode_name(mode);
      SCOPED_TRACE(n);
      const reference_comparison c = check(s, n, bound_for(mode));
      EXPECT_GT(c.same_model.compared_pixels, 0u);
    }
}

// ---- shininess ---------------------------------------------------------------

// n_s = 1 .. 10000, Phong (R.V) and Blinn (N.H) specular, Phong shading: a
// quad whose normals spread so that the highlight spans about 20 px at any
// n_s, and one with a fixed wide spread; light on and off the axis.
TEST(Extreme, Shininess) {
  for (specular_model sm : {specular_model::phong, specular_model::blinn})
    for (double ns : {1.0, 10.0, 100.0, 1000.0, 10000.0})
      for (int light = 0; light < 2; ++light) {
        scene_desc s = screen_scene(192, 96);
        s.ambient = glm::dvec3(0.2);
        s.lights.push_back(directional_towards(light == 0 ? glm::dvec3(0, 0, 1) : glm::normalize(glm::dvec3(-0.15, 0.1, 1.0))));
        material_desc m;
        m.color = {200.0, 150.0, 100.0};
        m.ka = 0.1;
        m.kd = 0.3;
        m.ks = 0.7;
        m.shininess = ns;
        m.specular = sm;
        const int mi = add_material(s, m);
        for (int q = 0; q < 2; ++q) {
          const double spread = q == 0 ? std::min(0.8, 2.0 * std::sqrt(3.0 / ns)) : 0.5;
          const double x0 = 8.0 + 96.0 * q;
          add_lit(s, {{x0, 8.0}, {x0 + 80.0, 8.0}, {x0 + 80.0, 88.0}, {x0, 88.0}},
                  {{-spread, spread, 1.0}, {spread, spread, 1.0}, {spread, -spread, 1.0}, {-spread, -spread, 1.0}}, mi,
                  shading_mode::phong);
        }
        char n[96];
        std::snprintf(n, sizeof n, "shininess %g %s light %s", ns, sm == specular_model::phong ? "phong" : "blinn",
                      light == 0 ? "on axis" : "off axis");
        SCOPED_TRACE(n);
        check(s, n, 2.0);
      }
}

// ---- grazing light -------------------------------------------------------------

// N.L near 0: +-1e-6 on a flat-normal quad, exactly 0, and N.L crossing 0
// inside a quad (where the specular term switches off), Blinn and Phong
// specular, every shading mode.
TEST(Extreme, GrazingLight) {
  for (specular_model sm : {specular_model::phong, specular_model::blinn})
    for (double ndotl : {1e-6, -1e-6, 0.0, 1e-4})
      for (shading_mode mode : {shading_mode::flat, shading_mode::gouraud, shading_mode::phong}) {
        scene_desc s = screen_scene(96, 48);
        s.ambient = glm::dvec3(0.1);
        s.lights.push_back(directional_towards(glm::dvec3(std::sqrt(1.0 - ndotl * ndotl), 0.0, ndotl)));
        material_desc m;
        m.color = {220.0, 200.0, 180.0};
        m.ka = 1.0;
        m.kd = 0.8;
        m.ks = 0.9;
        m.shininess = 1.0;
        m.specular = sm;
        const int mi = add_material(s, m);
        // constant normal (0, 0, 1): N.L = ndotl everywhere
        add_lit(s, {{4.0, 4.0}, {44.0, 4.0}, {44.0, 44.0}, {4.0, 44.0}}, std::vector<glm::dvec3>(4, {0.0, 0.0, 1.0}), mi, mode);
        // normals turning about y: N.L runs from -0.01 to +0.01 across the quad
        add_lit(s, {{52.0, 4.0}, {92.0, 4.0}, {92.0, 44.0}, {52.0, 44.0}},
                {{-0.0100003, 0.0, 1.0}, {0.0100007, 0.0, 1.0}, {0.0100007, 0.0, 1.0}, {-0.0100003, 0.0, 1.0}}, mi, mode);
        char n[96];
        std::snprintf(n, sizeof n, "grazing N.L %g %s %s", ndotl, sm == specular_model::phong ? "phong" : "blinn", mode_name(mode));
        SCOPED_TRACE(n);
        check(s, n, bound_for(mode));
      }
}

// ---- light sums far above 1 ------------------------------------------------------

// Eight lights of intensity 50: the sums run to about 1e5 LSB, far beyond
// 255 and beyond int32 in Q16. Saturate at 255, never wrap:
// wherever the reference is white, the core is white.
void check_saturation(const reference_comparison& c, const std::string& n, bool expect_unsaturated) {
  std::uint64_t white = 0, dark = 0, below = 0;
  for (std::size_t p = 0; p < c.core_covered.size(); ++p) {
    if (!c.core_covered[p] || !c.reference.covered[p]) continue;
    for (std::size_t k = 0; k < 3; ++k) {
      if (c.reference.same_model[3 * p + k] < 254.5) {
        ++below;
        continue;
      }
      ++white;
      if (c.core.rgb[3 * p + k] != 255) ++dark;
    }
  }
  std::printf("[ measured ] %s: %llu saturated channels in the reference, %llu of them not 255 in the core; %llu unsaturated\n",
              n.c_str(), static_cast<unsigned long long>(white), static_cast<unsigned long long>(dark),
              static_cast<unsigned long long>(below));
  EXPECT_GT(white, 0u) << n;
  if (expect_unsaturated) {
    EXPECT_GT(below, 0u) << n << ": the case should also have unsaturated pixels";
  }
  EXPECT_EQ(dark, 0u) << n << ": pixels wrapped or darkened where the reference saturates";
}

TEST(Extreme, LightSumsSaturate) {
  for (double ambient : {0.0, 0.5})
    for (shading_mode mode : {shading_mode::flat, shading_mode::gouraud, shading_mode::phong}) {
      scene_desc s = screen_scene(96, 96);
      s.ambient = glm::dvec3(ambient);
      // every light on the +x side: the left of the quad faces away from all of them
      const glm::dvec3 ls[] = {{1, 0, 0.2}, {1, 0.3, 0.1}, {1, -0.3, 0.1}, {1, 0, 1}, {1, 1, 0.2}, {1, -1, 0.2}, {0.5, 0, 1}, {1, 0.5, 0.5}};
      for (const auto& l : ls) s.lights.push_back(directional_towards(glm::normalize(l), glm::dvec3(50.0)));
      material_desc m;
      m.color = {255.0, 128.0, 10.0};
      m.ka = 1.0;
      m.kd = 1.0;
      m.ks = 1.0;
      m.shininess = 4.0;
      const int mi = add_material(s, m);
      // normals sweeping from -x to +x: dark on the left, a terminator, saturated on the right
      add_lit(s, {{4.0, 4.0}, {92.0, 4.0}, {92.0, 60.0}, {4.0, 60.0}},
              {{-1.0, 0.2, 0.1}, {1.0, 0.2, 0.1}, {1.0, -0.2, 0.1}, {-1.0, -0.2, 0.1}}, mi, mode);
      // and a strip facing the lights: saturated in every mode
      add_lit(s, {{4.0, 66.0}, {92.0, 66.0}, {92.0, 92.0}, {4.0, 92.0}},
              {{0.8, 0.1, 0.6}, {1.0, 0.1, 0.3}, {1.0, -0.1, 0.3}, {0.8, -0.1, 0.6}}, mi, mode);
      const std::string n = std::string("light sums, ambient ") + (ambient > 0.0 ? "0.5 " : "0 ") + mode_name(mode);
      SCOPED_TRACE(n);
      // flat: one value per quad, each saturated
      check_saturation(check(s, n, bound_for(mode)), n, mode != shading_mode::flat);
    }
  const scene_desc loaded = load_scene((data_dir / "bright-sphere.toml").string());
  for (shading_mode mode : {shading_mode::flat, shading_mode::gouraud, shading_mode::phong}) {
    scene_desc s = loaded;
    override_shading(s, mode);
    const std::string n = std::string("bright-sphere.toml ") + mode_name(mode);
    SCOPED_TRACE(n);
    check_saturation(check(s, n, bound_for(mode)), n, true);
  }
}

// ---- normals that cancel ------------------------------------------------------------

// A screen triangle whose interpolated normal is exactly zero at a pixel
// centre (the midpoint of an edge between opposite normals), a quad whose
// vertex normals sum to zero (flat: the first vertex normal), and a two-sided
// mesh whose averaged vertex normals cancel (the loader falls back to the
// face normal): a defined result, no NaN, the reference's.
TEST(Extreme, CancellingNormals) {
  for (shading_mode mode : {shading_mode::flat, shading_mode::gouraud, shading_mode::phong}) {
    int material = 0;
    scene_desc s = lit_scene(64, 64, material);
    add_lit(s, {{10.5, 20.5}, {50.5, 20.5}, {30.5, 60.5}}, {{1.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}}, material, mode);
    add_lit(s, {{4.0, 2.0}, {60.0, 2.0}, {60.0, 18.0}, {4.0, 18.0}},
            {{0.6, 0.0, 0.8}, {-0.6, 0.0, -0.8}, {0.6, 0.0, 0.8}, {-0.6, 0.0, -0.8}}, material, mode);
    const std::string n = std::string("cancelling screen normals ") + mode_name(mode);
    SCOPED_TRACE(n);
    check(s, n, bound_for(mode));
  }
  const scene_desc loaded = load_scene((data_dir / "cancel-normals.toml").string());
  for (shading_mode mode : {shading_mode::flat, shading_mode::gouraud, shading_mode::phong}) {
    scene_desc s = loaded;
    override_shading(s, mode);
    const std::string n = std::string("cancel-normals.toml ") + mode_name(mode);
    SCOPED_TRACE(n);
    const reference_comparison c = check(s, n, bound_for(mode));
    EXPECT_GT(c.same_model.compared_pixels, 0u);
  }
}

// ---- non-finite and absurd input --------------------------------------------------------

// `scanshade-sim render` on a malformed scene or mesh: exit status 2, exactly
// one line on standard error, "error: FILE:LINE: ..." naming the file at
// fault and the line, nothing on standard output, no output file.
//
// (Intensity limits are checked by the loader, which knows the line.)
TEST(Extreme, NonFiniteAndAbsurdInputRejected) {
  struct bad {
    const char* scene;
    const char* file;  // the file the message must name
    int line;
  };
  const bad cases[] = {
      {"nan-light.toml", "nan-light.toml", 8},
      {"inf-direction.toml", "inf-direction.toml", 7},
      {"inf-polygon.toml", "inf-polygon.toml", 6},
      {"absurd-polygon.toml", "absurd-polygon.toml", 7},
      {"nan-normal.toml", "nan-normal.toml", 10},
      {"absurd-width.toml", "absurd-width.toml", 2},
      {"absurd-shininess.toml", "absurd-shininess.toml", 8},
      {"nan-fov.toml", "nan-fov.toml", 6},
      {"absurd-translate.toml", "absurd-translate.toml", 7},
      {"absurd-light-intensity.toml", "absurd-light-intensity.toml", 8},
      {"zero-attenuation.toml", "zero-attenuation.toml", 8},
      {"nan-spin.toml", "nan-spin.toml", 7},
      {"mesh-nan.toml", "nan.obj", 4},
      {"mesh-inf.toml", "inf.obj", 4},
      {"mesh-huge.toml", "huge.obj", 4},
      {"mesh-overflow.toml", "overflow.obj", 4},
  };
  const fs::path tmp = fs::temp_directory_path() / ("scanshade-extreme-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  for (const bad& b : cases) {
    SCOPED_TRACE(b.scene);
    const fs::path scene = data_dir / "bad" / b.scene;
    const fs::path out = tmp / "out.png", err = tmp / "stderr.txt", so = tmp / "stdout.txt";
    fs::remove(out);
    const std::string cmd = test::target_command("\"" + std::string(SCANSHADE_SIM) + "\"") + " render \"" +
                            scene.string() + "\" --out \"" + out.string() + "\" >\"" + so.string() + "\" 2>\"" +
                            err.string() + "\"";
    const int status = std::system(cmd.c_str());
    ASSERT_NE(status, -1);
    ASSERT_TRUE(WIFEXITED(status)) << cmd;
    std::ifstream ef(err);
    std::vector<std::string> lines;
    for (std::string l; std::getline(ef, l);) lines.push_back(l);
    const std::string first = lines.empty() ? "" : lines[0];
    std::printf("[ measured ] %s: exit %d, %zu stderr line(s): %s\n", b.scene, WEXITSTATUS(status), lines.size(), first.c_str());
    EXPECT_EQ(WEXITSTATUS(status), 2);
    EXPECT_EQ(lines.size(), 1u);
    EXPECT_EQ(first.rfind("error: ", 0), 0u) << first;
    const std::string where = (data_dir / "bad" / b.file).string() + ":" + std::to_string(b.line) + ":";
    EXPECT_NE(first.find(where), std::string::npos) << "expected \"" << where << "\" in: " << first;
    EXPECT_FALSE(fs::exists(out)) << "an output file was written";
    EXPECT_EQ(fs::file_size(so), 0u);
  }
  fs::remove_all(tmp);
}

// ---- long animation -----------------------------------------------------------------------

// Frames 0, 1000, 10000 and 100000 of the spinning scenes: the same bounds
// at every frame (the pose comes from the frame number, exactly). Both
// scenes return to the same pose every 360 frames, and 1000, 10000 and
// 100000 are all 280 modulo 360: their images equal frame 280's.
TEST(Extreme, LongAnimation) {
  for (const char* file : {"bench-sphere.toml", "torus.toml"}) {
    const scene_desc loaded = load_scene((fs::path(SCANSHADE_SOURCE_DIR) / "scenes" / file).string());
    for (shading_mode mode : {shading_mode::flat, shading_mode::gouraud, shading_mode::phong}) {
      scene_desc s = loaded;
      override_shading(s, mode);
      render_options o;
      o.format = pixel_format::rgb888;
      frame_renderer r(s, o);
      const rgb_image at280 = render_image(r, 280);
      for (std::uint64_t frame : {std::uint64_t{0}, std::uint64_t{1000}, std::uint64_t{10000}, std::uint64_t{100000}}) {
        const std::string n = std::string(file) + " " + mode_name(mode) + " frame " + std::to_string(frame);
        SCOPED_TRACE(n);
        const reference_comparison c = check(s, n, bound_for(mode), frame);
        EXPECT_GT(c.same_model.compared_pixels, 0u);
        if (frame > 0) {
          EXPECT_TRUE(c.core.rgb == at280.rgb) << n << ": differs from frame 280, the same pose";
        }
      }
    }
  }
}
