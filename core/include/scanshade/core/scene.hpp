// The quantised scene the per-frame path reads: plain arrays of integers, the
// same whether a host loader filled them or a bake step wrote them as const
// data for flash. Formats are fixed here, once.
#pragma once

#include <cstddef>
#include <cstdint>

#include "scanshade/core/math.hpp"

namespace scanshade::core {

// ---- The sub-pixel grid, sample point and fill rule (defined once) -------
// Screen coordinates are integers in 1/16 pixel, origin at the top-left
// corner of the image, y down. Pixel (i, j) is sampled at its centre
// (16 i + 8, 16 j + 8). A pixel belongs to a polygon when its centre is
// inside, or on a left or top edge (top-left rule).
inline constexpr int subpixel_bits = 4;
inline constexpr std::int32_t subpixel_one = 1 << subpixel_bits;
inline constexpr std::int32_t sample_offset = subpixel_one / 2;

// Snapping from a value with FX fraction bits to the grid, round to nearest.
template <int FX>
constexpr std::int64_t snap_to_grid(std::int64_t v) {
  return shift_right_round(v, FX - subpixel_bits);
}

// The largest image side the core draws (the scene loader refuses larger
// outputs; validate() checks a baked scene's).
inline constexpr std::int32_t max_image_px = 4096;

// Screen polygons may reach this far outside the image (in pixels) without
// clipping; the vertex stage clips object geometry to it (the guard band).
inline constexpr std::int32_t guard_band_px = 1 << 14;

// The coordinate bound chain. A snapped coordinate lies within the guard
// band around the image: below 2^19 in 1/16 px. Differences of two are below
// 2^20, and their products (edge functions, doubled areas of n-gons) below
// 2^40: exact in int64 with 23 bits to spare for the sums and the attribute
// products of set-up (NUMERICS.md, "Coordinates and edges").
inline constexpr int screen_coordinate_bits = 19;
static_assert(((std::int64_t{guard_band_px} + max_image_px) << subpixel_bits) <= (std::int64_t{1} << screen_coordinate_bits));
inline constexpr int edge_product_bits = 2 * (screen_coordinate_bits + 1);
static_assert(edge_product_bits == 40 && edge_product_bits < 63);

// Depth interpolant: depth in [0, 1] scaled to [0, 65535 * 2^16], uint32.
inline constexpr std::uint32_t depth_far_raw = 0xFFFF0000u;

// Eye-space positions: Q24 world units in int64, |coordinate| <= 2^9 units
// (checked when the scene is quantised), so every product in the vertex stage
// fits 64 bits.
inline constexpr int position_bits = 24;
inline constexpr std::int64_t max_world_extent = 512;

inline constexpr int intensity_bits = 16;  // vertex and flat intensities: Q16, 0..255
inline constexpr std::int32_t intensity_max_raw = 255 << intensity_bits;

enum class shading : std::uint8_t { flat, gouraud, phong };
enum class specular_model : std::uint8_t { none, phong, blinn };
enum class light_kind : std::uint8_t { directional, point };

struct mesh_vertex {
  std::int32_t position[3];  // Q30, object space divided by 2^position_exponent
  vec3_q30 normal;           // unit, object space
};

struct mesh_face {
  std::uint32_t first_index;  // into mesh::indices
  std::uint32_t count;        // vertices, >= 3
  vec3_q30 normal;            // unit face normal, object space
  std::int32_t centroid[3];   // Q30 like positions
  std::uint32_t source_face;  // the face of the loaded mesh (a large face may be cut into pieces)
};

struct mesh {
  const mesh_vertex* vertices;
  std::uint32_t vertex_count;
  const mesh_face* faces;
  std::uint32_t face_count;
  const std::uint32_t* indices;
  int position_exponent;  // object-space position = Q30 value * 2^exponent
};

// g(t) = (1 - t/n)^n sampled for S = 1 - t/n from s_min to 1: the specular
// factor max(0, S)^n by table and linear interpolation.
struct specular_table {
  const std::int32_t* g;         // Q30, entries + 1 values, g[entries] = 1
  std::uint32_t entries;
  std::int32_t s_min;            // Q30; below it the factor is taken as 0
  std::int64_t index_scale;      // Q16 index per Q30 unit of (S - s_min), times 2^-30
};

struct material {
  std::int32_t ambient[3];     // ka * Ia_c * Od_c, Q16 (0..255 and above: saturates)
  std::int32_t diffuse[3];     // kd * Od_c, Q16
  std::int32_t specular;       // ks * 255, Q16
  specular_model model;
  specular_table table;
};

struct light {
  light_kind kind;
  vec3_q30 direction;          // directional: unit L (towards the light), eye space
  vec3_q30 half_vector;        // directional + viewer at infinity: unit H
  std::int64_t position[3];    // point: eye space, Q24
  std::int32_t intensity[3];   // I_l per channel, Q16
  std::int32_t attenuation[3]; // c0, c1, c2 in Q16 (c1 per world unit, c2 per unit^2)
  bool attenuated;             // false: f_att = 1
};

struct object {
  std::uint32_t mesh;
  std::uint32_t material;
  shading mode;
  bool two_sided;
  std::int64_t rotate_udeg[3];  // base angles about x, y, z (micro-degrees)
  std::int64_t spin_udeg[3];    // per frame
  std::int32_t scale[3];        // Q30 of scale_i * 2^(position_exponent - matrix_exponent), |.| <= 1
  std::int32_t normal_scale[3]; // Q30 of (1/scale_i) / max_j |1/scale_j|: the inverse transpose, up to length
  bool uniform_scale;           // false: transformed normals are renormalised per vertex
  int matrix_exponent;          // model-view 3x3 entries are Q30 * 2^matrix_exponent
  std::int64_t translate[3];    // world, Q24
};

// A polygon given directly in screen space: already snapped.
struct screen_polygon_vertex {
  std::int32_t x, y;        // 1/16 px
  std::uint32_t z;          // depth raw
  std::int32_t rgb[3];      // Q16 intensity (unlit polygons)
  vec3_q30 normal;          // unit eye-space normal (lit polygons)
};
struct screen_polygon {
  std::uint32_t first_vertex;  // into scene::polygon_vertices
  std::uint32_t count;
  shading mode;
  bool lit;
  std::uint32_t material;      // lit polygons
  std::int32_t flat_rgb[3];    // flat, unlit: mean of the vertex intensities (Q16)
  vec3_q30 flat_normal;        // flat, lit: normalised sum of the vertex normals
};

struct camera {
  bool perspective;
  std::int32_t centre_x, centre_y;  // image centre (W/2, H/2), 1/16 px
  std::int64_t scale_q8;       // pixels per eye unit at w = 1 (perspective) or per unit (ortho), Q8
  std::int64_t near_q24, far_q24;
  // depth = far/(far-near) (1 - near/w) (perspective) or (w - near)/(far - near),
  // scaled to depth_far_raw:
  std::int64_t depth_k1;       // perspective: Z = k1 - k2 / w
  std::int64_t depth_k2;       //   k2 in Q24 * Z units
  std::int64_t depth_ortho_q40;  // orthographic: Z = (w - near) * k >> 40
  std::int32_t view[3][3];     // world -> eye rotation, Q30
  std::int64_t view_translate[3];  // Q24
  bool local_viewer;
};

struct output {
  int width, height;
  std::uint8_t background[3];
  bool dither;
};

struct scene {
  output out;
  camera cam;
  const material* materials;
  std::uint32_t material_count;
  const light* lights;          // eye space, through the camera's view transform
  std::uint32_t light_count;
  const light* polygon_lights;  // the same lights read as eye-space vectors, for screen polygons
  const mesh* meshes;
  std::uint32_t mesh_count;
  const object* objects;
  std::uint32_t object_count;
  const screen_polygon* polygons;
  std::uint32_t polygon_count;
  const screen_polygon_vertex* polygon_vertices;
  // Fast Phong (span_phong_fast.hpp): the error against per-pixel Phong a
  // Phong triangle may have on the fast path, Q16 LSB; 0: every Phong
  // triangle takes the exact path.
  std::int32_t fast_phong_tolerance_q16 = 0;
};

}  // namespace scanshade::core
