// The boundary between the host's double-precision scene and the fixed-point
// core: every value the per-frame path reads is rounded here, once, and its
// range checked so that the core's bounds hold. Also the place where the
// features a scene needs are worked out.
#pragma once

#include <cstdint>
#include <vector>

#include "scanshade/core/features.hpp"
#include "scanshade/core/frame.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace scanshade::sim {

struct quantise_options {
  std::uint32_t specular_table_entries = 1024;
  double phong_tolerance = -1.0;  // fast Phong tolerance (LSB): < 0 the scene's [render] phong_tolerance
};

// A core::scene and the arrays it points into.
class quantised_scene {
 public:
  quantised_scene(const scene_desc& desc, const quantise_options& options = {});
  quantised_scene(const quantised_scene&) = delete;
  quantised_scene& operator=(const quantised_scene&) = delete;

  const core::scene& scene() const { return scene_; }
  // What this scene uses (the `generic` set serves it too).
  core::features needed_features(core::pixel_format format) const;
  std::uint32_t total_object_vertices() const;  // sum over objects of their mesh's vertex count
  std::uint32_t total_face_vertices() const;  // sum over faces and polygons of their vertex counts
  std::uint32_t total_polygons() const;

 private:
  void link();
  bool may_clip(const core::object& ob) const;
  bool convex_one_way(std::uint32_t mesh) const;

  core::scene scene_{};
  bool depth_test_ = true;
  std::vector<core::material> materials_;
  std::vector<std::vector<std::int32_t>> tables_;
  std::vector<core::light> lights_, polygon_lights_;
  std::vector<core::mesh> meshes_;
  std::vector<std::vector<core::mesh_vertex>> mesh_vertices_;
  std::vector<std::vector<core::mesh_face>> mesh_faces_;
  std::vector<std::vector<std::uint32_t>> mesh_indices_;
  std::vector<core::object> objects_;
  std::vector<core::screen_polygon> polygons_;
  std::vector<core::screen_polygon_vertex> polygon_vertices_;
};

// Rounding helpers of the boundary (double -> fixed), shared with tests and
// the reference so that both read the same snapped values.
std::int32_t to_q30(double v);
std::int64_t to_q24(double v);
std::int32_t to_q16(double v);
std::int32_t snap_coordinate(double pixels);  // to the 1/16 px grid
std::uint32_t depth_to_raw(double depth01);

}  // namespace scanshade::sim
