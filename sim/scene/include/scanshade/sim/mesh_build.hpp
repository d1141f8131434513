// Mesh building, shared by OBJ files and primitives: polygons of any vertex
// count in, convex faces with Newell face normals and crease-angle vertex
// normals out (scene_desc's mesh_desc). Host side, double precision.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "scanshade/sim/scene_desc.hpp"

namespace scanshade::sim {

// Polygons as read from a file or generated: positions plus one index list
// per polygon, counter-clockwise from the front.
struct polygon_soup {
  std::vector<glm::dvec3> positions;
  std::vector<std::vector<std::uint32_t>> polygons;
  // Optional, per polygon corner (same shape as `polygons`): normals given by
  // the file. When non-empty they replace the averaged vertex normals.
  std::vector<std::vector<glm::dvec3>> corner_normals;
};

struct mesh_build_options {
  double crease_deg = 180.0;  // 0..180
  bool triangulate = false;   // fan-split every convex face into triangles
};

struct mesh_build_stats {
  std::size_t polygons_in = 0;
  std::size_t dropped_degenerate = 0;  // < 3 distinct vertices or zero area
  std::size_t vertices_removed = 0;    // repeated or collinear corners removed
  std::size_t polygons_split = 0;      // concave or non-planar, split into parts
};

// Unit normal by Newell's method; the zero vector for a zero-area polygon.
glm::dvec3 newell_normal(const std::vector<glm::dvec3>& corners);

// Splits a simple polygon (either winding, no repeated vertices) into convex
// parts: ear clipping, then Hertel-Mehlhorn merging of the ears across
// diagonals while the union stays convex. Each part lists indices into `pts`
// in the input's winding. A convex input comes back as one part, unchanged.
std::vector<std::vector<std::uint32_t>> convex_partition_2d(const std::vector<glm::dvec2>& pts);

// True when the polygon turns the same way at every corner (collinear corners
// allowed) and winds once around its inside.
bool is_convex_2d(const std::vector<glm::dvec2>& pts);

// Builds the mesh (see docs/scene-format.md, "Mesh building"). A face the
// even-odd split refuses throws input_error without a file ("face N: ...").
mesh_desc build_mesh(const polygon_soup& soup, const mesh_build_options& options,
                     mesh_build_stats* stats = nullptr);

}  // namespace scanshade::sim
