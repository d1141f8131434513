#include "scanshade/sim/bake.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>

#include "scanshade/core/frame_driver.hpp"
#include "scanshade/core/scene.hpp"

namespace scanshade::sim {

namespace {

const char* b(bool v) { return v ? "true" : "false"; }

std::string v3(const vec3_q30& v) {
  return "{" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + "}";
}
template <typename T>
std::string arr(const T* a, int n) {
  std::string s = "{";
  for (int i = 0; i < n; ++i) {
    if (i) s += ", ";
    s += std::to_string(a[i]);
    if constexpr (sizeof(T) == 8) s += "LL";
  }
  return s + "}";
}
const char* shading_name(core::shading m) {
  switch (m) {
    case core::shading::flat: return "scanshade::core::shading::flat";
    case core::shading::gouraud: return "scanshade::core::shading::gouraud";
    case core::shading::phong: return "scanshade::core::shading::phong";
  }
  return "";
}
const char* model_name(core::specular_model m) {
  switch (m) {
    case core::specular_model::none: return "scanshade::core::specular_model::none";
    case core::specular_model::phong: return "scanshade::core::specular_model::phong";
    case core::specular_model::blinn: return "scanshade::core::specular_model::blinn";
  }
  return "";
}
const char* format_name(core::pixel_format f) {
  switch (f) {
    case core::pixel_format::rgb565: return "scanshade::core::pixel_format::rgb565";
    case core::pixel_format::rgb565_be: return "scanshade::core::pixel_format::rgb565_be";
    case core::pixel_format::rgb888: return "scanshade::core::pixel_format::rgb888";
  }
  return "";
}

void light_array(std::ostringstream& o, const char* name, const core::light* ls, std::uint32_t n) {
  if (n == 0) return;
  o << "inline constexpr scanshade::core::light " << name << "[] = {\n";
  for (std::uint32_t i = 0; i < n; ++i) {
    const core::light& l = ls[i];
    o << "  {.kind = " << (l.kind == core::light_kind::point ? "scanshade::core::light_kind::point" : "scanshade::core::light_kind::directional")
      << ", .direction = " << v3(l.direction) << ", .half_vector = " << v3(l.half_vector)
      << ", .position = " << arr(l.position, 3) << ", .intensity = " << arr(l.intensity, 3)
      << ", .attenuation = " << arr(l.attenuation, 3) << ", .attenuated = " << b(l.attenuated) << "},\n";
  }
  o << "};\n";
}

}  // namespace

std::string bake_header(const quantised_scene& q, const bake_options& opt) {
  const core::scene& s = q.scene();
  const core::features f = q.needed_features(core::pixel_format::rgb565);
  const core::scene_limits lim = core::limits_of(s, 0);
  std::ostringstream o;
  o << "// Baked by scanshade-bake from " << opt.source << ": do not edit (regenerated at build time).\n"
    << "// The scene as the simulator quantises it (sim/src/quantise.cpp), as const data for flash.\n"
    << "#pragma once\n\n#include <cstdint>\n\n#include \"scanshade/core/features.hpp\"\n#include \"scanshade/core/frame_driver.hpp\"\n#include \"scanshade/core/scene.hpp\"\n\n"
    << "namespace " << opt.name_space << " {\n\n";

  // What the scene needs (quantised_scene::needed_features, as frame_renderer
  // derives it); span_lanes stays the target's own.
  o << "inline constexpr scanshade::core::features features = [] {\n  scanshade::core::features f;\n"
    << "  f.flat = " << b(f.flat) << ";\n  f.gouraud = " << b(f.gouraud) << ";\n  f.phong = " << b(f.phong) << ";\n"
    << "  f.specular = " << b(f.specular) << ";\n  f.blinn = " << b(f.blinn) << ";\n  f.phong_specular = " << b(f.phong_specular) << ";\n"
    << "  f.directional = " << b(f.directional) << ";\n  f.point = " << b(f.point) << ";\n  f.local_viewer = " << b(f.local_viewer) << ";\n"
    << "  f.color = " << b(f.color) << ";\n  f.depth_test = " << b(f.depth_test) << ";\n  f.dither = " << b(f.dither) << ";\n"
    << "  f.screen_polygons = " << b(f.screen_polygons) << ";\n  f.two_sided = " << b(f.two_sided) << ";\n"
    << "  f.non_uniform_scale = " << b(f.non_uniform_scale) << ";\n  f.clipping = " << b(f.clipping) << ";\n"
    << "  f.polygon_vertices = " << f.polygon_vertices << ";\n  f.fast_phong = " << b(f.fast_phong) << ";\n"
    << "  f.wide_indices = " << b(f.wide_indices) << ";\n  f.format = " << format_name(f.format) << ";\n"
    << "  f.span_bits = " << f.span_bits << ";\n  f.renormalise_newton = " << f.renormalise_newton << ";\n  return f;\n}();\n\n";

  // The frame memory: the scene's limits, which core::capacity turns into
  // the sizes of core::frame_work's arrays.
  o << "inline constexpr int width = " << s.out.width << ";\ninline constexpr int height = " << s.out.height << ";\n"
    << "// core::limits_of(scene, band_lines)" << (f.clipping ? "" : ", without room for clipping (no face may clip)")
    << "; active_polygons and kept_setups 0 (every polygon): a board sets what it can hold\n"
    << "constexpr scanshade::core::scene_limits limits(std::uint32_t band_lines) {\n"
    << "  scanshade::core::scene_limits l{" << lim.mesh_vertices << ", " << lim.faces << ", " << lim.face_vertices << ", "
    << lim.screen_polygons << ", " << lim.screen_vertices << ", " << lim.width << ", " << lim.height << ", band_lines};\n"
    << "  l.may_clip = " << b(f.clipping) << ";\n  l.two_sided_face_vertices = " << lim.two_sided_face_vertices
    << ";\n  l.objects = " << lim.objects << ";\n  l.two_sided_faces = " << lim.two_sided_faces
    << ";\n  return l;\n}\n\n";

  // Materials and their specular tables (a material without specular has none).
  for (std::uint32_t i = 0; i < s.material_count; ++i) {
    const core::material& m = s.materials[i];
    if (m.model == core::specular_model::none) continue;
    o << "inline constexpr std::int32_t specular_table_" << i << "[" << m.table.entries + 1 << "] = {";
    for (std::uint32_t k = 0; k <= m.table.entries; ++k) o << (k % 12 == 0 ? "\n  " : " ") << m.table.g[k] << ",";
    o << "\n};\n";
  }
  o << "inline constexpr scanshade::core::material materials[] = {\n";
  for (std::uint32_t i = 0; i < s.material_count; ++i) {
    const core::material& m = s.materials[i];
    const bool table = m.model != core::specular_model::none;
    o << "  {.ambient = " << arr(m.ambient, 3) << ", .diffuse = " << arr(m.diffuse, 3) << ", .specular = " << m.specular
      << ", .model = " << model_name(m.model) << ", .table = {.g = "
      << (table ? "specular_table_" + std::to_string(i) : std::string("nullptr")) << ", .entries = " << (table ? m.table.entries : 0)
      << ", .s_min = " << m.table.s_min << ", .index_scale = " << m.table.index_scale << "LL}},\n";
  }
  o << "};\n";
  light_array(o, "lights", s.lights, s.light_count);
  light_array(o, "polygon_lights", s.polygon_lights, s.light_count);

  // Meshes.
  for (std::uint32_t i = 0; i < s.mesh_count; ++i) {
    const core::mesh& me = s.meshes[i];
    o << "\ninline constexpr scanshade::core::mesh_vertex mesh" << i << "_vertices[] = {\n";
    for (std::uint32_t k = 0; k < me.vertex_count; ++k)
      o << "  {" << arr(me.vertices[k].position, 3) << ", " << v3(me.vertices[k].normal) << "},\n";
    o << "};\ninline constexpr scanshade::core::mesh_face mesh" << i << "_faces[] = {\n";
    std::uint32_t index_count = 0;
    for (std::uint32_t k = 0; k < me.face_count; ++k) {
      const core::mesh_face& fc = me.faces[k];
      index_count = std::max(index_count, fc.first_index + fc.count);
      o << "  {" << fc.first_index << ", " << fc.count << ", " << v3(fc.normal) << ", " << arr(fc.centroid, 3) << ", "
        << fc.source_face << "},\n";
    }
    o << "};\ninline constexpr std::uint32_t mesh" << i << "_indices[] = {";
    for (std::uint32_t k = 0; k < index_count; ++k) o << (k % 16 == 0 ? "\n  " : " ") << me.indices[k] << ",";
    o << "\n};\n";
  }
  if (s.mesh_count > 0) {
    o << "inline constexpr scanshade::core::mesh meshes[] = {\n";
    for (std::uint32_t i = 0; i < s.mesh_count; ++i)
      o << "  {mesh" << i << "_vertices, " << s.meshes[i].vertex_count << ", mesh" << i << "_faces, " << s.meshes[i].face_count
        << ", mesh" << i << "_indices, " << s.meshes[i].position_exponent << "},\n";
    o << "};\n";
  }

  // Objects.
  if (s.object_count > 0) {
    o << "\ninline constexpr scanshade::core::object objects[] = {\n";
    for (std::uint32_t i = 0; i < s.object_count; ++i) {
      const core::object& ob = s.objects[i];
      o << "  {.mesh = " << ob.mesh << ", .material = " << ob.material << ", .mode = " << shading_name(ob.mode)
        << ", .two_sided = " << b(ob.two_sided) << ", .rotate_udeg = " << arr(ob.rotate_udeg, 3)
        << ", .spin_udeg = " << arr(ob.spin_udeg, 3) << ", .scale = " << arr(ob.scale, 3)
        << ", .normal_scale = " << arr(ob.normal_scale, 3) << ", .uniform_scale = " << b(ob.uniform_scale)
        << ", .matrix_exponent = " << ob.matrix_exponent << ", .translate = " << arr(ob.translate, 3) << "},\n";
    }
    o << "};\n";
  }

  // Screen polygons.
  std::uint32_t polygon_vertex_count = 0;
  for (std::uint32_t i = 0; i < s.polygon_count; ++i)
    polygon_vertex_count = std::max(polygon_vertex_count, s.polygons[i].first_vertex + s.polygons[i].count);
  if (s.polygon_count > 0) {
    o << "\ninline constexpr scanshade::core::screen_polygon_vertex polygon_vertices[] = {\n";
    for (std::uint32_t k = 0; k < polygon_vertex_count; ++k) {
      const core::screen_polygon_vertex& v = s.polygon_vertices[k];
      o << "  {" << v.x << ", " << v.y << ", " << v.z << "u, " << arr(v.rgb, 3) << ", " << v3(v.normal) << "},\n";
    }
    o << "};\ninline constexpr scanshade::core::screen_polygon polygons[] = {\n";
    for (std::uint32_t i = 0; i < s.polygon_count; ++i) {
      const core::screen_polygon& p = s.polygons[i];
      o << "  {.first_vertex = " << p.first_vertex << ", .count = " << p.count << ", .mode = " << shading_name(p.mode)
        << ", .lit = " << b(p.lit) << ", .material = " << p.material << ", .flat_rgb = " << arr(p.flat_rgb, 3)
        << ", .flat_normal = " << v3(p.flat_normal) << "},\n";
    }
    o << "};\n";
  }

  // The scene.
  const core::camera& c = s.cam;
  o << "\ninline constexpr scanshade::core::scene scene = {\n"
    << "  .out = {.width = " << s.out.width << ", .height = " << s.out.height << ", .background = {" << int{s.out.background[0]}
    << ", " << int{s.out.background[1]} << ", " << int{s.out.background[2]} << "}, .dither = " << b(s.out.dither) << "},\n"
    << "  .cam = {.perspective = " << b(c.perspective) << ", .centre_x = " << c.centre_x << ", .centre_y = " << c.centre_y
    << ", .scale_q8 = " << c.scale_q8 << "LL, .near_q24 = " << c.near_q24 << "LL, .far_q24 = " << c.far_q24
    << "LL,\n          .depth_k1 = " << c.depth_k1 << "LL, .depth_k2 = " << c.depth_k2 << "LL, .depth_ortho_q40 = " << c.depth_ortho_q40
    << "LL,\n          .view = {" << arr(c.view[0], 3) << ", " << arr(c.view[1], 3) << ", " << arr(c.view[2], 3) << "}, .view_translate = "
    << arr(c.view_translate, 3) << ", .local_viewer = " << b(c.local_viewer) << "},\n"
    << "  .materials = " << (s.material_count ? "materials" : "nullptr") << ", .material_count = " << s.material_count << ",\n"
    << "  .lights = " << (s.light_count ? "lights" : "nullptr") << ", .light_count = " << s.light_count << ",\n"
    << "  .polygon_lights = " << (s.light_count ? "polygon_lights" : "nullptr") << ",\n"
    << "  .meshes = " << (s.mesh_count ? "meshes" : "nullptr") << ", .mesh_count = " << s.mesh_count << ",\n"
    << "  .objects = " << (s.object_count ? "objects" : "nullptr") << ", .object_count = " << s.object_count << ",\n"
    << "  .polygons = " << (s.polygon_count ? "polygons" : "nullptr") << ", .polygon_count = " << s.polygon_count << ",\n"
    << "  .polygon_vertices = " << (s.polygon_count ? "polygon_vertices" : "nullptr") << ",\n"
    << "  .fast_phong_tolerance_q16 = " << s.fast_phong_tolerance_q16 << ",\n};\n\n"
    << "}  // namespace " << opt.name_space << "\n";
  return o.str();
}

}  // namespace scanshade::sim
