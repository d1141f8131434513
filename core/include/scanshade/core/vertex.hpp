// The vertex stage: model-view transform of every mesh vertex (pose from the
// frame number), per-vertex illumination for Gouraud, clipping in eye space
// against the near and far planes and a guard band, perspective divide,
// viewport, snap to the 1/16 px grid, back-face culling on the snapped
// positions. Emits polygon_records into frame memory.
//
// Bounds (checked when the scene is quantised): eye-space coordinates below
// 2^9 world units (2^33 in Q24); model-view entries Q30 times 2^e, e <= 10;
// screen coordinates inside the guard band, below 2^18 + 2^16 in 1/16 px.
#pragma once

#include <cstdint>

#include "scanshade/core/features.hpp"
#include "scanshade/core/frame.hpp"
#include "scanshade/core/illumination.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/core/wide.hpp"

namespace scanshade::core {

struct mat3_q30 {
  std::int32_t m[3][3];
};

constexpr mat3_q30 mat_mul(const mat3_q30& a, const mat3_q30& b) {
  mat3_q30 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      std::int64_t s = 0;
      for (int k = 0; k < 3; ++k) s += std::int64_t{a.m[i][k]} * b.m[k][j];
      r.m[i][j] = static_cast<std::int32_t>(clamp_i64(shift_right_round(s, 30), INT32_MIN, INT32_MAX));
    }
  return r;
}

// R = Rz * Ry * Rx: about x, then y, then z.
constexpr mat3_q30 rotation_xyz(std::int64_t ax, std::int64_t ay, std::int64_t az) {
  const sin_cos_q30 x = sin_cos(ax), y = sin_cos(ay), z = sin_cos(az);
  const mat3_q30 rx{{{q30_one, 0, 0}, {0, x.c, -x.s}, {0, x.s, x.c}}};
  const mat3_q30 ry{{{y.c, 0, y.s}, {0, q30_one, 0}, {-y.s, 0, y.c}}};
  const mat3_q30 rz{{{z.c, -z.s, 0}, {z.s, z.c, 0}, {0, 0, q30_one}}};
  return mat_mul(rz, mat_mul(ry, rx));
}

constexpr vec3_q30 mat_apply(const mat3_q30& a, const vec3_q30& v) {
  return {dot_q30(vec3_q30{a.m[0][0], a.m[0][1], a.m[0][2]}, v),
          dot_q30(vec3_q30{a.m[1][0], a.m[1][1], a.m[1][2]}, v),
          dot_q30(vec3_q30{a.m[2][0], a.m[2][1], a.m[2][2]}, v)};
}

// Unit length again after a non-uniform scale: one 1/sqrt per vertex.
constexpr vec3_q30 renormalise(const vec3_q30& v) {
  const std::int64_t l2 = dot_q60(v, v);
  if (l2 <= 0) return v;
  const std::int64_t inv = rsqrt_fixed<60, 30>(static_cast<std::uint64_t>(l2));
  return {static_cast<std::int32_t>(shift_right_round(std::int64_t{v.x} * inv, 30)),
          static_cast<std::int32_t>(shift_right_round(std::int64_t{v.y} * inv, 30)),
          static_cast<std::int32_t>(shift_right_round(std::int64_t{v.z} * inv, 30))};
}

// The model-view transform of one object at one frame.
struct object_pose {
  mat3_q30 position;    // Q30 entries, times 2^exponent
  int exponent;
  std::int64_t translate[3];  // Q24, eye space
  mat3_q30 normal;      // Q30, up to length when !uniform
  bool uniform;
};

// Per object, per frame: its pose and where its transformed vertices are
// (frame_memory::objects).
struct object_frame {
  object_pose pose;
  std::uint32_t first_vertex;  // into frame_memory::vertices
  std::uint32_t vertex_count;  // transformed (fewer than the mesh's only when memory ran out)
};

constexpr object_pose pose_at_frame(const scene& sc, const object& ob, std::uint64_t frame) {
  object_pose p{};
  const mat3_q30 r = rotation_xyz(angle_at_frame(ob.rotate_udeg[0], ob.spin_udeg[0], frame),
                                  angle_at_frame(ob.rotate_udeg[1], ob.spin_udeg[1], frame),
                                  angle_at_frame(ob.rotate_udeg[2], ob.spin_udeg[2], frame));
  mat3_q30 view{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) view.m[i][j] = sc.cam.view[i][j];
  const mat3_q30 vr = mat_mul(view, r);
  mat3_q30 s{}, ns{};
  for (int i = 0; i < 3; ++i) { s.m[i][i] = ob.scale[i]; ns.m[i][i] = ob.normal_scale[i]; }
  p.position = mat_mul(vr, s);
  p.normal = mat_mul(vr, ns);
  p.uniform = ob.uniform_scale;
  p.exponent = ob.matrix_exponent;
  for (int i = 0; i < 3; ++i) {
    std::int64_t t = 0;
    for (int k = 0; k < 3; ++k) t += mul_shift_round(sc.cam.view[i][k], ob.translate[k], 30);
    p.translate[i] = t + sc.cam.view_translate[i];
  }
  return p;
}

// Q30 object-space position (scaled by 2^exponent inside the matrix) to Q24 eye space.
constexpr void transform_position(const object_pose& p, const std::int32_t q[3], std::int64_t out[3]) {
  for (int i = 0; i < 3; ++i) {
    const std::int64_t s = mul_i32_wide_call(p.position.m[i][0], q[0]) + mul_i32_wide_call(p.position.m[i][1], q[1]) +
                           mul_i32_wide_call(p.position.m[i][2], q[2]);  // Q60, < 3 * 2^61
    out[i] = shift_right_round(s, 60 - position_bits - p.exponent) + p.translate[i];
  }
}

// ---- Clipping -------------------------------------------------------------
// Signed distances to the clip planes (>= 0 inside), in Q32 pixel-scaled
// units so that every plane compares like with like.
struct clip_distances {
  std::int64_t d[clip_planes];
};

// An eye-space coordinate (Q24) times the camera's scale (Q8, at most
// max_magnification_q8 in a scene that passes validate: int32), Q32 px: a
// 64 x 32 product (mul_i64_i32: on a Cortex-M0+ not the 64 x 64 helper).
constexpr std::int64_t scaled_q32(const camera& cam, std::int64_t v) {
  return mul_i64_i32(v, static_cast<std::int32_t>(cam.scale_q8));
}

constexpr clip_distances clip_distance(const camera& cam, const std::int64_t p[3]) {
  clip_distances c{};
  const std::int64_t w = -p[2];  // Q24, distance in front of the eye
  c.d[0] = (w - cam.near_q24) << 8;
  c.d[1] = (cam.far_q24 - w) << 8;
  const std::int64_t sx = scaled_q32(cam, p[0]);  // Q32 px (times w for perspective)
  const std::int64_t sy = scaled_q32(cam, p[1]);
  static_assert(guard_band_px == 1 << 14);  // (a shift, not a product: on a Cortex-M0+ at -Os a call)
  const std::int64_t g = cam.perspective ? w << (14 + 8) : std::int64_t{guard_band_px} << 32;
  c.d[2] = g - sx;
  c.d[3] = g + sx;
  c.d[4] = g - sy;
  c.d[5] = g + sy;
  return c;
}

constexpr std::uint8_t outside_mask(const clip_distances& c) {
  std::uint8_t m = 0;
  for (std::uint32_t i = 0; i < clip_planes; ++i)
    if (c.d[i] < 0) m = static_cast<std::uint8_t>(m | (1u << i));
  return m;
}

// Perspective divide, viewport and snap of an eye-space point inside every
// plane. Without Depth (a set without the depth test: no kernel of it reads
// z) z is 0 and its product is not taken.
template <bool Depth = true>
constexpr void project_snap(const camera& cam, const std::int64_t p[3], std::int32_t& x, std::int32_t& y,
                            std::uint32_t& z) {
  const std::int64_t w = -p[2];
  std::int64_t dx = 0, dy = 0, zz = 0;
  if (cam.perspective) {
    // one division per vertex: 1/w as 2^62 / w (w >= near > 0, below 2^33, so
    // at least 29 significant bits), then scale x / w, y / w and k2 / w by it;
    // the quotients (below 2^19 and 2^33) are off by less than 2^-10 before
    // rounding
    const std::int64_t inv = reciprocal_62(w);
    dx = mul_shift_half_up<62 + subpixel_bits>(scaled_q32(cam, p[0]), inv);  // = 16 * scale * x / w
    dy = mul_shift_half_up<62 + subpixel_bits>(scaled_q32(cam, p[1]), inv);
    if constexpr (Depth) zz = cam.depth_k1 - mul_shift_half_up<62>(cam.depth_k2, inv);
  } else {
    dx = shift_right_round(scaled_q32(cam, p[0]), position_bits + 8 - subpixel_bits);
    dy = shift_right_round(scaled_q32(cam, p[1]), position_bits + 8 - subpixel_bits);
    if constexpr (Depth) zz = mul_shift_round(w - cam.near_q24, cam.depth_ortho_q40, 40);
  }
  x = static_cast<std::int32_t>(cam.centre_x + dx);
  y = static_cast<std::int32_t>(cam.centre_y - dy);
  z = Depth ? static_cast<std::uint32_t>(clamp_i64(zz, 0, depth_far_raw)) : 0u;
}

// One vertex of a polygon being clipped, with what it carries.
struct clip_vertex {
  std::int64_t p[3];
  vec3_q30 n;
  std::int32_t rgb[3];
  std::uint32_t source;
};

constexpr std::int64_t lerp_q30(std::int64_t a, std::int64_t b, std::int64_t t) {
  return a + mul_shift_round(b - a, t, 30);
}

// Sutherland-Hodgman against every plane the polygon crosses. Returns the
// vertex count (0: nothing left). t at each crossing costs one division.
inline std::uint32_t clip_polygon(const camera& cam, clip_vertex* a, std::uint32_t n, clip_vertex* scratch,
                                  std::uint8_t planes) {
  clip_vertex* in = a;
  clip_vertex* out = scratch;
  for (std::uint32_t pl = 0; pl < clip_planes && n > 0; ++pl) {
    if (!(planes & (1u << pl))) continue;
    std::uint32_t m = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      const clip_vertex& c = in[i];
      const clip_vertex& d = in[i + 1 < n ? i + 1 : 0];
      const std::int64_t dc = clip_distance(cam, c.p).d[pl];
      const std::int64_t dd = clip_distance(cam, d.p).d[pl];
      if (dc >= 0 && m < max_polygon_vertices) out[m++] = c;
      if ((dc >= 0) != (dd >= 0) && m < max_polygon_vertices) {
        // t = dc / (dc - dd), Q30 in [0, 1], measured from c; numerator and
        // denominator taken positive, as mul_div_round requires, for both
        // directions of the edge
        const std::int64_t t = dc >= 0 ? mul_div_round(dc, q30_one, dc - dd) : mul_div_round(-dc, q30_one, dd - dc);
        clip_vertex v{};
        for (int k = 0; k < 3; ++k) {
          v.p[k] = lerp_q30(c.p[k], d.p[k], t);
          v.rgb[k] = static_cast<std::int32_t>(lerp_q30(c.rgb[k], d.rgb[k], t));
        }
        v.n = {static_cast<std::int32_t>(lerp_q30(c.n.x, d.n.x, t)), static_cast<std::int32_t>(lerp_q30(c.n.y, d.n.y, t)),
               static_cast<std::int32_t>(lerp_q30(c.n.z, d.n.z, t))};
        v.source = no_source;
        out[m++] = v;
      }
    }
    n = m;
    clip_vertex* t = in; in = out; out = t;
  }
  if (in != a)
    for (std::uint32_t i = 0; i < n; ++i) a[i] = in[i];
  return n;
}

// Twice the signed area of triangle (a, b, c) of snapped vertices (any type
// with x and y in 1/16 px), same sign convention as signed_area2.
// (The differences fit 32 bits: snapped coordinates lie within
// 2^screen_coordinate_bits; cross_i32's products are 32 x 32.)
template <class V>
constexpr std::int64_t cross3(const V& a, const V& b, const V& c) {
  static_assert(screen_coordinate_bits + 1 < 31);
  return cross_i32(b.x - a.x, c.y - a.y, b.y - a.y, c.x - a.x);
}

// Twice the signed area of a snapped polygon in y-down screen coordinates:
// < 0 for a face that winds counter-clockwise as seen (a front face), > 0
// for one that winds clockwise as seen.
constexpr std::int64_t signed_area2(const screen_vertex* v, std::uint32_t n) {
  if (n < 3) return 0;
  std::int64_t a = 0;
  for (std::uint32_t i = 0, j = n - 1; i < n; j = i++) {  // edge (j, i): no division for the wrap
    const screen_vertex& p = v[j];
    const screen_vertex& q = v[i];
    a += std::int64_t{p.x} * q.y - std::int64_t{q.x} * p.y;
  }
  return a;
}

// The sample line of pixel row j, 16 j + 8 (1/16 px), and the first row
// whose sample line is at or below y: ceil((y - 8) / 16).
constexpr std::int32_t sample_line(std::int64_t row) { return static_cast<std::int32_t>(row * subpixel_one + sample_offset); }
// (in 32 bits: a snapped coordinate is below 2^screen_coordinate_bits in
// magnitude, so y + 7 cannot overflow; on a 32-bit CPU no 64-bit shift)
constexpr std::int32_t first_row_from(std::int32_t y) {
  static_assert(screen_coordinate_bits < 31);
  return (y - sample_offset + subpixel_one - 1) >> subpixel_bits;
}

// Rows whose sample points y_min <= 16 j + 8 < y_max may be covered.
template <class V>  // screen_vertex*, or polygon_corners
SCANSHADE_HOT constexpr void polygon_rows(const V& v, std::uint32_t n, std::int32_t& row_min, std::int32_t& row_max) {
  std::int32_t lo = v[0].y, hi = v[0].y;
  for (std::uint32_t i = 1; i < n; ++i) { lo = v[i].y < lo ? v[i].y : lo; hi = v[i].y > hi ? v[i].y : hi; }
  row_min = first_row_from(lo);
  row_max = first_row_from(hi) - 1;
}

}  // namespace scanshade::core
