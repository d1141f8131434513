// Scene files: TOML (toml++) -> scene_desc, every key checked against its
// range, every error naming file, line, key, value and the allowed range.
#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <utility>

#include <glm/geometric.hpp>

#include "scanshade/core/frame.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/sim/mesh_build.hpp"
#include "scanshade/sim/obj_mesh.hpp"
#include "scanshade/sim/polygon_split.hpp"
#include "scanshade/sim/primitives.hpp"
#include "scanshade/sim/scene_desc.hpp"
#include "scanshade/sim/toml_source.hpp"

namespace scanshade::sim {

std::string input_error::message() const {
  if (line_ > 0) return file_ + ":" + std::to_string(line_) + ": " + what();
  return file_ + ": " + what();
}

namespace {

namespace fs = std::filesystem;

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double max_world = 1e6;   // |coordinate| in world or object space
constexpr double max_screen = 1e7;  // |x|, |y| of a screen-space polygon

std::string number_text(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e15) {
    return std::to_string(static_cast<long long>(v));
  }
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// The value as a person wrote it, for messages: numbers other than integers
// and arrays as they are in the file (240.0 stays 240.0).
std::string describe(const toml::node& n) {
  if (auto i = n.as_integer()) return std::to_string(i->get());
  if (n.is_floating_point() || n.is_array())
    if (const std::optional<std::string> text = source_text(n)) return *text;
  if (auto f = n.as_floating_point()) return number_text(f->get());
  if (auto s = n.as_string()) return "\"" + s->get() + "\"";
  if (auto b = n.as_boolean()) return b->get() ? "true" : "false";
  if (n.is_table()) return "a table";
  if (n.is_array()) return "an array";
  return "a date/time";
}

// A closed or half-open interval of allowed numbers.
struct range {
  double lo = -inf, hi = inf;
  bool lo_open = false;

  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && v <= hi; }
  std::string text() const {
    if (hi == inf) return std::string(lo_open ? "> " : ">= ") + number_text(lo);
    if (lo_open) return "> " + number_text(lo) + " and <= " + number_text(hi);
    return number_text(lo) + ".." + number_text(hi);
  }
};
constexpr range any_world{-max_world, max_world};
// Light and ambient intensities: sums above 1 saturate, and the fixed-point
// light terms (Q16, times 255) stay inside int32 up to 64.
constexpr range light_intensity{0.0, 64.0};
// Faces in one scene (a bound on load time and memory for any input).
constexpr std::size_t max_scene_faces = 1'000'000;
// The fixed-point core's eye-space range (core::max_world_extent).
constexpr range far_plane{0.0, 512.0, true};
constexpr range positive_world{0.0, max_world, true};
constexpr range unit_interval{0.0, 1.0};

// One TOML table being read: remembers which keys were asked for, so that
// finish() can name the first key nobody asked for.
class table_reader {
 public:
  table_reader(const toml::table& t, const std::string& file, std::string context)
      : t_(t), file_(file), context_(std::move(context)) {}

  const std::string& context() const { return context_; }
  int line() const { return line_of(t_); }
  const toml::node* get(std::string_view key) {
    known_.emplace(key);
    return t_.get(key);
  }
  bool has(std::string_view key) {
    known_.emplace(key);
    return t_.contains(key);
  }

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw input_error(file_, line, context_.empty() ? what : context_ + ": " + what);
  }
  [[noreturn]] void fail(const toml::node& n, const std::string& what) const { fail(line_of(n), what); }

  double number_value(const toml::node& n, const std::string& name, range r) const {
    double v = 0.0;
    if (auto i = n.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (auto f = n.as_floating_point()) {
      v = f->get();
    } else {
      fail(n, name + " = " + describe(n) + " must be a number");
    }
    if (!std::isfinite(v)) fail(n, name + " = " + describe(n) + " is not a finite number");
    if (!r.contains(v)) {
      const bool interval = !r.lo_open && r.hi != inf;
      fail(n, name + " = " + describe(n) + (interval ? " is outside " : " must be ") + r.text());
    }
    return v;
  }

  double number(std::string_view key, range r, double fallback) {
    const toml::node* n = get(key);
    return n ? number_value(*n, std::string(key), r) : fallback;
  }

  int integer(std::string_view key, int lo, int hi, int fallback) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    const std::string name(key);
    auto i = n->as_integer();
    if (!i) fail(*n, name + " = " + describe(*n) + " must be an integer");
    const std::int64_t v = i->get();
    if (v < lo || v > hi) {
      fail(*n, name + " = " + describe(*n) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
    }
    return static_cast<int>(v);
  }

  bool boolean(std::string_view key, bool fallback) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    auto b = n->as_boolean();
    if (!b) fail(*n, std::string(key) + " = " + describe(*n) + " must be true or false");
    return b->get();
  }

  std::optional<std::string> string(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    auto s = n->as_string();
    if (!s) fail(*n, std::string(key) + " = " + describe(*n) + " must be a string");
    return s->get();
  }

  template <class E>
  E choice(std::string_view key, std::initializer_list<std::pair<const char*, E>> options, E fallback) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    std::string allowed;
    for (const auto& [name, value] : options) {
      if (auto s = n->as_string(); s && s->get() == name) return value;
      allowed += (allowed.empty() ? "\"" : ", \"") + std::string(name) + "\"";
    }
    fail(*n, std::string(key) + " = " + describe(*n) + " must be one of " + allowed);
  }

  // `want` names what the elements are, when a count alone does not say it
  // ("one per vertex (3)").
  const toml::array& array_of(const toml::node& n, const std::string& name, std::size_t min_size,
                              std::size_t max_size, const std::string& want_text = {}) const {
    auto a = n.as_array();
    const std::string want = !want_text.empty()      ? want_text
                             : min_size == max_size ? "an array of " + std::to_string(min_size)
                                                    : "an array of at least " + std::to_string(min_size);
    if (!a) fail(n, name + " = " + describe(n) + " must be " + want);
    if (a->size() < min_size || a->size() > max_size) {
      fail(n, name + " has " + std::to_string(a->size()) + (a->size() == 1 ? " element" : " elements") + ", must be " + want);
    }
    return *a;
  }

  glm::dvec3 vec3_value(const toml::node& n, const std::string& name, range r) const {
    const toml::array& a = array_of(n, name, 3, 3);
    glm::dvec3 v;
    for (int c = 0; c < 3; ++c) {
      v[c] = number_value(*a.get(static_cast<std::size_t>(c)), name + "[" + std::to_string(c) + "]", r);
    }
    return v;
  }

  glm::dvec3 vec3(std::string_view key, range r, glm::dvec3 fallback) {
    const toml::node* n = get(key);
    return n ? vec3_value(*n, std::string(key), r) : fallback;
  }

  const toml::table* table(std::string_view key) {
    const toml::node* n = get(key);
    if (!n) return nullptr;
    auto t = n->as_table();
    if (!t) fail(*n, std::string(key) + " = " + describe(*n) + " must be a table, written [" + std::string(key) + "]");
    return t;
  }

  std::vector<const toml::table*> tables(std::string_view key) {
    const toml::node* n = get(key);
    std::vector<const toml::table*> out;
    if (!n) return out;
    auto a = n->as_array();
    if (!a || !a->is_array_of_tables()) {
      fail(*n, std::string(key) + " must be an array of tables, written [[" + std::string(key) + "]]");
    }
    for (const auto& e : *a) out.push_back(e.as_table());
    return out;
  }

  // Any key not asked for is an error, the earliest in the file first.
  void finish() const {
    const toml::key* first = nullptr;
    for (auto&& [k, v] : t_) {
      if (known_.count(std::string(k.str()))) continue;
      if (!first || k.source().begin.line < first->source().begin.line) first = &k;
    }
    if (!first) return;
    std::string list;
    for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
    fail(static_cast<int>(first->source().begin.line),
         "unknown key \"" + std::string(first->str()) + "\"" + (list.empty() ? "" : " (known here: " + list + ")"));
  }

 private:
  const toml::table& t_;
  const std::string& file_;
  std::string context_;
  std::set<std::string, std::less<>> known_;
};

constexpr std::initializer_list<std::pair<const char*, shading_mode>> shading_names{
    {"flat", shading_mode::flat}, {"gouraud", shading_mode::gouraud}, {"phong", shading_mode::phong}};

void read_output(table_reader r, output_desc& out) {
  out.width = r.integer("width", 1, core::max_image_px, out.width);
  out.height = r.integer("height", 1, core::max_image_px, out.height);
  if (const toml::node* n = r.get("background")) {
    const toml::array& a = r.array_of(*n, "background", 3, 3);
    for (std::size_t c = 0; c < 3; ++c) {
      const toml::node& e = *a.get(c);
      const std::string name = "background[" + std::to_string(c) + "]";
      auto i = e.as_integer();
      if (!i) r.fail(e, name + " = " + describe(e) + " must be an integer");
      if (i->get() < 0 || i->get() > 255) r.fail(e, name + " = " + describe(e) + " is outside 0..255");
      out.background[c] = static_cast<int>(i->get());
    }
  }
  out.dither = r.boolean("dither", out.dither);
  r.finish();
}

void read_camera(table_reader r, camera_desc& cam) {
  cam.eye = r.vec3("eye", any_world, cam.eye);
  cam.target = r.vec3("target", any_world, cam.target);
  cam.up = r.vec3("up", any_world, cam.up);
  cam.projection = r.choice("projection",
                            {{"perspective", projection_kind::perspective},
                             {"orthographic", projection_kind::orthographic}},
                            cam.projection);
  cam.fov_y_deg = r.number("fov_y_deg", {1.0, 170.0}, cam.fov_y_deg);
  cam.height_world = r.number("height_world", positive_world, cam.height_world);
  cam.near = r.number("near", positive_world, cam.near);
  cam.far = r.number("far", far_plane, cam.far);
  cam.local_viewer = r.boolean("local_viewer", cam.local_viewer);
  r.finish();

  auto line = [&](std::string_view key) {
    const toml::node* n = r.get(key);
    return n ? line_of(*n) : r.line();
  };
  const glm::dvec3 view = cam.target - cam.eye;
  if (glm::length(view) < 1e-12) r.fail(line("target"), "eye and target are the same point; the view has no direction");
  if (glm::length(cam.up) < 1e-12) r.fail(line("up"), "up = [0, 0, 0] has no direction");
  if (glm::length(glm::cross(glm::normalize(view), glm::normalize(cam.up))) < 1e-9) {
    r.fail(line("up"), "up is parallel to the view direction (target - eye)");
  }
  if (cam.far <= cam.near) {
    r.fail(line("far"), "far = " + number_text(cam.far) + " must be greater than near = " + number_text(cam.near));
  }
}

void read_ambient(table_reader r, glm::dvec3& ambient) {
  ambient = r.vec3("intensity", light_intensity, ambient);
  r.finish();
}

light_desc read_light(table_reader r) {
  light_desc l;
  l.kind = r.choice("kind", {{"directional", light_kind::directional}, {"point", light_kind::point}}, l.kind);
  if (l.kind == light_kind::directional) {
    l.direction = r.vec3("direction", any_world, l.direction);
    if (glm::length(l.direction) < 1e-12) {
      r.fail(line_of(*r.get("direction")), "direction = [0, 0, 0] has no direction");
    }
  } else {
    if (!r.has("position")) r.fail(r.line(), "a point light needs position = [x, y, z]");
    l.position = r.vec3("position", any_world, l.position);
    l.attenuation = r.vec3("attenuation", {0.0, max_world}, l.attenuation);
    if (l.attenuation == glm::dvec3{0.0}) {
      r.fail(line_of(*r.get("attenuation")), "attenuation = [0, 0, 0] divides by zero; one of c0, c1, c2 must be > 0");
    }
  }
  l.intensity = r.vec3("intensity", light_intensity, l.intensity);
  r.finish();
  return l;
}

material_desc read_material(const toml::table& t, const std::string& file, int index) {
  table_reader probe(t, file, "[[material]] " + std::to_string(index));
  const auto name = probe.string("name");
  if (!name || name->empty()) probe.fail(probe.line(), "needs name = \"...\" (not empty)");
  table_reader r(t, file, "[[material]] \"" + *name + "\"");
  material_desc m;
  m.name = *r.string("name");
  m.color = r.vec3("color", {0.0, 255.0}, m.color);
  m.ka = r.number("ka", unit_interval, m.ka);
  m.kd = r.number("kd", unit_interval, m.kd);
  m.ks = r.number("ks", unit_interval, m.ks);
  m.shininess = r.number("shininess", {1.0, 10000.0}, m.shininess);
  m.specular = r.choice("specular", {{"phong", specular_model::phong}, {"blinn", specular_model::blinn}}, m.specular);
  r.finish();
  return m;
}

// Looks a material up by name; "default" falls back to a built-in material.
int material_index(table_reader& r, std::vector<material_desc>& materials, bool required) {
  const toml::node* n = r.get("material");
  const auto name = r.string("material");
  if (!name) {
    if (required) r.fail(r.line(), "needs material = \"...\"");
  }
  const std::string wanted = name.value_or("default");
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == wanted) return static_cast<int>(i);
  }
  if (name) {
    std::string list;
    for (const auto& m : materials) list += (list.empty() ? "\"" : ", \"") + m.name + "\"";
    r.fail(*n, "material = \"" + wanted + "\" is not defined" +
                   (list.empty() ? std::string(" (there is no [[material]])") : " (defined: " + list + ")"));
  }
  material_desc m;
  m.name = "default";
  materials.push_back(m);
  return static_cast<int>(materials.size() - 1);
}

polygon_soup read_primitive(table_reader& r, const std::string& kind, int kind_line) {
  if (kind == "sphere") {
    sphere_params p;
    p.radius = r.number("radius", positive_world, p.radius);
    p.segments = r.integer("segments", 3, 512, p.segments);
    p.rings = r.integer("rings", 2, 512, p.rings);
    return make_sphere(p);
  }
  if (kind == "cube") {
    cube_params p;
    p.size = r.number("size", positive_world, p.size);
    return make_cube(p);
  }
  if (kind == "torus") {
    torus_params p;
    p.major_radius = r.number("major_radius", positive_world, p.major_radius);
    p.minor_radius = r.number("minor_radius", positive_world, p.minor_radius);
    p.segments = r.integer("segments", 3, 512, p.segments);
    p.rings = r.integer("rings", 3, 512, p.rings);
    if (p.minor_radius >= p.major_radius) {
      const toml::node* n = r.get("minor_radius");
      r.fail(n ? line_of(*n) : r.line(), "minor_radius = " + number_text(p.minor_radius) +
                                             " must be less than major_radius = " + number_text(p.major_radius));
    }
    return make_torus(p);
  }
  if (kind == "cylinder") {
    cylinder_params p;
    p.radius = r.number("radius", positive_world, p.radius);
    p.height = r.number("height", positive_world, p.height);
    p.segments = r.integer("segments", 3, 512, p.segments);
    p.capped = r.boolean("capped", p.capped);
    return make_cylinder(p);
  }
  if (kind == "plane") {
    plane_params p;
    p.size = r.number("size", positive_world, p.size);
    p.subdivisions = r.integer("subdivisions", 1, 512, p.subdivisions);
    return make_plane(p);
  }
  r.fail(kind_line, "primitive = \"" + kind +
                        "\" must be one of \"sphere\", \"cube\", \"torus\", \"cylinder\", \"plane\"");
}

object_desc read_object(const toml::table& t, const std::string& file, const fs::path& dir, int index,
                        std::vector<material_desc>& materials) {
  table_reader r(t, file, "[[object]] " + std::to_string(index));
  object_desc o;
  o.source = file + ":" + std::to_string(r.line());
  const toml::node* mesh_node = r.get("mesh");
  const toml::node* prim_node = r.get("primitive");
  if (mesh_node && prim_node) r.fail(*prim_node, "has both mesh and primitive; give one");
  if (!mesh_node && !prim_node) r.fail(r.line(), "needs mesh = \"FILE.obj\" or primitive = \"sphere\" (or another)");

  o.material = material_index(r, materials, false);
  o.shading = r.choice("shading", shading_names, o.shading);
  o.two_sided = r.boolean("two_sided", o.two_sided);
  mesh_build_options build;
  build.crease_deg = r.number("crease_deg", {0.0, 180.0}, build.crease_deg);
  build.triangulate = r.boolean("triangulate", build.triangulate);
  o.translate = r.vec3("translate", any_world, o.translate);
  o.rotate_deg = r.vec3("rotate_deg", any_world, o.rotate_deg);
  o.spin_deg_per_frame = r.vec3("spin_deg_per_frame", any_world, o.spin_deg_per_frame);
  if (const toml::node* s = r.get("scale")) {
    if (s->is_array()) {
      o.scale = r.vec3_value(*s, "scale", any_world);
    } else {
      o.scale = glm::dvec3{r.number_value(*s, "scale", any_world)};
    }
    if (o.scale.x == 0.0 || o.scale.y == 0.0 || o.scale.z == 0.0) {
      r.fail(*s, "scale = " + describe(*s) + " must not be zero in any axis");
    }
  }

  polygon_soup soup;
  if (mesh_node) {
    const auto rel = r.string("mesh");
    const bool file_normals = r.boolean("use_file_normals", false);
    const fs::path mesh_path = dir / *rel;
    std::error_code ec;
    if (!fs::is_regular_file(mesh_path, ec)) {
      r.fail(*mesh_node, "mesh = \"" + *rel + "\": no such file (looked for " + mesh_path.string() + ")");
    }
    soup = load_obj_polygons(mesh_path.string(), file_normals);
  } else {
    const auto kind = r.string("primitive");
    soup = read_primitive(r, *kind, line_of(*prim_node));
  }
  r.finish();

  mesh_build_stats stats;
  try {
    o.mesh = build_mesh(soup, build, &stats);
  } catch (const input_error& e) {  // a face the even-odd split could not cut
    if (!e.file().empty()) throw;
    if (mesh_node) throw input_error((dir / *r.string("mesh")).string(), 0, e.what());
    r.fail(r.line(), e.what());
  }
  o.degenerate_faces_dropped = stats.dropped_degenerate;
  if (o.mesh.faces.empty()) {
    if (mesh_node) throw input_error((dir / *r.string("mesh")).string(), 0, "the mesh has no face with a non-zero area");
    r.fail(r.line(), "the mesh has no face with a non-zero area");
  }
  return o;
}

// The parts of a screen polygon's even-odd region. A corner keeps its
// values (the first corner at a repeated point gives them); a point where
// edges cross gets the mean of the values interpolated along the two edges.
void split_even_odd(const table_reader& r, const screen_polygon_desc& p, const std::vector<grid_point>& snapped,
                    std::vector<screen_polygon_desc>& out) {
  const even_odd_parts eo = partition_even_odd(snapped, core::max_polygon_vertices);
  if (!eo.ok) r.fail(r.line(), eo.problem);
  const std::size_t n = p.vertices.size();
  std::vector<std::size_t> first_corner(eo.first_added, n);
  for (std::size_t c = n; c-- > 0;) first_corner[eo.corner_point[c]] = c;
  auto along = [&](std::uint32_t edge, const grid_point& at) {
    const auto& a = p.vertices[edge];
    const auto& b = p.vertices[(edge + 1) % n];
    const glm::dvec2 d{b.x - a.x, b.y - a.y};
    const glm::dvec2 w{static_cast<double>(at.x) / core::subpixel_one - a.x, static_cast<double>(at.y) / core::subpixel_one - a.y};
    const double len2 = glm::dot(d, d);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(w, d) / len2, 0.0, 1.0) : 0.0;
    screen_polygon_desc::vertex v = a;
    v.depth = a.depth + t * (b.depth - a.depth);
    v.intensity = a.intensity + t * (b.intensity - a.intensity);
    v.normal = a.normal + t * (b.normal - a.normal);
    return v;
  };
  for (const auto& part : eo.parts) {
    screen_polygon_desc q = p;
    q.vertices.clear();
    for (const std::uint32_t k : part) {
      const grid_point& g = eo.points[k];
      if (k < eo.first_added) {
        q.vertices.push_back(p.vertices[first_corner[k]]);
        continue;
      }
      const auto& c = eo.crossings[k - eo.first_added];
      const auto va = along(c.edge_a, g), vb = along(c.edge_b, g);
      screen_polygon_desc::vertex v{};
      v.x = static_cast<double>(g.x) / core::subpixel_one;  // on the grid, so it snaps to itself
      v.y = static_cast<double>(g.y) / core::subpixel_one;
      v.depth = 0.5 * (va.depth + vb.depth);
      v.intensity = 0.5 * (va.intensity + vb.intensity);
      const glm::dvec3 nsum = va.normal + vb.normal;
      v.normal = glm::length(nsum) > 1e-12 ? glm::normalize(nsum) : va.normal;
      q.vertices.push_back(v);
    }
    out.push_back(std::move(q));
  }
}

void read_polygon(const toml::table& t, const std::string& file, int index,
                  std::vector<material_desc>& materials, std::vector<screen_polygon_desc>& out) {
  table_reader r(t, file, "[[polygon]] " + std::to_string(index));
  screen_polygon_desc p;
  p.source = file + ":" + std::to_string(r.line());
  const toml::node* vn = r.get("vertices");
  if (!vn) r.fail(r.line(), "needs vertices = [[x, y, depth], ...]");
  const toml::array& va = r.array_of(*vn, "vertices", 3, 100000);
  for (std::size_t i = 0; i < va.size(); ++i) {
    const std::string name = "vertices[" + std::to_string(i) + "]";
    const toml::array& xyz = r.array_of(*va.get(i), name, 3, 3);
    screen_polygon_desc::vertex v{};
    v.x = r.number_value(*xyz.get(0), name + ".x", {-max_screen, max_screen});
    v.y = r.number_value(*xyz.get(1), name + ".y", {-max_screen, max_screen});
    v.depth = r.number_value(*xyz.get(2), name + ".depth", unit_interval);
    p.vertices.push_back(v);
  }
  const std::size_t n = p.vertices.size();
  const toml::node* in = r.get("intensities");
  const toml::node* nn = r.get("normals");
  if (in && nn) r.fail(*nn, "has both intensities and normals; give one");
  if (!in && !nn) r.fail(r.line(), "needs intensities = [[r, g, b], ...] or normals = [...] with a material");
  auto per_vertex = [&](const toml::node& node, const char* key, range rg) {
    const toml::array& a = r.array_of(node, key, n, n, "an array of one per vertex (" + std::to_string(n) + ")");
    std::vector<glm::dvec3> values;
    for (std::size_t i = 0; i < n; ++i) {
      values.push_back(r.vec3_value(*a.get(i), std::string(key) + "[" + std::to_string(i) + "]", rg));
    }
    return std::pair{values, &a};
  };
  if (in) {
    if (const toml::node* m = r.get("material")) r.fail(*m, "material is only for polygons with normals");
    const auto [values, arr] = per_vertex(*in, "intensities", {0.0, 255.0});
    glm::dvec3 sum{0.0};
    for (std::size_t i = 0; i < n; ++i) {
      p.vertices[i].intensity = values[i];
      sum += values[i];
    }
    p.flat_intensity = sum / static_cast<double>(n);
  } else {
    p.lit = true;
    const auto [values, arr] = per_vertex(*nn, "normals", any_world);
    glm::dvec3 sum{0.0};
    for (std::size_t i = 0; i < n; ++i) {
      const double len = glm::length(values[i]);
      if (len < 1e-12) r.fail(*arr->get(i), "normals[" + std::to_string(i) + "] = [0, 0, 0] has no direction");
      p.vertices[i].normal = values[i] / len;
      sum += p.vertices[i].normal;
    }
    const double len = glm::length(sum);
    p.flat_normal = len > 1e-12 * static_cast<double>(n) ? sum / len : p.vertices[0].normal;
    p.material = material_index(r, materials, true);
  }
  p.shading = r.choice("shading", shading_names, p.shading);
  r.finish();

  // Concave polygons go out as convex parts, each with the original vertices.
  std::vector<glm::dvec2> pts;
  for (const auto& v : p.vertices) pts.push_back({v.x, v.y});
  if (is_convex_2d(pts)) {
    out.push_back(std::move(p));
    return;
  }
  // Every part keeps the outline as written, for the reference's coverage.
  p.outline = std::make_shared<const std::vector<glm::dvec2>>(pts);
  // On the core's grid (quantise.cpp's snap_coordinate): an outline that
  // meets itself (a bridge to a hole, touching corners, crossing edges)
  // becomes the parts of its even-odd region there.
  std::vector<grid_point> snapped;
  for (const glm::dvec2& q : pts) snapped.push_back({std::llround(q.x * core::subpixel_one), std::llround(q.y * core::subpixel_one)});
  if (!is_simple_outline(snapped)) {
    split_even_odd(r, p, snapped, out);
    return;
  }
  // Parts are cut from the polygon without its repeated and straight corners:
  // first one corner of each run of equal points, then no corner on the line
  // through its neighbours, until none is left.
  std::vector<std::uint32_t> kept;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (kept.empty() || pts[i] != pts[kept.back()]) kept.push_back(i);
  }
  while (kept.size() > 1 && pts[kept.back()] == pts[kept.front()]) kept.pop_back();
  for (bool changed = true; changed && kept.size() >= 3;) {
    changed = false;
    for (std::size_t i = 0, m = kept.size(); i < m; ++i) {
      const glm::dvec2 a = pts[kept[(i + m - 1) % m]], b = pts[kept[i]], c = pts[kept[(i + 1) % m]];
      const glm::dvec2 e0 = b - a, e1 = c - b;
      if (std::abs(e0.x * e1.y - e0.y * e1.x) <= 1e-12 * glm::length(e0) * glm::length(e1)) {
        kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  std::vector<glm::dvec2> kept_pts;
  for (auto i : kept) kept_pts.push_back(pts[i]);
  const auto parts = kept.size() >= 3 ? convex_partition_2d(kept_pts) : std::vector<std::vector<std::uint32_t>>{};
  if (parts.size() <= 1) {  // zero area or nothing to split: as written
    out.push_back(std::move(p));
    return;
  }
  // Corners left out of the partition lie on a boundary edge between two
  // kept corners; they go back into the part that has that edge, so their
  // intensities and normals still shape the interpolation along it.
  const std::size_t m = kept.size();
  for (const auto& part : parts) {
    screen_polygon_desc q = p;
    q.vertices.clear();
    for (std::size_t i = 0; i < part.size(); ++i) {
      const std::uint32_t a = part[i], b = part[(i + 1) % part.size()];
      q.vertices.push_back(p.vertices[kept[a]]);
      const bool forward = b == (a + 1) % m, backward = a == (b + 1) % m;
      if (forward) {
        for (std::size_t k = (kept[a] + 1) % n; k != kept[b]; k = (k + 1) % n) q.vertices.push_back(p.vertices[k]);
      } else if (backward) {
        for (std::size_t k = (kept[a] + n - 1) % n; k != kept[b]; k = (k + n - 1) % n) q.vertices.push_back(p.vertices[k]);
      }
    }
    out.push_back(std::move(q));
  }
}

}  // namespace

scene_desc load_scene(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw input_error(path, 0, "cannot open the scene file (no such file)");
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw input_error(path, static_cast<int>(e.source().begin.line), "TOML syntax: " + std::string(e.description()));
  }

  scene_desc scene;
  scene.path = path;
  const fs::path dir = fs::path(path).parent_path();
  table_reader r(root, path, "");
  if (const toml::table* t = r.table("output")) read_output(table_reader(*t, path, "[output]"), scene.output);
  if (const toml::table* t = r.table("camera")) read_camera(table_reader(*t, path, "[camera]"), scene.camera);
  if (const toml::table* t = r.table("render")) {
    table_reader rr(*t, path, "[render]");
    // 0: exact Phong everywhere; else at least 0.6 (the final rounding and the exact path's own error take 0.55)
    scene.render.phong_tolerance = rr.number("phong_tolerance", {0.0, 255.0}, scene.render.phong_tolerance);
    scene.render.depth_test = rr.boolean("depth_test", scene.render.depth_test);
    if (const toml::node* n = rr.get("depth_test")) scene.render.depth_test_line = line_of(*n);
    rr.finish();
  }
  if (const toml::table* t = r.table("ambient")) read_ambient(table_reader(*t, path, "[ambient]"), scene.ambient);
  int index = 1;
  for (const toml::table* t : r.tables("light")) {
    scene.lights.push_back(read_light(table_reader(*t, path, "[[light]] " + std::to_string(index++))));
  }
  index = 1;
  for (const toml::table* t : r.tables("material")) {
    material_desc m = read_material(*t, path, index++);
    for (const auto& other : scene.materials) {
      if (other.name == m.name) {
        throw input_error(path, line_of(*t->get("name")), "[[material]]: name \"" + m.name + "\" is already defined");
      }
    }
    scene.materials.push_back(std::move(m));
  }
  index = 1;
  std::size_t faces = 0;
  for (const toml::table* t : r.tables("object")) {
    scene.objects.push_back(read_object(*t, path, dir, index++, scene.materials));
    faces += scene.objects.back().mesh.faces.size();
    if (faces > max_scene_faces) {
      throw input_error(path, line_of(*t), "[[object]] " + std::to_string(index - 1) + ": the scene now has " +
                                               std::to_string(faces) + " faces; at most " +
                                               std::to_string(max_scene_faces) + " in all");
    }
  }
  index = 1;
  for (const toml::table* t : r.tables("polygon")) read_polygon(*t, path, index++, scene.materials, scene.polygons);
  r.finish();
  return scene;
}

void override_shading(scene_desc& scene, shading_mode mode) {
  for (auto& o : scene.objects) o.shading = mode;
  for (auto& p : scene.polygons) p.shading = mode;
}

}  // namespace scanshade::sim
