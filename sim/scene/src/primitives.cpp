// Primitive meshes as polygons: quads where the surface allows them (UV
// sphere and torus quads are isosceles trapezoids, so planar), triangles at
// the sphere's poles, one n-gon per cylinder cap.
#include "scanshade/sim/primitives.hpp"

#include <cmath>
#include <numbers>

namespace scanshade::sim {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

std::uint32_t u32(int v) { return static_cast<std::uint32_t>(v); }
double angle(int i, int n, double full) { return full * static_cast<double>(i) / static_cast<double>(n); }

}  // namespace

polygon_soup make_sphere(const sphere_params& p) {
  // Poles on the y axis; ring j (1..rings-1) at polar angle pi*j/rings.
  polygon_soup s;
  const int S = p.segments, R = p.rings;
  s.positions.push_back({0.0, p.radius, 0.0});  // north pole
  for (int j = 1; j < R; ++j) {
    const double theta = angle(j, R, std::numbers::pi);
    for (int i = 0; i < S; ++i) {
      const double phi = angle(i, S, two_pi);
      s.positions.push_back({p.radius * std::sin(theta) * std::sin(phi), p.radius * std::cos(theta),
                             p.radius * std::sin(theta) * std::cos(phi)});
    }
  }
  const auto south = u32(static_cast<int>(s.positions.size()));
  s.positions.push_back({0.0, -p.radius, 0.0});
  auto ring = [&](int j, int i) { return u32(1 + (j - 1) * S + (i % S)); };
  for (int i = 0; i < S; ++i) s.polygons.push_back({0, ring(1, i), ring(1, i + 1)});
  for (int j = 1; j + 1 < R; ++j) {
    for (int i = 0; i < S; ++i) {
      s.polygons.push_back({ring(j, i), ring(j + 1, i), ring(j + 1, i + 1), ring(j, i + 1)});
    }
  }
  for (int i = 0; i < S; ++i) s.polygons.push_back({ring(R - 1, i), south, ring(R - 1, i + 1)});
  return s;
}

polygon_soup make_cube(const cube_params& p) {
  polygon_soup s;
  const double h = 0.5 * p.size;
  // Corner k has x, y, z = +h where bit 0, 1, 2 of k is set.
  for (int k = 0; k < 8; ++k) s.positions.push_back({k & 1 ? h : -h, k & 2 ? h : -h, k & 4 ? h : -h});
  for (int axis = 0; axis < 3; ++axis) {
    const int a = 1 << axis, u = 1 << ((axis + 1) % 3), v = 1 << ((axis + 2) % 3);
    // +axis face: corners -u-v, +u-v, +u+v, -u+v turn about u x v = +axis.
    s.polygons.push_back({u32(a), u32(a | u), u32(a | u | v), u32(a | v)});
    s.polygons.push_back({0u, u32(v), u32(u | v), u32(u)});
  }
  return s;
}

polygon_soup make_torus(const torus_params& p) {
  polygon_soup s;
  const int S = p.segments, R = p.rings;
  for (int i = 0; i < S; ++i) {
    const double u = angle(i, S, two_pi);
    for (int j = 0; j < R; ++j) {
      const double v = angle(j, R, two_pi);
      const double rad = p.major_radius + p.minor_radius * std::cos(v);
      s.positions.push_back({rad * std::sin(u), p.minor_radius * std::sin(v), rad * std::cos(u)});
    }
  }
  auto at = [&](int i, int j) { return u32((i % S) * R + (j % R)); };
  for (int i = 0; i < S; ++i) {
    for (int j = 0; j < R; ++j) s.polygons.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
  }
  return s;
}

polygon_soup make_cylinder(const cylinder_params& p) {
  polygon_soup s;
  const int S = p.segments;
  for (int i = 0; i < S; ++i) {
    const double u = angle(i, S, two_pi);
    s.positions.push_back({p.radius * std::sin(u), -0.5 * p.height, p.radius * std::cos(u)});
    s.positions.push_back({p.radius * std::sin(u), 0.5 * p.height, p.radius * std::cos(u)});
  }
  auto bottom = [&](int i) { return u32(2 * (i % S)); };
  auto top = [&](int i) { return u32(2 * (i % S) + 1); };
  for (int i = 0; i < S; ++i) s.polygons.push_back({bottom(i), bottom(i + 1), top(i + 1), top(i)});
  if (p.capped) {
    std::vector<std::uint32_t> up, down;
    for (int i = 0; i < S; ++i) {
      up.push_back(top(i));
      down.push_back(bottom(S - 1 - i));
    }
    s.polygons.push_back(std::move(up));
    s.polygons.push_back(std::move(down));
  }
  return s;
}

polygon_soup make_plane(const plane_params& p) {
  polygon_soup s;
  const int n = p.subdivisions;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      s.positions.push_back({p.size * (angle(i, n, 1.0) - 0.5), 0.0, p.size * (angle(j, n, 1.0) - 0.5)});
    }
  }
  auto at = [&](int i, int j) { return u32(i * (n + 1) + j); };
  // +z then +x turns about +y.
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) s.polygons.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)});
  }
  return s;
}

}  // namespace scanshade::sim
