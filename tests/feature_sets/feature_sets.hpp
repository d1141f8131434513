// The feature sets whose code the symbol test (test_feature_kernels) and the
// Cortex-M0+ size measurement (scripts/mcu-core-size.sh) compile: one
// shading mode each, directional lights, RGB565 with depth test, no dither,
// no screen polygons, single-sided objects scaled uniformly; polygons of
// any vertex count and clipping, unless triangles() says otherwise.
#pragma once

#include "scanshade/core/features.hpp"

namespace scanshade::feature_sets {

constexpr core::features none_of_them = [] {
  core::features f;
  f.flat = f.gouraud = f.phong = false;
  f.specular = f.blinn = f.phong_specular = false;
  f.directional = true;
  f.point = false;
  f.local_viewer = false;
  f.color = true;
  f.depth_test = true;
  f.dither = false;
  f.screen_polygons = false;
  f.two_sided = false;
  f.non_uniform_scale = false;
  f.fast_phong = false;
  f.format = core::pixel_format::rgb565;
  return f;
}();

constexpr core::features flat_only = [] {
  core::features f = none_of_them;
  f.flat = true;
  return f;
}();

constexpr core::features gouraud_only = [] {
  core::features f = none_of_them;
  f.gouraud = true;
  return f;
}();

// Phong with a Blinn highlight (N.H): the specular term is what Phong is for.
constexpr core::features phong_blinn = [] {
  core::features f = none_of_them;
  f.phong = true;
  f.specular = f.blinn = true;
  return f;
}();

// Triangles that no frame clips (a triangulated mesh well inside the view, as
// the scene loader proves it): no n-gon set-up, no ear cutting, no clipper.
constexpr core::features triangles(core::features f) {
  f.clipping = false;
  f.polygon_vertices = 3;
  return f;
}
constexpr core::features flat_triangles = triangles(flat_only);
constexpr core::features gouraud_triangles = triangles(gouraud_only);
// Flat triangles without the depth test (one convex object, [render]
// depth_test = false): no plane to set up, so no convex walk either.
constexpr core::features flat_triangles_no_depth = [] {
  core::features f = flat_triangles;
  f.depth_test = false;
  return f;
}();

}  // namespace scanshade::feature_sets
