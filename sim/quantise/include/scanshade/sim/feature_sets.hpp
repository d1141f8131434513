// The core instantiations the host programs build: the generic feature set
// and four specialised ones, and the rule that picks the smallest one that
// covers what a scene needs (quantised_scene::needed_features). Shared by the
// host facade (frame_renderer) and the firmware.
#pragma once

#include "scanshade/core/features.hpp"

namespace scanshade::sim::feature_sets {

// Features with a numeric configuration and format applied.
constexpr core::features with(core::features f, core::pixel_format fmt, int span_bits = 16, int newton = 2) {
  f.format = fmt;
  if (fmt == core::pixel_format::rgb888) f.dither = false;
  f.span_bits = span_bits;
  f.renormalise_newton = newton;
  return f;
}

// Built-in specialised feature sets: a scene whose needs fit one of these
// runs code with everything else compiled out. Both take directional lights
// and a distant viewer only, no dither and no screen polygons; each one
// shading mode.
inline constexpr core::features directional_only = [] {
  core::features f;
  f.point = false;
  f.local_viewer = false;
  f.dither = false;
  f.screen_polygons = false;
  return f;
}();
inline constexpr core::features gouraud_directional = [] {
  core::features f = directional_only;
  f.flat = f.phong = false;
  f.blinn = false;
  f.fast_phong = false;
  return f;
}();
inline constexpr core::features phong_directional = [] {
  core::features f = directional_only;
  f.flat = f.gouraud = false;
  return f;
}();

// The same without the depth test, for a scene that says `[render]
// depth_test = false` (one convex object drawn one-sided, checked when the
// scene is quantised): no depth band is cleared, read or written.
constexpr core::features without_depth(core::features f) {
  f.depth_test = false;
  return f;
}
inline constexpr core::features gouraud_directional_no_depth = without_depth(gouraud_directional);
inline constexpr core::features phong_directional_no_depth = without_depth(phong_directional);

constexpr bool covers(const core::features& have, const core::features& need) {
  auto ok = [](bool h, bool n) { return h || !n; };
  return ok(have.flat, need.flat) && ok(have.gouraud, need.gouraud) && ok(have.phong, need.phong) &&
         ok(have.specular, need.specular) && ok(have.blinn, need.blinn) && ok(have.phong_specular, need.phong_specular) &&
         ok(have.directional, need.directional) && ok(have.point, need.point) && ok(have.local_viewer, need.local_viewer) &&
         ok(have.color, need.color) && ok(have.depth_test, need.depth_test) && ok(have.dither, need.dither) &&
         ok(have.screen_polygons, need.screen_polygons) && ok(have.clipping, need.clipping) &&
         ok(have.two_sided, need.two_sided) && ok(have.non_uniform_scale, need.non_uniform_scale) &&
         have.polygon_vertices >= need.polygon_vertices && ok(have.fast_phong, need.fast_phong) &&
         ok(have.wide_indices, need.wide_indices) && have.format == need.format;
}

enum class kind { generic, gouraud_dir, phong_dir, gouraud_dir_no_depth, phong_dir_no_depth };
constexpr const char* name(kind k) {
  switch (k) {
    case kind::gouraud_dir: return "gouraud-directional";
    case kind::phong_dir: return "phong-directional";
    case kind::gouraud_dir_no_depth: return "gouraud-directional-no-depth";
    case kind::phong_dir_no_depth: return "phong-directional-no-depth";
    case kind::generic: break;
  }
  return "generic";
}
// The instantiation a scene runs on (in format `need.format`).
constexpr kind pick(const core::features& need, bool specialise = true) {
  if (specialise && covers(with(gouraud_directional_no_depth, need.format), need)) return kind::gouraud_dir_no_depth;
  if (specialise && covers(with(phong_directional_no_depth, need.format), need)) return kind::phong_dir_no_depth;
  if (specialise && covers(with(gouraud_directional, need.format), need)) return kind::gouraud_dir;
  if (specialise && covers(with(phong_directional, need.format), need)) return kind::phong_dir;
  return kind::generic;
}

}  // namespace scanshade::sim::feature_sets
