// Generated meshes for [[object]] primitive = "...". Each returns polygons
// (triangles, quads, n-gon caps) wound counter-clockwise seen from outside;
// build_mesh() turns them into a mesh_desc. Parameters and their ranges are
// documented in docs/scene-format.md.
#pragma once

#include "scanshade/sim/mesh_build.hpp"

namespace scanshade::sim {

struct sphere_params {
  double radius = 1.0;
  int segments = 24;  // around the y axis, 3..1024
  int rings = 12;     // pole to pole, 2..1024
};
struct cube_params {
  double size = 2.0;  // edge length; centred on the origin
};
struct torus_params {
  double major_radius = 1.0;   // centre of the tube from the y axis
  double minor_radius = 0.25;  // tube radius, < major_radius
  int segments = 32;           // around the y axis, 3..1024
  int rings = 16;              // around the tube, 3..1024
};
struct cylinder_params {
  double radius = 1.0;
  double height = 2.0;  // along y, centred on the origin
  int segments = 24;    // 3..1024
  bool capped = true;   // one n-gon per end
};
struct plane_params {
  double size = 2.0;     // square in the xz plane, facing +y
  int subdivisions = 1;  // quads per side, 1..1024
};

polygon_soup make_sphere(const sphere_params& p);
polygon_soup make_cube(const cube_params& p);
polygon_soup make_torus(const torus_params& p);
polygon_soup make_cylinder(const cylinder_params& p);
polygon_soup make_plane(const plane_params& p);

}  // namespace scanshade::sim
