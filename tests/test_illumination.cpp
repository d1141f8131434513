// The illumination model (core/illumination.hpp) against hand-computed
// numbers and an independent double evaluation of the formula in
// scene-format.md, through the quantiser (sim::quantised_scene) so that the
// material tables are the shipped ones. Also the vertex-normal formula of the
// loader where test_scene_load does not cover it (unequal face areas).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <glm/geometric.hpp>

#include "scanshade/core/features.hpp"
#include "scanshade/core/illumination.hpp"
#include "scanshade/sim/mesh_build.hpp"
#include "scanshade/sim/quantise.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace {

using namespace scanshade;
constexpr core::features G = core::generic_rgb888;

vec3_q30 q30v(glm::dvec3 v) { return {sim::to_q30(v.x), sim::to_q30(v.y), sim::to_q30(v.z)}; }

struct lit {
  double c[3];
};

// The formula in double, per channel; V = (0, 0, 1) or towards the eye.
lit exact(const sim::scene_desc& d, const sim::material_desc& m, glm::dvec3 n, glm::dvec3 p) {
  lit out{};
  n = glm::normalize(n);
  const glm::dvec3 v = d.camera.local_viewer ? glm::normalize(-p) : glm::dvec3(0, 0, 1);
  for (int c = 0; c < 3; ++c) {
    double i = m.ka * d.ambient[c] * m.color[c];
    for (const auto& l : d.lights) {
      glm::dvec3 L;
      double att = 1.0;
      if (l.kind == sim::light_kind::directional) L = -glm::normalize(l.direction);
      else {
        const glm::dvec3 dv = l.position - p;
        const double dist = glm::length(dv);
        L = dv / dist;
        att = 1.0 / (l.attenuation[0] + l.attenuation[1] * dist + l.attenuation[2] * dist * dist);
      }
      const double nl = glm::dot(n, L);
      if (nl <= 0) continue;
      double s = 0;
      if (m.specular == sim::specular_model::phong) s = glm::dot(2.0 * nl * n - L, v);
      else s = glm::dot(n, glm::normalize(L + v));
      i += att * l.intensity[c] * (m.kd * m.color[c] * nl + m.ks * 255.0 * std::pow(std::max(0.0, s), m.shininess));
    }
    out.c[c] = std::min(i, 255.0);
  }
  return out;
}

sim::scene_desc base_scene() {
  sim::scene_desc d;
  d.path = "test";
  d.ambient = {0.0, 0.0, 0.0};
  return d;
}

sim::material_desc mat(glm::dvec3 color, double ka, double kd, double ks, double n, sim::specular_model model) {
  sim::material_desc m;
  m.name = "m";
  m.color = color;
  m.ka = ka;
  m.kd = kd;
  m.ks = ks;
  m.shininess = n;
  m.specular = model;
  return m;
}

sim::light_desc directional(glm::dvec3 travel, glm::dvec3 intensity = {1, 1, 1}) {
  sim::light_desc l;
  l.kind = sim::light_kind::directional;
  l.direction = travel;
  l.intensity = intensity;
  return l;
}

// The core's result, in 0..255 (Q16 / 65536).
lit core_lit(const sim::scene_desc& d, int material, glm::dvec3 n, glm::dvec3 p = {0, 0, 0}) {
  const sim::quantised_scene q(d);
  const core::scene& sc = q.scene();
  const std::int64_t pq[3] = {sim::to_q24(p.x), sim::to_q24(p.y), sim::to_q24(p.z)};
  const core::rgb_q16 r = core::illuminate<G>(sc, sc.polygon_lights, sc.light_count,
                                              sc.materials[static_cast<std::size_t>(material)], q30v(glm::normalize(n)), pq);
  return {{r.c[0] / 65536.0, r.c[1] / 65536.0, r.c[2] / 65536.0}};
}

// Hand-computed expectation; the tolerance is the fixed-point pipeline's own
// error, a small fraction of one LSB (measured below it).
constexpr double tol = 0.02;

TEST(Illumination, AmbientOnly) {
  sim::scene_desc d = base_scene();
  d.ambient = {0.4, 0.5, 1.0};
  d.materials.push_back(mat({200, 100, 50}, 0.5, 0.7, 0.4, 32, sim::specular_model::phong));
  const lit r = core_lit(d, 0, {0, 0, 1});
  EXPECT_NEAR(r.c[0], 40.0, tol);  // 0.5 * 0.4 * 200
  EXPECT_NEAR(r.c[1], 25.0, tol);  // 0.5 * 0.5 * 100
  EXPECT_NEAR(r.c[2], 25.0, tol);  // 0.5 * 1.0 * 50
}

TEST(Illumination, OneDirectionalLightDiffuse) {
  sim::scene_desc d = base_scene();
  d.ambient = {0.2, 0.2, 0.2};
  d.lights.push_back(directional({0, 0, -1}, {1.0, 0.5, 0.25}));  // travels along -z: L = +z
  d.materials.push_back(mat({200, 100, 40}, 1.0, 0.7, 0.0, 32, sim::specular_model::phong));
  const lit r = core_lit(d, 0, {0, 0, 1});
  EXPECT_NEAR(r.c[0], 40 + 140.0, tol);  // 0.2*200 + 0.7*200*1*1
  EXPECT_NEAR(r.c[1], 20 + 35.0, tol);   // 0.2*100 + 0.7*100*0.5
  EXPECT_NEAR(r.c[2], 8 + 7.0, tol);     // 0.2*40 + 0.7*40*0.25
  // N at 60 degrees from L: N.L = 0.5
  const lit t = core_lit(d, 0, {std::sin(M_PI / 3), 0, std::cos(M_PI / 3)});
  EXPECT_NEAR(t.c[0], 40 + 70.0, tol);
  // N.L = 0 and below: ambient only
  EXPECT_NEAR(core_lit(d, 0, {1, 0, 0}).c[0], 40.0, tol);
  EXPECT_NEAR(core_lit(d, 0, {0, 0.6, -0.8}).c[0], 40.0, tol);
}

TEST(Illumination, PhongSpecularAtShininess1_32_10000) {
  // N = V = +z, L at angle a from N: R.V = cos a, specular = ks 255 cos(a)^n
  for (double n : {1.0, 32.0, 10000.0}) {
    // angles where the specular term is well above 0 at this shininess
    const double a_max = n == 1.0 ? 1.2 : (n == 32.0 ? 0.4 : 0.03);
    for (int i = 0; i <= 10; ++i) {
      const double a = a_max * i / 10.0;
      sim::scene_desc d = base_scene();
      d.lights.push_back(directional({-std::sin(a), 0, -std::cos(a)}));
      d.materials.push_back(mat({100, 100, 100}, 0.0, 0.0, 0.8, n, sim::specular_model::phong));
      const double want = 0.8 * 255.0 * std::pow(std::cos(a), n);
      const lit r = core_lit(d, 0, {0, 0, 1});
      EXPECT_NEAR(r.c[0], want, tol) << "n " << n << " a " << a;
      EXPECT_NEAR(r.c[2], want, tol) << "n " << n << " a " << a;
    }
  }
  // the peak: L = N = V gives ks * 255 at any shininess
  sim::scene_desc d = base_scene();
  d.lights.push_back(directional({0, 0, -1}));
  d.materials.push_back(mat({0, 0, 0}, 0.0, 0.0, 1.0, 10000.0, sim::specular_model::phong));
  EXPECT_NEAR(core_lit(d, 0, {0, 0, 1}).c[0], 255.0, tol);
}

TEST(Illumination, BlinnSpecular) {
  // L at angle a from V = N: H halfway, N.H = cos(a / 2)
  for (double n : {1.0, 32.0, 10000.0}) {
    const double a_max = n == 1.0 ? 1.2 : (n == 32.0 ? 0.8 : 0.06);
    for (int i = 0; i <= 10; ++i) {
      const double a = a_max * i / 10.0;
      sim::scene_desc d = base_scene();
      d.lights.push_back(directional({-std::sin(a), 0, -std::cos(a)}));
      d.materials.push_back(mat({10, 10, 10}, 0.0, 0.5, 0.6, n, sim::specular_model::blinn));
      const double want = 0.5 * 10 * std::cos(a) + 0.6 * 255.0 * std::pow(std::cos(a / 2), n);
      EXPECT_NEAR(core_lit(d, 0, {0, 0, 1}).c[1], want, tol) << "n " << n << " a " << a;
    }
  }
}

TEST(Illumination, PointLightWithAttenuation) {
  sim::scene_desc d = base_scene();
  sim::light_desc l;
  l.kind = sim::light_kind::point;
  l.position = {0, 0, 2};
  l.intensity = {1, 1, 1};
  l.attenuation = {1.0, 0.5, 0.25};  // at d = 2: 1 / (1 + 1 + 1) = 1/3
  d.lights.push_back(l);
  d.materials.push_back(mat({240, 120, 60}, 0.0, 1.0, 0.0, 32, sim::specular_model::phong));
  const lit r = core_lit(d, 0, {0, 0, 1}, {0, 0, 0});
  EXPECT_NEAR(r.c[0], 80.0, tol);
  EXPECT_NEAR(r.c[1], 40.0, tol);
  EXPECT_NEAR(r.c[2], 20.0, tol);
  // surface point off-axis: d = sqrt(1 + 4), L = (−1, 0, 2)/d, N.L = 2/d
  const lit s = core_lit(d, 0, {0, 0, 1}, {1, 0, 0});
  const double dist = std::sqrt(5.0);
  EXPECT_NEAR(s.c[0], 240.0 * (2 / dist) / (1 + 0.5 * dist + 0.25 * 5), tol);
  // no attenuation given: f_att = 1
  d.lights[0].attenuation = {1.0, 0.0, 0.0};
  EXPECT_NEAR(core_lit(d, 0, {0, 0, 1}, {0, 0, 0}).c[0], 240.0, tol);
}

TEST(Illumination, SumsAboveFullScaleSaturateNeverWrap) {
  sim::scene_desc d = base_scene();
  d.ambient = {2.0, 2.0, 2.0};
  for (int i = 0; i < 8; ++i) d.lights.push_back(directional({0, 0, -1}, {8, 8, 8}));
  d.materials.push_back(mat({255, 255, 255}, 1.0, 1.0, 1.0, 1.0, sim::specular_model::phong));
  const lit r = core_lit(d, 0, {0, 0, 1});
  for (double c : r.c) EXPECT_EQ(c, 255.0);
  // ambient alone above full scale
  d.lights.clear();
  d.ambient = {60, 60, 60};
  for (double c : core_lit(d, 0, {0, 0, 1}).c) EXPECT_EQ(c, 255.0);
  // just above: 200 + 100 -> 255
  sim::scene_desc e = base_scene();
  e.ambient = {1, 1, 1};
  e.lights.push_back(directional({0, 0, -1}));
  e.materials.push_back(mat({200, 200, 200}, 1.0, 0.5, 0.0, 1.0, sim::specular_model::phong));
  for (double c : core_lit(e, 0, {0, 0, 1}).c) EXPECT_EQ(c, 255.0);
}

TEST(Illumination, NoSpecularWhereNDotLIsNotPositive) {
  // N.L < 0 while R.V = 2 (N.L)(N.V) - L.V would be near 1, and N.H > 0
  sim::scene_desc d = base_scene();
  d.lights.push_back(directional({0.1, 0, 0.995}));  // L = (-0.1, 0, -0.995)
  d.materials.push_back(mat({100, 100, 100}, 0.0, 0.5, 1.0, 1.0, sim::specular_model::phong));
  for (double c : core_lit(d, 0, {1, 0, 0}).c) EXPECT_EQ(c, 0.0);
  sim::scene_desc b = base_scene();
  b.lights.push_back(directional({-0.6, 0, 0.8}));  // L = (0.6, 0, -0.8): N.L = -0.8, N.H = 0.32
  b.materials.push_back(mat({100, 100, 100}, 0.0, 0.5, 1.0, 1.0, sim::specular_model::blinn));
  for (double c : core_lit(b, 0, {0, 0, 1}).c) EXPECT_EQ(c, 0.0);
  // N.L exactly 0
  sim::scene_desc z = base_scene();
  z.lights.push_back(directional({-1, 0, 0}));
  z.materials.push_back(mat({100, 100, 100}, 0.0, 0.5, 1.0, 1.0, sim::specular_model::phong));
  for (double c : core_lit(z, 0, {0, 0, 1}).c) EXPECT_EQ(c, 0.0);
}

TEST(Illumination, RandomScenesAgainstTheFormula) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  double worst = 0;
  for (int i = 0; i < 3000; ++i) {
    sim::scene_desc d = base_scene();
    d.ambient = {0.3 * pos(rng), 0.3 * pos(rng), 0.3 * pos(rng)};
    const int nl = 1 + static_cast<int>(rng() % 3u);
    for (int k = 0; k < nl; ++k) {
      sim::light_desc l;
      if (rng() % 2u) {
        l = directional({u(rng), u(rng), u(rng) - 0.5}, {0.5 * pos(rng), 0.5 * pos(rng), 0.5 * pos(rng)});
      } else {
        l.kind = sim::light_kind::point;
        l.position = {3 * u(rng), 3 * u(rng), 1 + 3 * pos(rng)};
        l.intensity = {0.6 * pos(rng), 0.6 * pos(rng), 0.6 * pos(rng)};
        l.attenuation = {0.5 + pos(rng), 0.3 * pos(rng), 0.1 * pos(rng)};
      }
      d.lights.push_back(l);
    }
    const double shin[] = {1, 4, 32, 100, 1000, 10000};
    d.materials.push_back(mat({255 * pos(rng), 255 * pos(rng), 255 * pos(rng)}, pos(rng), pos(rng), pos(rng), shin[rng() % 6u],
                              rng() % 2u ? sim::specular_model::phong : sim::specular_model::blinn));
    glm::dvec3 n(u(rng), u(rng), u(rng));
    if (glm::length(n) < 0.1) continue;
    n = glm::normalize(n);
    const glm::dvec3 p(u(rng), u(rng), -pos(rng));
    // what the core sees: the quantised unit normal
    const glm::dvec3 nq(sim::to_q30(n.x) / 1073741824.0, sim::to_q30(n.y) / 1073741824.0, sim::to_q30(n.z) / 1073741824.0);
    const lit want = exact(d, d.materials[0], nq, p), got = core_lit(d, 0, n, p);
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(got.c[c] - want.c[c]));
  }
  std::printf("illumination: max |core - formula| = %.4f LSB over random scenes\n", worst);
  EXPECT_LT(worst, 0.02);  // measured 0.0085; NUMERICS.md budgets 0.1 for the whole pipeline
}

// The directional terms (prepare_directional, illuminate_directional: a set
// without point lights and local viewer) are illuminate's integers, whatever
// the lights, the material and the normal; a set without colour too.
template <core::features F>
void directional_terms_equal_illuminate(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), pos(0, 1);
  int compared = 0;
  for (int i = 0; i < 2000; ++i) {
    sim::scene_desc d = base_scene();
    const double a = 0.4 * pos(rng);
    d.ambient = F.color ? glm::dvec3{0.4 * pos(rng), 0.4 * pos(rng), 0.4 * pos(rng)} : glm::dvec3{a, a, a};
    const int nl = static_cast<int>(rng() % 5u);  // none to four
    for (int k = 0; k < nl; ++k) {
      const double b = 0.8 * pos(rng);
      d.lights.push_back(directional({u(rng), u(rng), u(rng) - 0.5},
                                     F.color ? glm::dvec3{0.8 * pos(rng), 0.8 * pos(rng), 0.8 * pos(rng)} : glm::dvec3{b, b, b}));
    }
    const double shin[] = {1, 4, 32, 100, 1000, 10000};
    const double g = 255 * pos(rng);
    const sim::specular_model models[] = {sim::specular_model::phong, sim::specular_model::blinn};
    d.materials.push_back(mat(F.color ? glm::dvec3{255 * pos(rng), 255 * pos(rng), 255 * pos(rng)} : glm::dvec3{g, g, g},
                              pos(rng), 1.5 * pos(rng), rng() % 4u ? pos(rng) : 0.0, shin[rng() % 6u], models[rng() % 2u]));
    const sim::quantised_scene q(d);
    const core::scene& sc = q.scene();
    const core::material& m = sc.materials[0];
    core::directional_terms dt;
    ASSERT_TRUE(core::prepare_directional<F>(dt, sc.polygon_lights, sc.light_count, m));
    for (int j = 0; j < 20; ++j) {
      glm::dvec3 n(u(rng), u(rng), u(rng));
      if (glm::length(n) < 0.1) continue;
      const vec3_q30 nq = q30v(glm::normalize(n));
      const std::int64_t p[3] = {0, 0, 0};
      const core::rgb_q16 want = core::illuminate<F>(sc, sc.polygon_lights, sc.light_count, m, nq, p);
      const core::rgb_q16 got = core::illuminate_directional<F>(dt, nq);
      for (int c = 0; c < 3; ++c) ASSERT_EQ(got.c[c], want.c[c]) << "scene " << i << " normal " << j << " channel " << c;
      ++compared;
    }
  }
  EXPECT_GT(compared, 30000);
}

constexpr core::features directional_set = [] {
  core::features f = core::generic_rgb888;
  f.point = false;
  f.local_viewer = false;
  return f;
}();
constexpr core::features directional_grey_set = [] {
  core::features f = directional_set;
  f.color = false;
  return f;
}();

TEST(Illumination, DirectionalTermsAreIlluminatesIntegers) {
  directional_terms_equal_illuminate<directional_set>(7);
  directional_terms_equal_illuminate<directional_grey_set>(8);
}

TEST(Illumination, DirectionalTermsHoldALimitedNumberOfLights) {
  sim::scene_desc d = base_scene();
  for (std::uint32_t k = 0; k <= core::directional_max_lights; ++k) d.lights.push_back(directional({0, 0, -1}));
  d.materials.push_back(mat({200, 100, 50}, 0.1, 0.5, 0.5, 32, sim::specular_model::phong));
  const sim::quantised_scene q(d);
  const core::scene& sc = q.scene();
  core::directional_terms dt;
  EXPECT_FALSE(core::prepare_directional<directional_set>(dt, sc.polygon_lights, sc.light_count, sc.materials[0]));
  EXPECT_TRUE(core::prepare_directional<directional_set>(dt, sc.polygon_lights, core::directional_max_lights, sc.materials[0]));
}

// ---- vertex normals (the loader's formula) --------------------------------------------

TEST(VertexNormals, PlainSumOfUnitFaceNormalsNotAreaWeighted) {
  // A fold: one large and one small triangle share the edge (0,0,0)-(0,1,0).
  // N_v = (N_1 + N_2) / |N_1 + N_2|, each face counted once whatever its area.
  sim::polygon_soup s;
  s.positions = {{0, 0, 0}, {0, 1, 0}, {-10, 0, 0}, {0.1, 0.5, 0.1}};
  s.polygons = {{0, 1, 2}, {1, 0, 3}};
  const sim::mesh_desc m = sim::build_mesh(s, {180.0, false});
  ASSERT_EQ(m.faces.size(), 2u);
  const glm::dvec3 n1 = m.faces[0].normal, n2 = m.faces[1].normal;
  EXPECT_NEAR(glm::length(n1), 1.0, 1e-15);
  EXPECT_NEAR(glm::length(n2), 1.0, 1e-15);
  const glm::dvec3 want = glm::normalize(n1 + n2);
  int shared = 0;
  for (const auto& v : m.vertices) {
    if (v.position == glm::dvec3(0, 0, 0) || v.position == glm::dvec3(0, 1, 0)) {
      ++shared;
      EXPECT_NEAR(glm::length(v.normal - want), 0.0, 1e-12) << v.normal.x << " " << v.normal.y << " " << v.normal.z;
    }
  }
  EXPECT_EQ(shared, 2);
  // a corner with three faces, two of them coplanar: the plane counts twice
  sim::polygon_soup t;
  t.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, -1}};
  t.polygons = {{0, 1, 2}, {0, 2, 3}, {0, 4, 1}};
  const sim::mesh_desc mt = sim::build_mesh(t, {180.0, false});
  for (const auto& v : mt.vertices)
    if (v.position == glm::dvec3(0, 0, 0)) {
      const glm::dvec3 w = glm::normalize(2.0 * glm::dvec3(0, 0, 1) + glm::dvec3(0, 1, 0) * -1.0);
      EXPECT_NEAR(glm::length(v.normal - w), 0.0, 1e-12) << v.normal.x << " " << v.normal.y << " " << v.normal.z;
    }
}

}  // namespace
