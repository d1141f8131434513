// Fast Phong (core/include/scanshade/core/span_phong_fast.hpp): wherever a
// tolerance T is set, the core's intensities stay within T LSB of per-pixel
// Phong in double precision (the same-model reference of a Phong scene) and
// within T of the exact path's own 8-bit intensities, on the project scenes,
// on extreme triangles (shininess 1..10000, large triangles, grazing light, a
// highlight inside one large face) and on random triangles. Every case prints
// what it measured ("[ measured ]"), including how many pixels the fast path
// changed against the exact one (a case where it never applied says so).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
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

namespace fs = std::filesystem;
using namespace scanshade::sim;
namespace core = scanshade::core;

namespace {

// How many of the frame's polygons the set-up gave each path: (fast, exact
// Phong triangles and other polygons), from the core's own set-up records.
struct path_counts {
  std::uint32_t fast = 0, other = 0;
  std::uint32_t whole = 0;            // of the fast ones, those in one expansion for the whole triangle
  std::int32_t shortest_segment = 0;  // the shortest longest-segment of a fast triangle (0: none)
};
path_counts count_paths(const scene_desc& d, double tol) {
  quantised_scene q(d, quantise_options{1024, tol});
  const core::scene& sc = q.scene();
  scanshade::sim::host_frame_memory work(core::limits_of(sc, 0), core::pixel_format::rgb888);
  core::frame_memory& mem = work.memory();
  std::vector<core::polygon_setup> setups(1);
  core::frame_stats st{};
  core::frame_geometry geo = core::build_frame<core::generic_rgb888>(sc, 0, mem, 0, st);
  // set-up waits for a polygon's first band (render_band): here each polygon
  // that reaches the frame's rows is set up as that band would
  path_counts c;
  for (std::uint32_t i = 0; i < geo.polygon_count; ++i) {
    const core::polygon_record r = core::record_of<core::generic_rgb888>(sc, mem, i);
    if (r.row_max < 0 || r.row_min >= sc.out.height) continue;
    core::setup_polygon<core::generic_rgb888>(setups[0], r, sc, core::corners_of(r, mem.screen_vertices, core::vertices_of<core::generic_rgb888>(mem)));
    if (setups[0].k == core::kernel::triangle_phong_fast) {
      ++c.fast;
      const core::fast_phong_terms& ft = setups[0].fast.terms;
      if (ft.whole) {
        ++c.whole;
      } else {
        const std::int32_t seg = ft.seg.max_segment;
        if (c.shortest_segment == 0 || seg < c.shortest_segment) c.shortest_segment = seg;
      }
    }
    else if (setups[0].k != core::kernel::none) ++c.other;
  }
  return c;
}

struct outcome {
  double vs_reference = 0.0;  // max_abs_err against the same-model (per-pixel Phong) reference
  int vs_exact = 0;           // largest channel difference against the exact path
  std::uint64_t changed = 0;  // pixels that differ from the exact path
  std::uint32_t fast = 0;     // polygons on the fast path
  std::uint32_t whole = 0;    // of them, in the whole-triangle form
  std::int32_t shortest_segment = 0;
};

// Renders `s` exactly and with tolerance `tol`, compares both ways, asserts.
outcome check(const scene_desc& s, double tol, const std::string& name) {
  numeric_config fast;
  fast.phong_tolerance = tol;
  numeric_config exact;
  exact.phong_tolerance = 0.0;
  const reference_comparison c = compare_with_reference(s, fast, 0);
  const reference_comparison e = compare_with_reference(s, exact, 0);
  outcome o;
  const path_counts paths = count_paths(s, tol);
  o.fast = paths.fast;
  o.whole = paths.whole;
  o.shortest_segment = paths.shortest_segment;
  o.vs_reference = c.same_model.max_abs_err;
  EXPECT_EQ(c.core.rgb.size(), e.core.rgb.size());
  for (std::size_t i = 0; i + 2 < c.core.rgb.size() && i + 2 < e.core.rgb.size(); i += 3) {
    int d = 0;
    for (std::size_t k = 0; k < 3; ++k) d = std::max(d, std::abs(int{c.core.rgb[i + k]} - int{e.core.rgb[i + k]}));
    o.vs_exact = std::max(o.vs_exact, d);
    if (d > 0) ++o.changed;
  }
  std::printf("[ measured ] %s tolerance %g: max_abs_err vs per-pixel Phong %.4f (exact path %.4f), vs exact path %d LSB, "
              "%llu pixels changed, coverage_mismatch %llu; polygons fast %u (whole-triangle %u), other %u; shortest segment %d px\n",
              name.c_str(), tol, o.vs_reference, e.same_model.max_abs_err, o.vs_exact,
              static_cast<unsigned long long>(o.changed), static_cast<unsigned long long>(c.same_model.coverage_mismatch),
              paths.fast, paths.whole, paths.other, paths.shortest_segment);
  EXPECT_LE(o.vs_reference, tol) << name;
  // Against the exact path: both are rounded, the fast value from within tol
  // of per-pixel Phong and the exact one from within its measured error, so
  // the two integers can differ by floor(tol + that error) and no more (a
  // value near x.5 can round either way: 1 LSB at tolerance 0.75).
  EXPECT_LE(o.vs_exact, static_cast<int>(std::floor(tol + e.same_model.max_abs_err))) << name;
  EXPECT_EQ(c.same_model.coverage_mismatch, e.same_model.coverage_mismatch) << name;
  return o;
}

scene_desc screen_scene(int w, int h) {
  scene_desc s;
  s.path = "<phong-fast>";
  s.output.width = w;
  s.output.height = h;
  s.ambient = glm::dvec3(0.2);
  return s;
}

struct pt {
  double x, y;
};

void add_triangle(scene_desc& s, const pt (&p)[3], const glm::dvec3 (&n)[3], int material, double depth = 0.5) {
  screen_polygon_desc pd;
  pd.shading = shading_mode::phong;
  pd.lit = true;
  pd.material = material;
  pd.source = "<phong-fast triangle " + std::to_string(s.polygons.size()) + ">";
  glm::dvec3 sum(0.0);
  for (int k = 0; k < 3; ++k) {
    pd.vertices.push_back({p[k].x, p[k].y, depth, glm::dvec3(0.0), glm::normalize(n[k])});
    sum += pd.vertices.back().normal;
  }
  pd.flat_normal = glm::normalize(sum);
  s.polygons.push_back(pd);
}

int add_material(scene_desc& s, double ns, specular_model sm, double ks = 0.7) {
  material_desc m;
  m.name = "m" + std::to_string(s.materials.size());
  m.color = {200.0, 150.0, 100.0};
  m.ka = 0.2;
  m.kd = 0.6;
  m.ks = ks;
  m.shininess = ns;
  m.specular = sm;
  s.materials.push_back(m);
  return static_cast<int>(s.materials.size() - 1);
}

light_desc towards(glm::dvec3 l) {
  light_desc d;
  d.kind = light_kind::directional;
  d.direction = -glm::normalize(l);
  d.intensity = glm::dvec3(1.0);
  return d;
}

// A quad [x0, x0 + w] x [y0, y0 + h] as two triangles, normals tilted by
// `spread` at the corners.
void add_quad(scene_desc& s, double x0, double y0, double w, double h, double spread, int material) {
  const glm::dvec3 n00{-spread, spread, 1.0}, n10{spread, spread, 1.0}, n11{spread, -spread, 1.0}, n01{-spread, -spread, 1.0};
  add_triangle(s, {{x0, y0}, {x0 + w, y0}, {x0 + w, y0 + h}}, {n00, n10, n11}, material);
  add_triangle(s, {{x0, y0}, {x0 + w, y0 + h}, {x0, y0 + h}}, {n00, n11, n01}, material);
}

}  // namespace

TEST(PhongFast, ProjectScenes) {
  std::uint32_t fast_on_bench = 0, whole_on_bench = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(SCANSHADE_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".toml") continue;
    scene_desc s = load_scene(entry.path().string());
    override_shading(s, shading_mode::phong);
    for (double tol : {1.0, 2.0, 4.0}) {
      const outcome o = check(s, tol, entry.path().filename().string());
      if (entry.path().filename() == "bench-sphere.toml" && tol == 1.0) {
        fast_on_bench = o.fast;
        whole_on_bench = o.whole;
      }
    }
  }
  // the fast path must have drawn something on the triangulated sphere (else nothing above was tested)
  EXPECT_GT(fast_on_bench, 0u);
  // both forms: the whole-triangle expansion away from the highlight, the per-span one in it
  EXPECT_GT(whole_on_bench, 0u);
  EXPECT_LT(whole_on_bench, fast_on_bench);
}

TEST(PhongFast, Shininess1To10000) {
  std::int32_t shortest = 0;
  for (specular_model sm : {specular_model::phong, specular_model::blinn})
    for (double ns : {1.0, 10.0, 100.0, 1000.0, 10000.0}) {
      scene_desc s = screen_scene(192, 96);
      s.lights.push_back(towards({-0.15, 0.1, 1.0}));
      const int mi = add_material(s, ns, sm);
      add_quad(s, 8.0, 8.0, 80.0, 80.0, std::min(0.8, 2.0 * std::sqrt(3.0 / ns)), mi);
      add_quad(s, 104.0, 8.0, 80.0, 80.0, 0.02, mi);
      for (double tol : {1.0, 2.0, 8.0}) {
        const outcome o = check(s, tol, std::string("shininess ") + std::to_string(static_cast<int>(ns)) + (sm == specular_model::blinn ? " blinn" : " phong"));
        if (o.shortest_segment > 0 && (shortest == 0 || o.shortest_segment < shortest)) shortest = o.shortest_segment;
      }
    }
  // some fast triangle had its rows (up to 80 px) cut into several segments: the cutting was tested too
  EXPECT_GT(shortest, 1);
  EXPECT_LT(shortest, 40);
}

TEST(PhongFast, LargeTrianglesAndHighlightInsideOneFace) {
  for (specular_model sm : {specular_model::phong, specular_model::blinn}) {
    scene_desc s = screen_scene(240, 240);
    s.lights.push_back(towards({0.0, 0.0, 1.0}));
    const int mi = add_material(s, 50.0, sm, 0.9);
    // one large triangle whose normals surround the light: the highlight is inside it
    add_triangle(s, {{4.0, 4.0}, {236.0, 30.0}, {60.0, 236.0}}, {{-0.1, 0.1, 1.0}, {0.12, 0.05, 1.0}, {0.0, -0.12, 1.0}}, mi);
    const outcome o2 = check(s, 2.0, std::string("large triangle, highlight inside") + (sm == specular_model::blinn ? " blinn" : " phong"));
    check(s, 8.0, std::string("large triangle, highlight inside") + (sm == specular_model::blinn ? " blinn" : " phong"));
    EXPECT_EQ(o2.fast, 1u);  // drawn fast (else nothing above was tested)
  }
}

TEST(PhongFast, GrazingLight) {
  for (specular_model sm : {specular_model::phong, specular_model::blinn})
    for (double ndotl : {1e-6, -1e-6, 0.0, 1e-3}) {
      scene_desc s = screen_scene(96, 48);
      s.lights.push_back(towards({std::sqrt(1.0 - ndotl * ndotl), 0.0, ndotl}));
      const int mi = add_material(s, 1.0, sm, 0.9);
      add_quad(s, 4.0, 4.0, 40.0, 40.0, 0.0, mi);
      // N.L from -0.01 to +0.01 across the quad
      add_triangle(s, {{52.0, 4.0}, {92.0, 4.0}, {92.0, 44.0}}, {{-0.01, 0.0, 1.0}, {0.01, 0.0, 1.0}, {0.01, 0.0, 1.0}}, mi);
      add_triangle(s, {{52.0, 4.0}, {92.0, 44.0}, {52.0, 44.0}}, {{-0.01, 0.0, 1.0}, {0.01, 0.0, 1.0}, {-0.01, 0.0, 1.0}}, mi);
      check(s, 1.0, "grazing N.L " + std::to_string(ndotl) + (sm == specular_model::blinn ? " blinn" : " phong"));
    }
}

TEST(PhongFast, RandomTriangles) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uint32_t fast = 0;
  for (int trial = 0; trial < 24; ++trial) {
    scene_desc s = screen_scene(160, 160);
    const int lights = 1 + trial % 2;
    for (int l = 0; l < lights; ++l) s.lights.push_back(towards({u(rng) - 0.5, u(rng) - 0.5, 0.3 + u(rng)}));
    const double ns = std::pow(10.0, 4.0 * u(rng));
    const int mi = add_material(s, ns, trial % 3 == 0 ? specular_model::blinn : specular_model::phong, u(rng));
    for (int k = 0; k < 12; ++k) {
      const double cx = 10.0 + 140.0 * u(rng), cy = 10.0 + 140.0 * u(rng), size = 4.0 + 60.0 * u(rng) * u(rng);
      const glm::dvec3 base{u(rng) - 0.5, u(rng) - 0.5, 1.0};
      const double spread = 0.3 * u(rng) * u(rng);
      pt p[3];
      glm::dvec3 n[3];
      for (int v = 0; v < 3; ++v) {
        p[v] = {cx + size * (u(rng) - 0.5), cy + size * (u(rng) - 0.5)};
        n[v] = base + spread * glm::dvec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      }
      add_triangle(s, p, n, mi, 0.1 + 0.8 * u(rng));
    }
    const double tol = trial % 4 == 0 ? 1.0 : (trial % 4 == 1 ? 2.0 : (trial % 4 == 2 ? 4.0 : 0.75));
    fast += check(s, tol, "random " + std::to_string(trial) + " shininess " + std::to_string(ns)).fast;
  }
  EXPECT_GT(fast, 0u);
}
