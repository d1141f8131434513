// The vertex stage (core/vertex.hpp): rotation matrices from exact integer
// angles against double, renormalisation, poses at huge frame numbers, the
// winding sign of snapped polygons, the rows a polygon may cover, near-plane
// clipping and the perspective projection with snapping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "scanshade/core/vertex.hpp"

namespace {

using namespace scanshade;
using namespace scanshade::core;
constexpr double two30 = 1073741824.0;

void rot_double(double ax, double ay, double az, double m[3][3]) {
  const double cx = std::cos(ax), sx = std::sin(ax), cy = std::cos(ay), sy = std::sin(ay), cz = std::cos(az), sz = std::sin(az);
  const double rx[3][3] = {{1, 0, 0}, {0, cx, -sx}, {0, sx, cx}};
  const double ry[3][3] = {{cy, 0, sy}, {0, 1, 0}, {-sy, 0, cy}};
  const double rz[3][3] = {{cz, -sz, 0}, {sz, cz, 0}, {0, 0, 1}};
  double t[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      t[i][j] = 0;
      for (int k = 0; k < 3; ++k) t[i][j] += ry[i][k] * rx[k][j];
    }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      m[i][j] = 0;
      for (int k = 0; k < 3; ++k) m[i][j] += rz[i][k] * t[k][j];
    }
}

TEST(Vertex, RotationAboutXThenYThenZ) {
  std::mt19937_64 rng(41);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto a = static_cast<std::int64_t>(rng() % 720'000'000) - 360'000'000;
    const auto b = static_cast<std::int64_t>(rng() % 720'000'000) - 360'000'000;
    const auto c = static_cast<std::int64_t>(rng() % 720'000'000) - 360'000'000;
    const mat3_q30 r = rotation_xyz(a, b, c);
    double m[3][3];
    rot_double(static_cast<double>(a) * M_PI / 180e6, static_cast<double>(b) * M_PI / 180e6, static_cast<double>(c) * M_PI / 180e6, m);
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) worst = std::max(worst, std::fabs(r.m[p][q] / two30 - m[p][q]));
  }
  std::printf("rotation_xyz: max entry error %.3g (%.1f LSB of Q30)\n", worst, worst * two30);
  EXPECT_LT(worst, 3.5e-9);  // measured 2.54e-9
  // 90 degrees about y takes +z to +x
  const mat3_q30 y90 = rotation_xyz(0, 90'000'000, 0);
  const vec3_q30 v = mat_apply(y90, vec3_q30{0, 0, q30_one});
  EXPECT_NEAR(v.x, q30_one, 4);
  EXPECT_NEAR(v.y, 0, 4);
  EXPECT_NEAR(v.z, 0, 4);
}

TEST(Vertex, RenormaliseGivesUnitVectors) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_len = 0, worst_dir = 0;
  for (int i = 0; i < 50000; ++i) {
    double x = u(rng), y = u(rng), z = u(rng);
    const double l = std::sqrt(x * x + y * y + z * z);
    if (l < 0.3 || l > 1.0) continue;  // what a non-uniform scale leaves: lengths in (0, 1]
    const vec3_q30 v{static_cast<std::int32_t>(std::lround(x * two30)), static_cast<std::int32_t>(std::lround(y * two30)),
                     static_cast<std::int32_t>(std::lround(z * two30))};
    const vec3_q30 n = renormalise(v);
    const double nx = n.x / two30, ny = n.y / two30, nz = n.z / two30;
    worst_len = std::max(worst_len, std::fabs(std::sqrt(nx * nx + ny * ny + nz * nz) - 1.0));
    const double vx = v.x / two30, vy = v.y / two30, vz = v.z / two30, vl = std::sqrt(vx * vx + vy * vy + vz * vz);
    worst_dir = std::max({worst_dir, std::fabs(nx - vx / vl), std::fabs(ny - vy / vl), std::fabs(nz - vz / vl)});
  }
  std::printf("renormalise: max | |n| - 1 | %.3g, max component error %.3g\n", worst_len, worst_dir);
  EXPECT_LT(worst_len, 3.5e-9);  // measured 2.43e-9
  EXPECT_LT(worst_dir, 3.5e-9);  // measured 2.13e-9
  const vec3_q30 zero = renormalise(vec3_q30{0, 0, 0});
  EXPECT_EQ(zero.x, 0);
  EXPECT_EQ(zero.z, 0);
}

TEST(Vertex, PoseAtHugeFramesIsExact) {
  scene sc{};
  for (int i = 0; i < 3; ++i) sc.cam.view[i][i] = q30_one;
  object ob{};
  ob.rotate_udeg[0] = 17'000'000;
  ob.spin_udeg[1] = 1'000'000;      // 1 degree per frame: period 360 frames
  ob.spin_udeg[2] = 3'000'000;      // 3 degrees: period 120
  for (int i = 0; i < 3; ++i) { ob.scale[i] = q30_one; ob.normal_scale[i] = q30_one; }
  ob.uniform_scale = true;
  for (std::uint64_t k : {0ull, 7ull, 359ull}) {
    const object_pose a = pose_at_frame(sc, ob, k);
    for (std::uint64_t big : {360ull * 1000, 360ull * 123456789, 360ull * 51'000'000'000'000'000ull}) {
      const object_pose b = pose_at_frame(sc, ob, k + big);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) ASSERT_EQ(a.position.m[i][j], b.position.m[i][j]) << "frame " << k + big;
    }
  }
}

screen_vertex at(std::int32_t x, std::int32_t y) {
  screen_vertex v{};
  v.x = x;
  v.y = y;
  return v;
}

TEST(Vertex, SignedAreaAndRows) {
  // y down: (0,0) (0,160) (160,0) runs counter-clockwise as seen: a front face, < 0
  const screen_vertex ccw[3] = {at(0, 0), at(0, 160), at(160, 0)};
  EXPECT_LT(signed_area2(ccw, 3), 0);
  EXPECT_EQ(signed_area2(ccw, 3), -2 * (160 * 160 / 2));
  const screen_vertex cw[3] = {at(0, 0), at(160, 0), at(0, 160)};
  EXPECT_GT(signed_area2(cw, 3), 0);
  const screen_vertex line[3] = {at(0, 0), at(16, 16), at(32, 32)};
  EXPECT_EQ(signed_area2(line, 3), 0);
  // rows whose sample line 16 j + 8 lies in [y_min, y_max)
  std::int32_t r0 = 0, r1 = 0;
  const screen_vertex a[3] = {at(0, 8), at(50, 8 + 48), at(10, 30)};  // y from 8 (row 0's centre) to 56 (row 3's)
  polygon_rows(a, 3, r0, r1);
  EXPECT_EQ(r0, 0);
  EXPECT_EQ(r1, 2);
  const screen_vertex b[3] = {at(0, -23), at(50, 9), at(10, 0)};  // -23 .. 9: rows -1 (-8) and 0 (8)
  polygon_rows(b, 3, r0, r1);
  EXPECT_EQ(r0, -1);
  EXPECT_EQ(r1, 0);
  const screen_vertex c[3] = {at(0, 9), at(50, 24), at(10, 20)};  // between centres 8 and 24: no row
  polygon_rows(c, 3, r0, r1);
  EXPECT_GT(r0, r1);
}

camera test_camera() {
  camera cam{};
  cam.perspective = true;
  cam.centre_x = 120 * subpixel_one;
  cam.centre_y = 120 * subpixel_one;
  cam.scale_q8 = 100 * 256;  // 100 px per unit at w = 1
  cam.near_q24 = std::int64_t{1} << 23;  // 0.5
  cam.far_q24 = std::int64_t{100} << 24;
  const double zf = static_cast<double>(depth_far_raw), n = 0.5, f = 100;
  cam.depth_k1 = std::llround(f / (f - n) * zf);
  cam.depth_k2 = std::llround(f * n / (f - n) * zf * 16777216.0);
  return cam;
}

TEST(Vertex, ProjectAndSnap) {
  const camera cam = test_camera();
  std::int64_t p[3] = {0, 0, -(std::int64_t{2} << 24)};
  std::int32_t x = 0, y = 0;
  std::uint32_t z = 0;
  project_snap(cam, p, x, y, z);
  EXPECT_EQ(x, 120 * 16);
  EXPECT_EQ(y, 120 * 16);
  // (0.5, 0.25) at w = 2: 25 px right, 12.5 px up
  p[0] = std::int64_t{1} << 23;
  p[1] = std::int64_t{1} << 22;
  project_snap(cam, p, x, y, z);
  EXPECT_EQ(x, (120 + 25) * 16);
  EXPECT_EQ(y, 120 * 16 - 200);
  // depth: 0 at the near plane, rising towards far
  std::int64_t pn[3] = {0, 0, -cam.near_q24};
  project_snap(cam, pn, x, y, z);
  EXPECT_LE(z, 2u);
  std::int64_t pf[3] = {0, 0, -cam.far_q24};
  project_snap(cam, pf, x, y, z);
  EXPECT_NEAR(static_cast<double>(z), static_cast<double>(depth_far_raw), 2.0);
}

// The crossing's t is rounded to nearest whichever way the edge runs (in to
// out or out to in). A vertex outside at 0 and inside at 2^30 in one channel
// reads t back from the clip vertex. Before the fix the out-to-in edges
// divided by a negative denominator: one Q30 unit low on x86-64, and t = 0 (the
// clip vertex left outside the plane) in the portable 128-bit path of 32-bit
// targets.
TEST(Vertex, ClipCrossingRoundsToNearestBothWays) {
  const camera cam = test_camera();
  const std::int64_t one = std::int64_t{1} << 24;
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> zd(-8 * one, -cam.near_q24 - 1);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    clip_vertex v[max_polygon_vertices]{}, scratch[max_polygon_vertices]{};
    const std::int64_t pts[3][3] = {{0, 0, cam.near_q24 / 2 + (trial % 97) * 1009}, {one / 8, 0, zd(rng)},
                                    {-one / 8, one / 8, zd(rng)}};
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) v[i].p[k] = pts[i][k];
      v[i].rgb[0] = i == 0 ? 0 : (1 << 30);
    }
    const std::int64_t d0 = clip_distance(cam, v[0].p).d[0];
    ASSERT_LT(d0, 0);
    const std::uint32_t n = clip_polygon(cam, v, 3, scratch, 1u);
    ASSERT_EQ(n, 4u);
    for (std::uint32_t i = 0; i < n; ++i) {
      if (v[i].source != no_source) continue;
      // which inside vertex the crossing lies towards: the one with the same x sign
      const int j = v[i].p[0] > 0 ? 1 : 2;
      const std::int64_t dj = clip_distance(cam, pts[j]).d[0];
      const double exact = std::ldexp(1.0, 30) * static_cast<double>(-d0) / static_cast<double>(dj - d0);
      EXPECT_LE(std::fabs(v[i].rgb[0] - exact), 0.5 + 1e-6) << "trial " << trial << " vertex " << i;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4000);
}

TEST(Vertex, NearPlaneClipping) {
  const camera cam = test_camera();
  // a triangle with one vertex behind the eye and two in front
  clip_vertex v[max_polygon_vertices]{}, scratch[max_polygon_vertices]{};
  const std::int64_t one = std::int64_t{1} << 24;
  const std::int64_t pts[3][3] = {{0, 0, one}, {one, 0, -3 * one}, {-one, one, -3 * one}};
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) v[i].p[k] = pts[i][k];
    v[i].rgb[0] = (i == 0 ? 255 : 0) << 16;
  }
  std::uint8_t any = 0;
  for (int i = 0; i < 3; ++i) any = static_cast<std::uint8_t>(any | outside_mask(clip_distance(cam, v[i].p)));
  ASSERT_EQ(any & 1u, 1u);
  const std::uint32_t n = clip_polygon(cam, v, 3, scratch, any);
  ASSERT_EQ(n, 4u);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::int64_t w = -v[i].p[2];
    EXPECT_GE(w, cam.near_q24 - 2) << i;  // every vertex at or in front of the near plane (rounding of t)
    EXPECT_GE(v[i].rgb[0], 0);
  }
  // the clip vertices sit on the near plane, where t = (1 - 0.5) / (1 + 3) along z
  int on_plane = 0;
  for (std::uint32_t i = 0; i < n; ++i)
    if (std::llabs(-v[i].p[2] - cam.near_q24) <= 2) {
      ++on_plane;
      EXPECT_EQ(v[i].source, no_source);
      EXPECT_NEAR(v[i].rgb[0] / 65536.0, 255.0 * (1 - 0.375), 1e-3);  // intensity along the clipped edge
    }
  EXPECT_EQ(on_plane, 2);
}

}  // namespace
