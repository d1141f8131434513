// The run-time range checks of a quantised scene, in one place: what the
// per-frame path assumes of a scene's numbers (scene.hpp's bounds) checked on
// the stored fixed-point values themselves, so a scene from the host loader
// and a baked one are checked alike. The answer names the problem and the
// object, light, material or polygon; the host turns it into its message.
#pragma once

#include <cstdint>

#include "scanshade/core/frame.hpp"
#include "scanshade/core/math.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/core/wide.hpp"

namespace scanshade::core {

enum class scene_problem : std::uint8_t {
  none,
  image_size,            // an output side outside 1..max_image_px
  camera_magnification,  // scale_q8 above 2^26 or below 0 (pixels per eye unit, Q8)
  camera_far,            // far plane beyond max_world_extent
  light_distance,        // a light's position more than max_world_extent from the eye (index: light)
  light_intensity,       // a light intensity channel above 64 (index: light, channel: which)
  object_reach,          // an object reaches beyond max_world_extent from the eye (index: object)
  polygon_vertices,      // a screen polygon with more than max_polygon_vertices (index: polygon)
};

struct scene_check {
  scene_problem problem;
  std::uint32_t index;   // which light, object or polygon
  std::uint8_t channel;  // which colour channel, where that matters
  constexpr bool ok() const { return problem == scene_problem::none; }
};

inline constexpr std::int64_t max_magnification_q8 = std::int64_t{1} << 26;
inline constexpr std::int32_t max_intensity_q16 = 64 << intensity_bits;
inline constexpr std::int64_t max_extent_q24 = max_world_extent << position_bits;

namespace detail {

constexpr std::uint64_t abs_u64(std::int64_t v) {
  return v < 0 ? static_cast<std::uint64_t>(-(v + 1)) + 1u : static_cast<std::uint64_t>(v);
}

// |v| of a Q24 vector in Q16, or more than max_extent_q24 >> 8 when beyond it
// (no overflow whatever the components).
constexpr std::uint64_t length_q16(const std::int64_t v[3]) {
  constexpr std::uint64_t beyond = (static_cast<std::uint64_t>(max_extent_q24) >> 8) + 1;
  std::uint64_t sum = 0;
  for (int i = 0; i < 3; ++i) {
    if (abs_u64(v[i]) > static_cast<std::uint64_t>(max_extent_q24)) return beyond;
    const std::uint64_t c = abs_u64(shift_right_round(v[i], 8));  // < 2^25 + 1
    sum += c * c;                                                 // < 3 * 2^50
  }
  const std::uint64_t r = isqrt_u64(sum);
  return r * r < sum ? r + 1 : r;  // rounded up (within 2^-16 units of the length)
}

// v * 2^s in Q24, or max_extent_q24 + 1 when that is beyond it.
constexpr std::uint64_t scaled_or_beyond(std::uint64_t v, int s) {
  constexpr auto limit = static_cast<std::uint64_t>(max_extent_q24);
  if (s <= 0) {  // rounded up
    if (s <= -64) return v != 0 ? 1 : 0;
    const std::uint64_t q = v >> -s;
    return (q << -s) == v ? q : q + 1;
  }
  if (s >= 40 || v > (limit >> s)) return v == 0 ? 0 : limit + 1;
  return v << s;
}

}  // namespace detail

// The first problem of the scene, in the order image size, camera, lights (each as seen
// by objects, then by screen polygons), objects, screen polygons. (The
// ambient intensity I_a of a scene file is checked by the host quantiser: the
// core scene holds only ka * I_a * O_d per material, on the 0..255 scale.)
// Lengths are taken in Q16 world units rounded up, so a scene passes only
// when its values are within the bounds by that much.
constexpr scene_check validate(const scene& sc) {
  using detail::abs_u64;
  const camera& cam = sc.cam;
  if (sc.out.width < 1 || sc.out.width > max_image_px || sc.out.height < 1 || sc.out.height > max_image_px)
    return {scene_problem::image_size, 0, 0};
  static_assert(max_magnification_q8 <= INT32_MAX, "vertex.hpp's scaled_q32 takes the scale as an int32");
  if (cam.scale_q8 > max_magnification_q8 || cam.scale_q8 < 0) return {scene_problem::camera_magnification, 0, 0};
  if (cam.far_q24 > max_extent_q24) return {scene_problem::camera_far, 0, 0};
  constexpr auto extent_q16 = static_cast<std::uint64_t>(max_extent_q24) >> 8;
  auto light_check = [&](const light& l, std::uint32_t i) -> scene_check {
    if (detail::length_q16(l.position) > extent_q16) return {scene_problem::light_distance, i, 0};
    for (std::uint8_t c = 0; c < 3; ++c)
      if (l.intensity[c] > max_intensity_q16) return {scene_problem::light_intensity, i, c};
    return {scene_problem::none, 0, 0};
  };
  for (std::uint32_t i = 0; i < sc.light_count; ++i) {
    if (const scene_check r = light_check(sc.lights[i], i); !r.ok()) return r;
    if (sc.polygon_lights != nullptr)
      if (const scene_check r = light_check(sc.polygon_lights[i], i); !r.ok()) return r;
  }
  for (std::uint32_t oi = 0; oi < sc.object_count; ++oi) {
    const object& ob = sc.objects[oi];
    const scene_check beyond{scene_problem::object_reach, oi, 0};
    // the object's origin in eye space, as the vertex stage computes it
    // (pose_at_frame); terms beyond 2^60 could overflow that sum
    constexpr std::uint64_t term_limit = std::uint64_t{1} << 60;
    std::int64_t t[3] = {0, 0, 0};
    for (int i = 0; i < 3; ++i) {
      if (abs_u64(ob.translate[i]) > term_limit || abs_u64(cam.view_translate[i]) > term_limit) return beyond;
      std::int64_t s = 0;
      for (int k = 0; k < 3; ++k) s += mul_shift_round(cam.view[i][k], ob.translate[k], 30);
      t[i] = s + cam.view_translate[i];
    }
    const std::uint64_t origin_q16 = detail::length_q16(t);
    if (origin_q16 > extent_q16) return beyond;
    // plus the mesh's radius times the largest scale
    const mesh& me = sc.meshes[ob.mesh];
    std::uint64_t r2 = 0;
    for (std::uint32_t v = 0; v < me.vertex_count; ++v) {
      const std::int32_t* p = me.vertices[v].position;
      std::uint64_t s = 0;
      for (int i = 0; i < 3; ++i) s += abs_u64(std::int64_t{p[i]} * p[i]);  // each below 2^62
      if (s > r2) r2 = s;
    }
    std::uint64_t radius_q30 = isqrt_u64(r2);
    if (radius_q30 * radius_q30 < r2) ++radius_q30;
    std::uint64_t smax = 0;
    for (int i = 0; i < 3; ++i)
      if (abs_u64(ob.scale[i]) > smax) smax = abs_u64(ob.scale[i]);
    // the stored scale is scale * 2^(position_exponent - matrix_exponent) and a
    // position pos * 2^-position_exponent, both Q30: the world reach is
    // smax * radius_q30 * 2^(matrix_exponent - 60), here in Q24
    const std::uint64_t reach_q24 = detail::scaled_or_beyond(smax * radius_q30, ob.matrix_exponent - 60 + position_bits);
    if (reach_q24 > static_cast<std::uint64_t>(max_extent_q24)) return beyond;
    if ((origin_q16 << 8) + reach_q24 > static_cast<std::uint64_t>(max_extent_q24)) return beyond;
  }
  for (std::uint32_t pi = 0; pi < sc.polygon_count; ++pi)
    if (sc.polygons[pi].count > max_polygon_vertices) return {scene_problem::polygon_vertices, pi, 0};
  return {scene_problem::none, 0, 0};
}

}  // namespace scanshade::core
