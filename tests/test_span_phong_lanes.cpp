// Exact Phong eight pixels at a time (span_phong_lanes.hpp, on x86-64 with
// AVX2) against the scalar loop (span_lanes 1, what every other target
// runs): the blocks compute the scalar pixel's integers, so the bound is 0
// differing pixels and depth values. Example scenes that fit the blocks'
// set (directional lights, a viewer at infinity, no dither) in Phong mode,
// and fields of random lit triangles: normals spread far (squared lengths
// the blocks leave to the scalar loop), back faces, shininess 1 to 10,000
// under both specular models, grazing and dark lights, one to five lights
// (more than the directional terms hold), depth ties, spans clipped at both
// screen edges, and 0, 1 and 2 Newton steps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "scanshade/core/render.hpp"
#include "scanshade/core/span_phong_lanes.hpp"
#include "scanshade/sim/quantise.hpp"
#include "scanshade/sim/scene_desc.hpp"

#include "render_frame.hpp"

namespace core = scanshade::core;
namespace sim = scanshade::sim;
namespace fs = std::filesystem;

namespace {

using scanshade_test::differing;
using scanshade_test::frame_out;
using scanshade_test::render_frame;

template <int Lanes, int Newton>
constexpr core::features set_of() {
  core::features f;
  f.format = core::pixel_format::rgb565;
  f.point = false;
  f.local_viewer = false;
  f.dither = false;
  f.span_lanes = Lanes;
  f.renormalise_newton = Newton;
  return f;
}

#if defined(__AVX2__)
static_assert(core::lanes::phong_blocks<set_of<8, 2>(), 4>, "the eight-lane set takes the blocks");
#endif
static_assert(!core::lanes::phong_blocks<set_of<1, 2>(), 4>, "the scalar set does not");

template <int Newton>
void check(const sim::quantised_scene& q, std::uint64_t frame, const std::string& name) {
  const frame_out v8 = render_frame<set_of<8, Newton>()>(q, frame), v1 = render_frame<set_of<1, Newton>()>(q, frame);
  ASSERT_GT(v1.pixels_shaded, 0u) << name;
  EXPECT_EQ(differing(v8.color, v1.color), 0u) << name << ": eight lanes against the scalar loop";
  EXPECT_EQ(differing(v8.depth, v1.depth), 0u) << name << ": depth";
  EXPECT_EQ(v8.pixels_shaded, v1.pixels_shaded) << name;
}

// The scene's needs inside set_of's set (no point light, no local viewer, no dither)
bool fits(const sim::quantised_scene& q) {
  const core::features need = q.needed_features(core::pixel_format::rgb565);
  return !need.point && !need.local_viewer && !need.dither;
}

}  // namespace

TEST(SpanPhongLanes, ExampleScenesInPhongMatchTheScalarLoop) {
  std::vector<fs::path> files;
  for (const char* dir : {"scenes", "scenes/mcu", "tests/data/extreme"})
    for (const auto& e : fs::directory_iterator(fs::path(SCANSHADE_SOURCE_DIR) / dir))
      if (e.path().extension() == ".toml") files.push_back(e.path());
  files.push_back(fs::path(SCANSHADE_SOURCE_DIR) / "tests" / "data" / "bench-sphere-quads.toml");
  int compared = 0;
  for (const fs::path& file : files) {
    sim::scene_desc d = sim::load_scene(file.string());
    sim::override_shading(d, sim::shading_mode::phong);
    d.render.phong_tolerance = 0.0;
    const sim::quantised_scene q(d);
    if (!fits(q)) continue;
    ++compared;
    for (const std::uint64_t frame : {0ull, 45ull, 1000ull}) check<2>(q, frame, file.stem().string() + " frame " + std::to_string(frame));
  }
  std::printf("[ measured ] %d of %zu scenes fit the blocks' set and were compared\n", compared, files.size());
  EXPECT_GE(compared, 6);
}

// Fast Phong's blocks (span_phong_fast.hpp: fast_block_lanes) against its
// scalar loop: the same pixels, at several tolerances (which move triangles
// between the whole-triangle form, the per-span form and the exact path)
TEST(SpanPhongLanes, ExampleScenesInFastPhongMatchTheScalarLoop) {
#if defined(__AVX2__)
  static_assert(core::detail::fast_phong_blocks<set_of<8, 2>()>, "the eight-lane set takes the fast blocks");
#endif
  static_assert(!core::detail::fast_phong_blocks<set_of<1, 2>()>, "the scalar set does not");
  std::vector<fs::path> files;
  for (const char* dir : {"scenes", "scenes/mcu", "tests/data/extreme"})
    for (const auto& e : fs::directory_iterator(fs::path(SCANSHADE_SOURCE_DIR) / dir))
      if (e.path().extension() == ".toml") files.push_back(e.path());
  int compared = 0;
  for (const fs::path& file : files) {
    sim::scene_desc d = sim::load_scene(file.string());
    sim::override_shading(d, sim::shading_mode::phong);
    for (const double tolerance : {1.0, 4.0}) {
      d.render.phong_tolerance = tolerance;
      const sim::quantised_scene q(d);
      if (!fits(q)) continue;
      ++compared;
      for (const std::uint64_t frame : {0ull, 45ull})
        check<2>(q, frame, file.stem().string() + " tolerance " + std::to_string(tolerance) + " frame " + std::to_string(frame));
    }
  }
  std::printf("[ measured ] %d scene x tolerance cases compared\n", compared);
  EXPECT_GE(compared, 12);
}

namespace {

sim::scene_desc random_field(std::mt19937& rng, int field) {
  std::uniform_real_distribution<double> xs(-30.0, 90.0), ys(-6.0, 40.0), zs(0.0, 1.0), u(-1.0, 1.0);
  sim::scene_desc d;
  d.path = "random";
  d.output.width = 57 + field % 9;  // rows that end mid-block and on a block
  d.output.height = 34;
  d.ambient = glm::dvec3(0.05 * (field % 5));
  const double shininess[] = {1.0, 4.0, 32.0, 200.0, 1000.0, 10000.0};
  for (int m = 0; m < 6; ++m) {
    sim::material_desc md;
    md.name = "m" + std::to_string(m);
    md.color = {255.0 * (0.3 + 0.7 * (m % 2)), 180.0, 255.0 * (m % 3) / 2.0};
    md.ka = 0.3;
    md.kd = m == 5 ? 1.0 : 0.6;
    md.ks = m == 0 ? 0.0 : (m == 5 ? 1.0 : 0.5);
    md.shininess = shininess[(m + field) % 6];
    md.specular = (m + field) % 2 == 0 ? sim::specular_model::phong : sim::specular_model::blinn;
    d.materials.push_back(md);
  }
  const int lights = 1 + field % 5;  // five: more than the directional terms hold
  for (int l = 0; l < lights; ++l) {
    sim::light_desc ld;
    ld.kind = sim::light_kind::directional;
    // some grazing (z near 0), some from behind the surfaces
    ld.direction = glm::normalize(glm::dvec3(u(rng), u(rng), l % 3 == 2 ? 0.05 * u(rng) : -std::abs(u(rng)) - 0.2));
    ld.intensity = glm::dvec3(0.9 / lights + 0.3);
    d.lights.push_back(ld);
  }
  for (int i = 0; i < 50; ++i) {
    sim::screen_polygon_desc p;
    p.shading = sim::shading_mode::phong;
    p.lit = true;
    p.material = i % 6;
    p.source = "random " + std::to_string(i);
    const double z = i % 7 == 0 ? 0.5 : zs(rng);  // some equal depths: ties keep the first drawn
    // normals near one direction, or spread far (nearly opposite: short interpolated normals)
    const glm::dvec3 base = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng) + 0.5));
    const double spread = i % 4 == 0 ? 1.8 : 0.4;
    glm::dvec3 sum(0.0);
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 n = glm::normalize(base + spread * glm::dvec3(u(rng), u(rng), u(rng)));
      p.vertices.push_back({xs(rng), ys(rng), i % 7 == 0 ? z : zs(rng), glm::dvec3(0.0), n});
      sum += n;
    }
    p.flat_normal = glm::length(sum) > 1e-9 ? glm::normalize(sum) : p.vertices[0].normal;
    d.polygons.push_back(p);
  }
  return d;
}

}  // namespace

TEST(SpanPhongLanes, RandomLitTrianglesMatchTheScalarLoop) {
  std::mt19937 rng(8);
  for (int field = 0; field < 45; ++field) {
    const sim::quantised_scene q(random_field(rng, field));
    ASSERT_TRUE(fits(q));
    const std::string name = "random field " + std::to_string(field);
    switch (field % 3) {
      case 0: check<2>(q, 0, name); break;
      case 1: check<1>(q, 0, name + " (1 Newton step)"); break;
      default: check<0>(q, 0, name + " (no Newton step)"); break;
    }
  }
}

TEST(SpanPhongLanes, RandomLitTrianglesInFastPhongMatchTheScalarLoop) {
  std::mt19937 rng(11);
  for (int field = 0; field < 30; ++field) {
    sim::scene_desc d = random_field(rng, field);
    d.render.phong_tolerance = field % 2 == 0 ? 1.0 : 8.0;
    const sim::quantised_scene q(d);
    ASSERT_TRUE(fits(q));
    check<2>(q, 0, "random field " + std::to_string(field) + " (fast Phong)");
  }
}

// The blocks' intensities themselves (Q16, before the rounding to 8 bits,
// which would hide a difference of a few units) against the scalar pixel's
// (phong_unit_normal, then illuminate_directional), lane by lane, for every
// material of random fields and random normals' planes: near unit normals,
// normals spread far (short and long interpolated normals: some blocks left
// to the scalar loop), back faces.
TEST(SpanPhongLanes, BlockIntensitiesAreTheScalarPixelsIntensities) {
#if defined(__AVX2__)
  constexpr core::features F = set_of<8, 2>();
  std::mt19937 rng(30);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uint64_t lanes_compared = 0, blocks_left = 0, lit_lanes = 0;
  for (int field = 0; field < 12; ++field) {
    const sim::quantised_scene q(random_field(rng, field));
    const core::scene& sc = q.scene();
    for (std::uint32_t mi = 0; mi < sc.material_count; ++mi) {
      core::directional_terms dt{};
      if (!core::prepare_directional<F>(dt, sc.polygon_lights, sc.light_count, sc.materials[mi])) continue;  // five lights
      for (int trial = 0; trial < 400; ++trial) {
        // a unit normal (Q46), a step per pixel up to a tenth of a unit (or, now and then, half a unit)
        const glm::dvec3 n0 = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
        const double reach = trial % 10 == 0 ? 0.5 : 0.1;
        const double q46 = std::ldexp(1.0, 46);
        std::int64_t n[3], dn[3];
        for (int k = 0; k < 3; ++k) {
          n[k] = static_cast<std::int64_t>(std::llround(n0[k] * q46));
          dn[k] = static_cast<std::int64_t>(std::llround(reach * u(rng) * q46));
        }
        const int sign = trial % 3 == 0 ? -1 : 1;
        // the eight pixels' normals as phong_span queues them: the planes at x + i rounded to Q30
        auto lanes_of = [&](int k) {
          auto at = [&](int i) { return core::detail::phong_q30(n[k] + i * dn[k]); };
          return core::lanes::i32x8{at(0), at(1), at(2), at(3), at(4), at(5), at(6), at(7)};
        };
        const core::lanes::i32x8 m[1][3] = {{lanes_of(0), lanes_of(1), lanes_of(2)}};
        core::lanes::i32x8 acc1[1][3];
        if (!core::lanes::shade_normals<F, 1>(acc1, m, sign, dt)) {
          ++blocks_left;
          continue;
        }
        for (int i = 0; i < core::lanes::width; ++i) {
          const std::int64_t ni[3] = {n[0] + i * dn[0], n[1] + i * dn[1], n[2] + i * dn[2]};
          const core::rgb_q16 c = core::illuminate_directional<F>(dt, core::detail::phong_unit_normal<F>(ni, sign));
          for (int ch = 0; ch < 3; ++ch) ASSERT_EQ(acc1[0][ch][i], c.c[ch]) << "field " << field << " material " << mi << " trial " << trial << " lane " << i << " channel " << ch;
          lit_lanes += c.c[0] != dt.ambient[0] ? 1 : 0;
          ++lanes_compared;
        }
      }
    }
  }
  std::printf("[ measured ] %llu lanes equal (%llu lit), %llu blocks left to the scalar loop\n",
              static_cast<unsigned long long>(lanes_compared), static_cast<unsigned long long>(lit_lanes),
              static_cast<unsigned long long>(blocks_left));
  EXPECT_GT(lanes_compared, 100000u);
  EXPECT_GT(lit_lanes, lanes_compared / 4);
  EXPECT_GT(blocks_left, 0u);
#else
  GTEST_SKIP() << "no AVX2: the scalar loop draws every Phong pixel";
#endif
}

// The queue itself (raster.hpp: flush_phong_queue): one to sixteen queued
// pixels (one block or two side by side), each written where its pointer says with the scalar pixel's value
// (phong_unit_normal, illuminate_directional, rounding and packing), front
// and back faces, normals near unit length (eight lanes at once) and short
// or long ones (the lanes decline: one pixel at a time); the pixels not
// queued are left as they were.
TEST(SpanPhongLanes, QueuedPixelsAreTheScalarPixels) {
#if defined(__AVX2__)
  constexpr core::features F = set_of<8, 2>();
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr int capacity = core::lanes::phong_queue::capacity;
  std::uniform_int_distribution<int> count_of(1, capacity);
  std::uint64_t pixels = 0, declined = 0, back = 0;
  for (int field = 0; field < 6; ++field) {
    const sim::quantised_scene q(random_field(rng, field));
    const core::scene& sc = q.scene();
    for (std::uint32_t mi = 0; mi < sc.material_count; ++mi) {
      core::directional_terms dt{};
      if (!core::prepare_directional<F>(dt, sc.polygon_lights, sc.light_count, sc.materials[mi])) continue;
      for (int trial = 0; trial < 200; ++trial) {
        std::uint16_t row[3 * capacity];
        for (std::uint16_t& p : row) p = 0xbeef;
        core::lanes::phong_queue queue;
        queue.d = &dt;
        queue.sign = trial % 2 == 0 ? -1 : 1;
        back += queue.sign < 0 ? 1 : 0;
        const int count = count_of(rng);
        // lengths near 1, or (a trial in five) from 0.5 to 2.5: outside what the lanes take
        const double length = trial % 5 == 0 ? 0.5 + 2.0 * (u(rng) + 1.0) / 2.0 : 1.0 + 0.01 * u(rng);
        const double q46 = std::ldexp(1.0, 46);
        std::int64_t n[capacity][3];
        for (int i = 0; i < count; ++i) {
          const glm::dvec3 v = length * glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
          for (int k = 0; k < 3; ++k) {
            n[i][k] = static_cast<std::int64_t>(std::llround(v[k] * q46));
            queue.n[k][i] = n[i][k];
          }
          queue.at[i] = row + 3 * i;  // every third pixel
          ++queue.count;
        }
        // (a flush declines where a block of its pixels, padded with the first, is out of the lanes' range)
        bool lanes_take = true;
        for (int j = 0; j * core::lanes::width < count; ++j) {
          const auto lanes_of = [&](int k) {
            auto at = [&](int i) { return core::detail::phong_q30(queue.n[k][j * 8 + i < count ? j * 8 + i : 0]); };
            return core::lanes::i32x8{at(0), at(1), at(2), at(3), at(4), at(5), at(6), at(7)};
          };
          const core::lanes::i32x8 m[1][3] = {{lanes_of(0), lanes_of(1), lanes_of(2)}};
          core::lanes::i32x8 acc[1][3];
          lanes_take = lanes_take && core::lanes::shade_normals<F, 1>(acc, m, queue.sign, dt);
        }
        declined += lanes_take ? 0 : 1;
        core::detail::flush_phong_queue<F>(queue);
        ASSERT_EQ(queue.count, 0);
        for (int x = 0; x < 3 * capacity; ++x) {
          const int i = x / 3;
          if (x % 3 != 0 || i >= count) {
            ASSERT_EQ(row[x], 0xbeef) << "a pixel not queued was written";
            continue;
          }
          const core::rgb_q16 c = core::illuminate_directional<F>(dt, core::detail::phong_unit_normal<F>(n[i], queue.sign));
          int r, g, b;
          core::detail::phong_rgb(c, r, g, b);
          ASSERT_EQ(row[x], core::target_order<F>(core::pack_rgb565(r, g, b)))
              << "field " << field << " material " << mi << " trial " << trial << " pixel " << i << " of " << count;
          ++pixels;
        }
      }
    }
  }
  std::printf("[ measured ] %llu queued pixels equal, %llu of the flushes one pixel at a time, %llu of back faces\n",
              static_cast<unsigned long long>(pixels), static_cast<unsigned long long>(declined),
              static_cast<unsigned long long>(back));
  EXPECT_GT(pixels, 10000u);
  EXPECT_GT(declined, 100u);
  EXPECT_GT(back, 1000u);
#else
  GTEST_SKIP() << "no AVX2: the scalar loop draws every Phong pixel";
#endif
}
