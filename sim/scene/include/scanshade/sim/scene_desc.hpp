// The loaded scene, host side, in double precision: what the TOML + OBJ files
// say, validated, with meshes triangulated into convex faces and vertex
// normals averaged. Two consumers read it: the quantiser (sim/quantise) that
// turns it into the fixed-point core scene, and the double-precision
// reference renderer. Nothing here is used per frame on the board.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace scanshade::sim {

// Bad input: carries the file and line so the tool can print
// "error: FILE:LINE: message" and exit 2.
class input_error : public std::runtime_error {
 public:
  input_error(std::string file, int line, const std::string& what)
      : std::runtime_error(what), file_(std::move(file)), line_(line) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 0 when no line applies
  // "FILE:LINE: what" (or "FILE: what" when line is 0)
  std::string message() const;

 private:
  std::string file_;
  int line_;
};

enum class shading_mode : std::uint8_t { flat, gouraud, phong };
enum class specular_model : std::uint8_t { phong, blinn };
enum class light_kind : std::uint8_t { directional, point };
enum class projection_kind : std::uint8_t { perspective, orthographic };

struct output_desc {
  int width = 240;
  int height = 240;
  std::array<int, 3> background{0, 0, 0};
  bool dither = false;
};

struct camera_desc {
  glm::dvec3 eye{0.0, 0.0, 4.0};
  glm::dvec3 target{0.0, 0.0, 0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  projection_kind projection = projection_kind::perspective;
  double fov_y_deg = 40.0;
  double height_world = 2.5;
  double near = 0.1;
  double far = 100.0;
  bool local_viewer = false;
};

struct light_desc {
  light_kind kind = light_kind::directional;
  glm::dvec3 direction{-1.0, -1.0, -1.0};  // directional: travel direction (world)
  glm::dvec3 position{0.0, 0.0, 0.0};      // point: world position
  glm::dvec3 intensity{1.0, 1.0, 1.0};
  glm::dvec3 attenuation{1.0, 0.0, 0.0};   // c0, c1, c2
};

struct material_desc {
  std::string name;
  glm::dvec3 color{200.0, 200.0, 200.0};  // O_d, 0..255
  double ka = 0.2, kd = 0.7, ks = 0.0;
  double shininess = 32.0;                // 1..10000
  specular_model specular = specular_model::phong;
};

// A mesh ready for rendering: every face is convex (concave input polygons
// were split at load), wound counter-clockwise from the front, with at least
// three vertices and a non-zero area. Vertices carry their averaged unit
// normal: a position is duplicated where the crease angle splits its normal.
struct mesh_desc {
  struct vertex {
    glm::dvec3 position;
    glm::dvec3 normal;  // unit; N_v = sum N_k / |sum N_k| over faces within the crease angle
  };
  struct face {
    std::vector<std::uint32_t> vertices;  // indices into `vertices`, CCW
    glm::dvec3 normal;                    // unit face normal (object space)
    std::int32_t outline = -1;            // a part of a split planar face: index into `outlines`
  };
  std::vector<vertex> vertices;
  std::vector<face> faces;
  // The corners of each split planar face as written (indices into
  // `vertices`): the reference decides the face's coverage from them.
  std::vector<std::vector<std::uint32_t>> outlines;
};

struct object_desc {
  mesh_desc mesh;
  int material = 0;  // index into scene_desc::materials
  shading_mode shading = shading_mode::gouraud;
  bool two_sided = false;
  glm::dvec3 translate{0.0};
  glm::dvec3 rotate_deg{0.0};  // about x, then y, then z
  glm::dvec3 scale{1.0};
  glm::dvec3 spin_deg_per_frame{0.0};
  std::string source;  // "FILE:LINE" of the [[object]] table, for messages
  std::size_t degenerate_faces_dropped = 0;  // input faces with < 3 distinct vertices or no area
};

// A polygon given directly in screen space (pixels, origin top-left, y down).
struct screen_polygon_desc {
  struct vertex {
    double x, y, depth;
    glm::dvec3 intensity{0.0};  // 0..255, when the polygon has intensities
    glm::dvec3 normal{0.0, 0.0, 1.0};  // eye space, when the polygon has normals (unit after load)
  };
  std::vector<vertex> vertices;  // as given, any winding (never culled); a concave
                                 // polygon is split at load into convex parts, one desc each
  bool lit = false;              // true: normals + material; false: intensities
  int material = -1;
  shading_mode shading = shading_mode::gouraud;
  std::string source;
  // Flat shading values of the polygon as written (the same in every part of
  // a split polygon): the mean of the vertex intensities, and the normalised
  // sum of the vertex normals (the first vertex normal when that sum cancels).
  glm::dvec3 flat_intensity{0.0};
  glm::dvec3 flat_normal{0.0, 0.0, 1.0};
  // The outline as written (x, y), shared by every part of a split polygon;
  // null for a polygon drawn whole. The reference decides coverage from it.
  std::shared_ptr<const std::vector<glm::dvec2>> outline;
};

// [render]: how the core may shade.
struct render_desc {
  // Fast Phong: the largest error against per-pixel Phong (LSB) a Phong
  // triangle may have on the fast path; 0 = exact Phong everywhere.
  double phong_tolerance = 0.0;
  // false: no depth test (no depth band), for one convex object drawn
  // one-sided and nothing else, whose front faces cannot overlap before
  // snapping; the loader rejects it elsewhere (quantise.cpp)
  bool depth_test = true;
  int depth_test_line = 0;  // where the file says so
};

struct scene_desc {
  std::string path;  // the scene file as given
  output_desc output;
  render_desc render;
  camera_desc camera;
  glm::dvec3 ambient{0.2, 0.2, 0.2};
  std::vector<light_desc> lights;
  std::vector<material_desc> materials;
  std::vector<object_desc> objects;
  std::vector<screen_polygon_desc> polygons;
};

// Loads and validates a scene file and the meshes it names. Throws
// input_error on anything that cannot be used.
scene_desc load_scene(const std::string& path);

// Overrides every object's and polygon's shading (the --mode option).
void override_shading(scene_desc& scene, shading_mode mode);

}  // namespace scanshade::sim
