#include "scanshade/sim/quantise.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <glm/geometric.hpp>

#include "scanshade/core/frame_driver.hpp"
#include "scanshade/core/span_phong_fast.hpp"
#include "scanshade/core/validate.hpp"

namespace scanshade::sim {

namespace {

constexpr double two30 = 1073741824.0;
constexpr double convex_check_pairs = 67108864.0;  // 2^26 vertex-face pairs: convex_one_way's largest mesh

[[noreturn]] void fail(const std::string& file, const std::string& what) { throw input_error(file, 0, what); }

constexpr const char* ambient_message = "an ambient intensity above 64 is outside the fixed-point range";

std::int64_t to_udeg(double deg) { return std::llround(std::fmod(deg, 360.0) * 1e6); }

int exponent_for(double max_abs) {
  // smallest e with max_abs <= 2^e
  if (max_abs <= 0.0) return 0;
  return static_cast<int>(std::ceil(std::log2(max_abs)));
}

}  // namespace

std::int32_t to_q30(double v) { return static_cast<std::int32_t>(std::llround(std::clamp(v, -1.999999, 1.999999) * two30)); }
// Saturated far beyond any range the core takes (core::validate refuses such
// values), so that a scene out of range is quantised without overflow.
std::int64_t to_q24(double v) { return std::llround(std::clamp(v * 16777216.0, -4.0e18, 4.0e18)); }
std::int32_t to_q16(double v) {
  return static_cast<std::int32_t>(std::llround(std::clamp(v * 65536.0, -2147483647.0, 2147483647.0)));
}
std::int32_t snap_coordinate(double px) { return static_cast<std::int32_t>(std::llround(px * core::subpixel_one)); }
std::uint32_t depth_to_raw(double d) {
  return static_cast<std::uint32_t>(std::llround(std::clamp(d, 0.0, 1.0) * static_cast<double>(core::depth_far_raw)));
}

quantised_scene::quantised_scene(const scene_desc& d, const quantise_options& options) {
  const std::string& file = d.path;
  core::scene& s = scene_;
  s.out.width = d.output.width;
  s.out.height = d.output.height;
  for (int c = 0; c < 3; ++c) s.out.background[c] = static_cast<std::uint8_t>(d.output.background[static_cast<std::size_t>(c)]);
  s.out.dither = d.output.dither;

  // ---- camera
  const camera_desc& cd = d.camera;
  const glm::dvec3 f = glm::normalize(cd.target - cd.eye);
  const glm::dvec3 r = glm::normalize(glm::cross(f, cd.up));
  const glm::dvec3 u = glm::cross(r, f);
  const glm::dvec3 rows[3] = {r, u, -f};
  core::camera& cam = s.cam;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) cam.view[i][j] = to_q30(rows[i][j]);
    cam.view_translate[i] = to_q24(-glm::dot(rows[i], cd.eye));
  }
  cam.perspective = cd.projection == projection_kind::perspective;
  cam.centre_x = d.output.width * core::subpixel_one / 2;
  cam.centre_y = d.output.height * core::subpixel_one / 2;
  // image centre at W/2, H/2 pixels: stored as pixels, so odd sizes keep the half
  const double scale = cam.perspective ? (d.output.height / 2.0) / std::tan(cd.fov_y_deg * M_PI / 360.0)
                                       : d.output.height / cd.height_world;
  cam.scale_q8 = std::llround(std::min(scale * 256.0, 4.0e18));  // range: core::validate
  cam.near_q24 = to_q24(cd.near);
  cam.far_q24 = to_q24(cd.far);
  const double zf = static_cast<double>(core::depth_far_raw);
  cam.depth_k1 = std::llround(cd.far / (cd.far - cd.near) * zf);
  cam.depth_k2 = std::llround(cd.far * cd.near / (cd.far - cd.near) * zf * 16777216.0);
  cam.depth_ortho_q40 = std::llround(zf * 65536.0 / (cd.far - cd.near));
  cam.local_viewer = cd.local_viewer;

  // ---- lights (eye space; the screen-polygon copy reads them as eye-space vectors)
  auto make_light = [&](const light_desc& ld, bool through_view) {
    core::light l{};
    l.kind = ld.kind == light_kind::point ? core::light_kind::point : core::light_kind::directional;
    glm::dvec3 dir = -glm::normalize(ld.direction);
    glm::dvec3 pos = ld.position;
    if (through_view) {
      dir = glm::dvec3(glm::dot(rows[0], dir), glm::dot(rows[1], dir), glm::dot(rows[2], dir));
      pos = glm::dvec3(glm::dot(rows[0], pos - cd.eye), glm::dot(rows[1], pos - cd.eye), glm::dot(rows[2], pos - cd.eye));
    }
    const glm::dvec3 h = glm::normalize(dir + glm::dvec3(0, 0, 1));
    l.direction = {to_q30(dir.x), to_q30(dir.y), to_q30(dir.z)};
    const bool h_ok = glm::length(dir + glm::dvec3(0, 0, 1)) > 1e-9;
    l.half_vector = h_ok ? scanshade::vec3_q30{to_q30(h.x), to_q30(h.y), to_q30(h.z)} : scanshade::vec3_q30{0, 0, 0};
    for (int i = 0; i < 3; ++i) {
      l.position[i] = to_q24(pos[i]);
      l.intensity[i] = to_q16(ld.intensity[i]);
      l.attenuation[i] = to_q16(ld.attenuation[i]);
    }
    l.attenuated = l.kind == core::light_kind::point &&
                   !(ld.attenuation[0] == 1.0 && ld.attenuation[1] == 0.0 && ld.attenuation[2] == 0.0);
    return l;
  };
  for (const light_desc& ld : d.lights) {
    lights_.push_back(make_light(ld, true));
    polygon_lights_.push_back(make_light(ld, false));
  }

  // ---- materials, each with its specular table
  const std::uint32_t entries = std::max<std::uint32_t>(2, options.specular_table_entries);
  bool ambient_beyond = false;
  for (const material_desc& md : d.materials) {
    core::material m{};
    for (int c = 0; c < 3; ++c) {
      // The core scene holds ka * Ia * Od alone: the scene's own ambient Ia
      // is checked here, reported in the order it always was (after the
      // camera and the lights, before the objects).
      ambient_beyond = ambient_beyond || d.ambient[c] > 64.0;
      m.ambient[c] = to_q16(md.ka * d.ambient[c] * md.color[c]);
      m.diffuse[c] = to_q16(md.kd * md.color[c]);
    }
    m.specular = to_q16(md.ks * 255.0);
    m.model = md.ks <= 0.0 ? core::specular_model::none
                           : (md.specular == specular_model::blinn ? core::specular_model::blinn : core::specular_model::phong);
    // g over S in [s_min, 1]: t = n (1 - S) up to min(n, 16); beyond, (1 - t/n)^n < e^-16
    const double n = md.shininess;
    const double s_min = n <= 16.0 ? 0.0 : 1.0 - 16.0 / n;
    std::vector<std::int32_t> g(entries + 1);
    for (std::uint32_t i = 0; i <= entries; ++i) {
      const double sv = s_min + (1.0 - s_min) * i / entries;
      g[i] = static_cast<std::int32_t>(std::llround(std::pow(sv, n) * two30));
    }
    tables_.push_back(std::move(g));
    m.table.entries = entries;
    m.table.s_min = to_q30(s_min);
    m.table.index_scale = std::llround(entries * 65536.0 / (1.0 - s_min));
    materials_.push_back(m);
  }

  // ---- meshes and objects
  std::vector<double> reach;  // world units from the eye, per object
  for (const object_desc& od : d.objects) {
    const mesh_desc& md = od.mesh;
    double max_abs = 0.0, radius = 0.0;
    for (const auto& v : md.vertices) {
      for (int i = 0; i < 3; ++i) max_abs = std::max(max_abs, std::abs(v.position[i]));
      radius = std::max(radius, glm::length(v.position));
    }
    const int e = exponent_for(max_abs);
    const double inv = std::ldexp(1.0, -e);
    std::vector<core::mesh_vertex> verts;
    verts.reserve(md.vertices.size());
    for (const auto& v : md.vertices) {
      core::mesh_vertex mv{};
      for (int i = 0; i < 3; ++i) mv.position[i] = to_q30(v.position[i] * inv);
      mv.normal = {to_q30(v.normal.x), to_q30(v.normal.y), to_q30(v.normal.z)};
      verts.push_back(mv);
    }
    std::vector<core::mesh_face> faces;
    std::vector<std::uint32_t> indices;
    // A convex face with more corners than the core takes (a cylinder cap)
    // is cut by diagonals from its first corner into convex pieces; every
    // piece keeps the face's normal, centroid and index (for flat shading and
    // the reference).
    constexpr std::size_t max_corners = core::max_polygon_vertices - core::clip_planes;
    for (std::size_t fi = 0; fi < md.faces.size(); ++fi) {
      const auto& fc = md.faces[fi];
      glm::dvec3 c(0.0);
      for (const std::uint32_t v : fc.vertices) c += md.vertices[v].position;
      c /= static_cast<double>(fc.vertices.size());
      const std::size_t n = fc.vertices.size();
      for (std::size_t a = 1; a + 1 < n;) {
        const std::size_t b = std::min(n - 1, a + max_corners - 2);  // piece: corner 0 and corners a..b
        core::mesh_face mf{};
        mf.first_index = static_cast<std::uint32_t>(indices.size());
        indices.push_back(fc.vertices[0]);
        for (std::size_t k = a; k <= b; ++k) indices.push_back(fc.vertices[k]);
        mf.count = static_cast<std::uint32_t>(indices.size() - mf.first_index);
        mf.source_face = static_cast<std::uint32_t>(fi);
        mf.normal = {to_q30(fc.normal.x), to_q30(fc.normal.y), to_q30(fc.normal.z)};
        for (int i = 0; i < 3; ++i) mf.centroid[i] = to_q30(c[i] * inv);
        faces.push_back(mf);
        a = b;
      }
    }
    mesh_vertices_.push_back(std::move(verts));
    mesh_faces_.push_back(std::move(faces));
    mesh_indices_.push_back(std::move(indices));
    core::mesh cm{};
    cm.position_exponent = e;
    meshes_.push_back(cm);

    core::object ob{};
    ob.mesh = static_cast<std::uint32_t>(meshes_.size() - 1);
    ob.material = static_cast<std::uint32_t>(od.material);
    ob.mode = od.shading == shading_mode::flat ? core::shading::flat
                                               : (od.shading == shading_mode::phong ? core::shading::phong : core::shading::gouraud);
    ob.two_sided = od.two_sided;
    for (int i = 0; i < 3; ++i) {
      ob.rotate_udeg[i] = to_udeg(od.rotate_deg[i]);
      ob.spin_udeg[i] = to_udeg(od.spin_deg_per_frame[i]);
      ob.translate[i] = to_q24(od.translate[i]);
    }
    const double smax = std::max({std::abs(od.scale.x), std::abs(od.scale.y), std::abs(od.scale.z)});
    reach.push_back(glm::length(od.translate - cd.eye) + smax * radius);  // for core::validate's message
    const int ea = exponent_for(smax * std::ldexp(1.0, e));
    const double inv_max = std::max({1.0 / std::abs(od.scale.x), 1.0 / std::abs(od.scale.y), 1.0 / std::abs(od.scale.z)});
    for (int i = 0; i < 3; ++i) {
      ob.scale[i] = to_q30(od.scale[i] * std::ldexp(1.0, e - ea));
      ob.normal_scale[i] = to_q30((1.0 / od.scale[i]) / inv_max);
    }
    ob.uniform_scale = od.scale.x == od.scale.y && od.scale.y == od.scale.z;
    ob.matrix_exponent = ea;
    objects_.push_back(ob);
  }

  // ---- screen polygons
  for (const screen_polygon_desc& pd : d.polygons) {
    core::screen_polygon sp{};
    sp.first_vertex = static_cast<std::uint32_t>(polygon_vertices_.size());
    sp.count = static_cast<std::uint32_t>(pd.vertices.size());
    sp.mode = pd.shading == shading_mode::flat ? core::shading::flat
                                               : (pd.shading == shading_mode::phong ? core::shading::phong : core::shading::gouraud);
    sp.lit = pd.lit;
    sp.material = pd.lit ? static_cast<std::uint32_t>(pd.material) : 0;
    for (int c = 0; c < 3; ++c) sp.flat_rgb[c] = to_q16(pd.flat_intensity[c]);
    sp.flat_normal = {to_q30(pd.flat_normal.x), to_q30(pd.flat_normal.y), to_q30(pd.flat_normal.z)};
    for (const auto& v : pd.vertices) {
      core::screen_polygon_vertex pv{};
      pv.x = snap_coordinate(v.x);
      pv.y = snap_coordinate(v.y);
      pv.z = depth_to_raw(v.depth);
      for (int c = 0; c < 3; ++c) pv.rgb[c] = to_q16(v.intensity[c]);
      pv.normal = {to_q30(v.normal.x), to_q30(v.normal.y), to_q30(v.normal.z)};
      polygon_vertices_.push_back(pv);
    }
    polygons_.push_back(sp);
  }
  {
    const double tol = options.phong_tolerance >= 0.0 ? options.phong_tolerance : d.render.phong_tolerance;
    scene_.fast_phong_tolerance_q16 = static_cast<std::int32_t>(std::llround(std::min(tol, 255.0) * 65536.0));
  }
  link();
  depth_test_ = d.render.depth_test;
  if (!depth_test_) {
    const char* why = objects_.size() != 1  ? "it has more than one object"
                      : !polygons_.empty()   ? "it has screen polygons"
                      : objects_[0].two_sided ? "its object is two-sided"
                      : static_cast<double>(mesh_faces_[objects_[0].mesh].size()) *
                                static_cast<double>(mesh_vertices_[objects_[0].mesh].size()) > convex_check_pairs
                          ? "its object's mesh is too large to check for convexity (more than 2^26 vertex-face pairs)"
                      : !convex_one_way(objects_[0].mesh)
                          ? "its object's mesh is not convex (a vertex lies in front of a face's plane) or its faces turn both ways"
                          : nullptr;
    if (why != nullptr)
      throw input_error(d.path, d.render.depth_test_line,
                        std::string("[render]: depth_test = false needs one convex object drawn one-sided and nothing else, "
                                    "whose front faces cannot overlap; ") + why);
  }

  // The range checks of the core, on the values it will read; the message
  // names what the scene file says.
  const core::scene_check check = core::validate(scene_);
  const bool camera_or_light = check.problem == core::scene_problem::camera_magnification ||
                               check.problem == core::scene_problem::camera_far ||
                               check.problem == core::scene_problem::light_distance ||
                               check.problem == core::scene_problem::light_intensity;
  if (ambient_beyond && !camera_or_light) fail(file, ambient_message);
  switch (check.problem) {
    case core::scene_problem::none: break;
    case core::scene_problem::image_size:
      fail(file, "[output] " + std::to_string(d.output.width) + " x " + std::to_string(d.output.height) +
                     " pixels: each side must be 1 to " + std::to_string(core::max_image_px));
    case core::scene_problem::camera_magnification: fail(file, "the camera magnifies too much for the fixed-point range");
    case core::scene_problem::camera_far:
      fail(file, "[camera] far = " + std::to_string(cd.far) + " is beyond the fixed-point range (at most 512 world units)");
    case core::scene_problem::light_distance:
      fail(file, "a point light is more than 512 world units from the eye (the fixed-point range)");
    case core::scene_problem::light_intensity: fail(file, "a light intensity above 64 is outside the fixed-point range");
    case core::scene_problem::object_reach: {
      char text[64];
      std::snprintf(text, sizeof text, "%.1f", reach[check.index]);
      // [[object]] numbers as the loader counts them: 1 is the first
      fail(d.objects[check.index].source, "[[object]] " + std::to_string(check.index + 1) + ": it reaches " + text +
                                             " world units from the eye; the fixed-point range is 512");
    }
    case core::scene_problem::polygon_vertices:
      fail(d.polygons[check.index].source,
           "a polygon has " + std::to_string(polygons_[check.index].count) + " vertices; at most 64");
  }
}

void quantised_scene::link() {
  for (std::size_t i = 0; i < meshes_.size(); ++i) {
    meshes_[i].vertices = mesh_vertices_[i].data();
    meshes_[i].vertex_count = static_cast<std::uint32_t>(mesh_vertices_[i].size());
    meshes_[i].faces = mesh_faces_[i].data();
    meshes_[i].face_count = static_cast<std::uint32_t>(mesh_faces_[i].size());
    meshes_[i].indices = mesh_indices_[i].data();
  }
  for (std::size_t i = 0; i < materials_.size(); ++i) materials_[i].table.g = tables_[i].data();
  scene_.materials = materials_.data();
  scene_.material_count = static_cast<std::uint32_t>(materials_.size());
  scene_.lights = lights_.data();
  scene_.polygon_lights = polygon_lights_.data();
  scene_.light_count = static_cast<std::uint32_t>(lights_.size());
  scene_.meshes = meshes_.data();
  scene_.mesh_count = static_cast<std::uint32_t>(meshes_.size());
  scene_.objects = objects_.data();
  scene_.object_count = static_cast<std::uint32_t>(objects_.size());
  scene_.polygons = polygons_.data();
  scene_.polygon_count = static_cast<std::uint32_t>(polygons_.size());
  scene_.polygon_vertices = polygon_vertices_.data();
}

std::uint32_t quantised_scene::total_object_vertices() const {
  std::uint32_t n = 0;
  for (const auto& o : objects_) n += static_cast<std::uint32_t>(mesh_vertices_[o.mesh].size());
  return n;
}

std::uint32_t quantised_scene::total_face_vertices() const {
  std::uint32_t n = 0;
  for (const auto& f : mesh_faces_)
    for (const auto& fc : f) n += fc.count + core::clip_planes;
  n += static_cast<std::uint32_t>(polygon_vertices_.size());
  return n + core::max_polygon_vertices;
}

std::uint32_t quantised_scene::total_polygons() const {
  std::uint32_t n = static_cast<std::uint32_t>(polygons_.size());
  for (const auto& f : mesh_faces_) n += static_cast<std::uint32_t>(f.size());
  return n;
}

// Whether object ob may cross a clip plane (near, far, a guard-band side) in
// some frame. It turns about its own origin, so every frame's vertices lie in
// one sphere: centre the eye-space origin of the object, radius its farthest
// scaled vertex. The sphere is widened by a margin far above the fixed-point
// rounding of the pose (Q30 matrices, Q24 positions), so "no" is certain.
bool quantised_scene::may_clip(const core::object& ob) const {
  const core::camera& cam = scene_.cam;
  const double q24 = std::ldexp(1.0, -24), q30 = std::ldexp(1.0, -30);
  double r2 = 0;
  const double unit = std::ldexp(1.0, ob.matrix_exponent) * q30 * q30;  // scale * position -> eye units
  for (const core::mesh_vertex& v : mesh_vertices_[ob.mesh]) {
    double d2 = 0;
    for (int i = 0; i < 3; ++i) {
      const double a = static_cast<double>(ob.scale[i]) * v.position[i] * unit;
      d2 += a * a;
    }
    r2 = std::max(r2, d2);
  }
  double c[3];
  for (int i = 0; i < 3; ++i) {
    double t = 0;
    for (int k = 0; k < 3; ++k) t += static_cast<double>(cam.view[i][k]) * q30 * static_cast<double>(ob.translate[k]) * q24;
    c[i] = t + static_cast<double>(cam.view_translate[i]) * q24;
  }
  const double margin = 1e-3 * (1.0 + std::sqrt(r2) + std::abs(c[0]) + std::abs(c[1]) + std::abs(c[2]));
  const double r = std::sqrt(r2) + margin;
  const double w_min = -c[2] - r, w_max = -c[2] + r;
  if (w_min < static_cast<double>(cam.near_q24) * q24 + margin || w_max > static_cast<double>(cam.far_q24) * q24 - margin)
    return true;
  const double px_per_unit = static_cast<double>(cam.scale_q8) / 256.0;  // at w = 1 (perspective)
  const double reach = std::max(std::abs(c[0]), std::abs(c[1])) + r;      // |x|, |y| of any point of the sphere
  const double guard = core::guard_band_px;
  return cam.perspective ? px_per_unit * reach > guard * w_min : px_per_unit * reach > guard;
}

// Whether no two faces of mesh m that face the eye can cover one point, in
// any pose, before snapping: true when the mesh is convex and its faces all
// turn one way (all out, or all in, by their winding, with their stored
// normals agreeing). A line of sight meets a convex body's surface where it
// enters and where it leaves, once each, and only one of the two faces
// there faces the eye; an affine pose (a mirror flips every face alike) and
// the projection keep both properties, and clipping only cuts faces.
// Snapping the corners to the 1/16 px grid can still fold a face that is
// nearly edge-on over another at the outline (tests/test_features.cpp
// measures how rarely, and by how much). Checked on the quantised
// positions: every vertex on the inner side of every face's plane, up to
// 2^-20 of the mesh's extent (quantisation moves a coplanar corner off its
// face's plane by a few Q30 LSB). O(faces x vertices): the caller takes
// meshes of at most convex_check_pairs.
bool quantised_scene::convex_one_way(std::uint32_t m) const {
  const auto& verts = mesh_vertices_[m];
  const auto& faces = mesh_faces_[m];
  const auto& idx = mesh_indices_[m];
  if (faces.empty()) return false;
  double extent = 0;
  for (const auto& v : verts)
    for (double c : v.position) extent = std::max(extent, std::abs(c));
  const double tol = extent * std::ldexp(1.0, -20);
  int turn = 0;  // +1: every face so far turns out (all vertices behind it), -1: in
  for (const auto& fc : faces) {
    // the face's plane: Newell's normal of its corners (exact for a planar
    // polygon, the best fit of a nearly planar one), through their centroid
    double n[3] = {0, 0, 0}, c[3] = {0, 0, 0};
    for (std::uint32_t k = 0; k < fc.count; ++k) {
      const auto& p = verts[idx[fc.first_index + k]].position;
      const auto& q = verts[idx[fc.first_index + (k + 1) % fc.count]].position;
      n[0] += (static_cast<double>(p[1]) - q[1]) * (static_cast<double>(p[2]) + q[2]);
      n[1] += (static_cast<double>(p[2]) - q[2]) * (static_cast<double>(p[0]) + q[0]);
      n[2] += (static_cast<double>(p[0]) - q[0]) * (static_cast<double>(p[1]) + q[1]);
      for (int i = 0; i < 3; ++i) c[i] += p[i];
    }
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len == 0) continue;  // no area in any pose: draws nothing
    for (int i = 0; i < 3; ++i) { n[i] /= len; c[i] /= fc.count; }
    // a clipped face faces by its stored normal, an unclipped one by its winding: they must agree
    if (!(n[0] * fc.normal.x + n[1] * fc.normal.y + n[2] * fc.normal.z > 0)) return false;
    double lo = 0, hi = 0;
    for (const auto& v : verts) {
      const double d = n[0] * (v.position[0] - c[0]) + n[1] * (v.position[1] - c[1]) + n[2] * (v.position[2] - c[2]);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const int t = hi <= tol ? 1 : (lo >= -tol ? -1 : 0);
    if (t == 0 || (turn != 0 && t != turn)) return false;
    turn = t;
  }
  return turn != 0;
}

core::features quantised_scene::needed_features(core::pixel_format format) const {
  core::features f{};
  f.flat = f.gouraud = f.phong = false;
  for (const auto& o : objects_) {
    f.flat |= o.mode == core::shading::flat;
    f.gouraud |= o.mode == core::shading::gouraud;
    f.phong |= o.mode == core::shading::phong;
  }
  for (const auto& p : polygons_) {
    f.flat |= p.mode == core::shading::flat;
    f.gouraud |= p.mode == core::shading::gouraud || (p.mode == core::shading::phong && !p.lit);
    f.phong |= p.mode == core::shading::phong && p.lit;
  }
  f.specular = f.blinn = f.phong_specular = false;
  for (const auto& m : materials_) {
    f.blinn |= m.model == core::specular_model::blinn;
    f.phong_specular |= m.model == core::specular_model::phong;
  }
  f.specular = f.blinn || f.phong_specular;
  f.directional = f.point = false;
  for (const auto& l : lights_) {
    f.directional |= l.kind == core::light_kind::directional;
    f.point |= l.kind == core::light_kind::point;
  }
  f.local_viewer = scene_.cam.local_viewer;
  bool grey = true;
  for (const auto& m : materials_)
    grey = grey && m.ambient[0] == m.ambient[1] && m.ambient[1] == m.ambient[2] && m.diffuse[0] == m.diffuse[1] &&
           m.diffuse[1] == m.diffuse[2];
  for (const auto& l : lights_) grey = grey && l.intensity[0] == l.intensity[1] && l.intensity[1] == l.intensity[2];
  for (const auto& v : polygon_vertices_) grey = grey && v.rgb[0] == v.rgb[1] && v.rgb[1] == v.rgb[2];
  f.color = !grey;
  f.depth_test = depth_test_;  // false only where the scene says so (checked at load)
  f.format = format;
  f.dither = core::is_rgb565(format) && scene_.out.dither;
  f.screen_polygons = !polygons_.empty();
  f.two_sided = f.non_uniform_scale = f.clipping = false;
  for (const auto& o : objects_) {
    f.two_sided = f.two_sided || o.two_sided;
    f.non_uniform_scale = f.non_uniform_scale || !o.uniform_scale;
    f.clipping = f.clipping || may_clip(o);
  }
  // clipping a convex polygon adds at most one vertex per plane
  std::uint32_t most = 3;
  for (const auto& o : objects_)
    for (const auto& fc : mesh_faces_[o.mesh]) most = std::max(most, fc.count + (f.clipping ? core::clip_planes : 0));
  for (const auto& p : polygons_) most = std::max(most, p.count);
  f.polygon_vertices = static_cast<int>(std::min(most, core::max_polygon_vertices));
  // fast Phong only where set-up can take it (setup_phong_fast): a Phong scene whose tolerance
  // passes the margin, directional lights only, the viewer at infinity; elsewhere it is dead code
  f.fast_phong = f.phong && scene_.fast_phong_tolerance_q16 > core::fast_phong_margin_q16 && !f.point && !f.local_viewer;
  // a polygon's ref in 16-bit indices where every polygon and object has one (core::narrow_ref)
  f.wide_indices = !core::narrow_refs_fit(core::capacity(core::limits_of(scene_, 0)));
  return f;
}

}  // namespace scanshade::sim
