// Wavefront OBJ files through tinyobjloader, polygons kept whole.
#pragma once

#include <string>

#include "scanshade/sim/mesh_build.hpp"

namespace scanshade::sim {

// Reads the positions and faces of an OBJ file (all groups and objects as one
// mesh; materials, texture coordinates, lines and points are ignored). With
// `use_file_normals`, corner normals come from the file when it has any (then
// every face corner must have one). Throws input_error naming the OBJ file
// and line: a missing file, an index out of range or zero, a non-finite or
// absurd (|v| > 1e6) number, a face with fewer than 3 vertices, no faces.
polygon_soup load_obj_polygons(const std::string& path, bool use_file_normals);

}  // namespace scanshade::sim
