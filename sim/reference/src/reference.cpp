#include "scanshade/sim/reference.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include <glm/geometric.hpp>

#include "scanshade/core/frame.hpp"
#include "scanshade/core/raster.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/sim/polygon_split.hpp"
#include "scanshade/sim/quantise.hpp"

namespace scanshade::sim {

namespace {

using mat3 = std::array<std::array<double, 3>, 3>;

mat3 mul(const mat3& a, const mat3& b) {
  mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += a[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] * b[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
      r[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = s;
    }
  return r;
}

glm::dvec3 mat_apply(const mat3& a, const glm::dvec3& v) {
  return {a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z, a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z,
          a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z};
}

glm::dvec3 unit_or_zero(const glm::dvec3& v) {
  const double l = glm::length(v);
  return l > 0.0 ? v / l : glm::dvec3(0.0);
}

// The angle of frame n in radians: (base + rate * n) mod 360 degrees, in long
// double so that frame 100000 is as exact as frame 0.
double angle_rad(double base_deg, double rate_deg, std::uint64_t frame) {
  const long double a = std::fmod(static_cast<long double>(base_deg) +
                                      std::fmod(static_cast<long double>(rate_deg) * static_cast<long double>(frame), 360.0L),
                                  360.0L);
  return static_cast<double>(a * 3.14159265358979323846264338327950288L / 180.0L);
}

struct camera_view {
  mat3 view{};       // world -> eye rotation
  glm::dvec3 eye{};  // world position of the eye
};

camera_view make_view(const camera_desc& cd) {
  const glm::dvec3 f = glm::normalize(cd.target - cd.eye);
  const glm::dvec3 r = glm::normalize(glm::cross(f, cd.up));
  const glm::dvec3 u = glm::cross(r, f);
  camera_view v;
  const glm::dvec3 rows[3] = {r, u, -f};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) v.view[i][j] = rows[i][static_cast<glm::length_t>(j)];
  v.eye = cd.eye;
  return v;
}

// Model-view of one object at one frame: eye = m * pos + t, normals by nm.
struct pose {
  mat3 m{}, nm{};
  glm::dvec3 t{};
  glm::dvec3 position(const glm::dvec3& p) const { return mat_apply(m, p) + t; }
  glm::dvec3 normal(const glm::dvec3& n) const { return unit_or_zero(mat_apply(nm, n)); }
};

pose make_pose(const object_desc& od, const camera_view& cv, std::uint64_t frame) {
  const double ax = angle_rad(od.rotate_deg.x, od.spin_deg_per_frame.x, frame);
  const double ay = angle_rad(od.rotate_deg.y, od.spin_deg_per_frame.y, frame);
  const double az = angle_rad(od.rotate_deg.z, od.spin_deg_per_frame.z, frame);
  const mat3 rx{{{1, 0, 0}, {0, std::cos(ax), -std::sin(ax)}, {0, std::sin(ax), std::cos(ax)}}};
  const mat3 ry{{{std::cos(ay), 0, std::sin(ay)}, {0, 1, 0}, {-std::sin(ay), 0, std::cos(ay)}}};
  const mat3 rz{{{std::cos(az), -std::sin(az), 0}, {std::sin(az), std::cos(az), 0}, {0, 0, 1}}};
  const mat3 vr = mul(cv.view, mul(rz, mul(ry, rx)));
  const mat3 s{{{od.scale.x, 0, 0}, {0, od.scale.y, 0}, {0, 0, od.scale.z}}};
  const mat3 si{{{1.0 / od.scale.x, 0, 0}, {0, 1.0 / od.scale.y, 0}, {0, 0, 1.0 / od.scale.z}}};
  pose p;
  p.m = mul(vr, s);
  p.nm = mul(vr, si);  // inverse transpose of R S for a rotation R
  p.t = mat_apply(cv.view, od.translate - cv.eye);
  return p;
}

eye_light make_light(const light_desc& ld, const camera_view* cv) {
  eye_light l;
  l.point = ld.kind == light_kind::point;
  l.l = -glm::normalize(ld.direction);
  l.position = ld.position;
  if (cv != nullptr) {
    l.l = mat_apply(cv->view, l.l);
    l.position = mat_apply(cv->view, ld.position - cv->eye);
  }
  l.intensity = ld.intensity;
  l.attenuation = ld.attenuation;
  return l;
}

// What a reference interpolates: depth, intensity, normal, eye position.
constexpr int n_attr = 10;
using attrs = std::array<double, n_attr>;

struct ref_vertex {
  std::int64_t x = 0, y = 0;  // 1/16 px, the core's snapped values
  attrs a{};                  // [0] raw depth, [1..3] rgb, [4..6] normal, [7..9] eye position
};

std::int64_t cross3(const ref_vertex& a, const ref_vertex& b, const ref_vertex& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// The same cut as the core's set-up and concave kernel (setup_polygon,
// draw_concave): consecutive repeats removed,
// convex polygons whole, others by ear clipping.
std::vector<std::vector<ref_vertex>> convex_pieces(const std::vector<ref_vertex>& in) {
  std::vector<ref_vertex> v;
  for (const ref_vertex& p : in) {
    if (!v.empty() && p.x == v.back().x && p.y == v.back().y) continue;
    v.push_back(p);
  }
  while (v.size() > 1 && v.front().x == v.back().x && v.front().y == v.back().y) v.pop_back();
  std::vector<std::vector<ref_vertex>> out;
  if (v.size() < 3) return out;
  std::int64_t area2 = 0;
  const std::size_t n0 = v.size();
  for (std::size_t i = 0; i < n0; ++i) area2 += v[i].x * v[(i + 1) % n0].y - v[(i + 1) % n0].x * v[i].y;
  if (area2 == 0) return out;
  bool convex = true;
  for (std::size_t i = 0; i < n0 && convex; ++i) {
    const std::int64_t c = cross3(v[i], v[(i + 1) % n0], v[(i + 2) % n0]);
    if ((area2 > 0 && c < 0) || (area2 < 0 && c > 0)) convex = false;
  }
  if (convex) { out.push_back(v); return out; }
  std::vector<std::size_t> idx(n0);
  for (std::size_t i = 0; i < n0; ++i) idx[i] = i;
  while (idx.size() > 3) {
    const std::size_t n = idx.size();
    bool cut = false;
    for (std::size_t i = 0; i < n && !cut; ++i) {
      const std::size_t ia = idx[(i + n - 1) % n], ib = idx[i], ic = idx[(i + 1) % n];
      const std::int64_t cr = cross3(v[ia], v[ib], v[ic]);
      if (area2 > 0 ? cr <= 0 : cr >= 0) continue;
      bool empty = true;
      for (std::size_t j = 0; j < n && empty; ++j) {
        const std::size_t ip = idx[j];
        if (ip == ia || ip == ib || ip == ic) continue;
        const std::int64_t c1 = cross3(v[ia], v[ib], v[ip]), c2 = cross3(v[ib], v[ic], v[ip]), c3 = cross3(v[ic], v[ia], v[ip]);
        if (area2 > 0 ? (c1 >= 0 && c2 >= 0 && c3 >= 0) : (c1 <= 0 && c2 <= 0 && c3 <= 0)) empty = false;
      }
      if (!empty) continue;
      out.push_back({v[ia], v[ib], v[ic]});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
      cut = true;
    }
    if (!cut) return out;  // not simple: the core stops here too
  }
  if (cross3(v[idx[0]], v[idx[1]], v[idx[2]]) != 0) out.push_back({v[idx[0]], v[idx[1]], v[idx[2]]});
  return out;
}

// The values at the scan line's two edge crossings, interpolated along their
// edges; then linearly between the crossings. Direct evaluation, no stepping.
struct scan_line {
  bool ok = false;
  double x4 = 0.0, x5 = 0.0;
  attrs a4{}, a5{};
};

scan_line crossings(const std::vector<ref_vertex>& v, double yc) {
  scan_line s;
  int found = 0;
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n && found < 2; ++i) {
    const ref_vertex& a = v[i];
    const ref_vertex& b = v[(i + 1) % n];
    const double ya = static_cast<double>(a.y), yb = static_cast<double>(b.y);
    if (!((ya <= yc && yc < yb) || (yb <= yc && yc < ya))) continue;
    const double t = (yc - ya) / (yb - ya);
    const double x = static_cast<double>(a.x) + t * static_cast<double>(b.x - a.x);
    attrs at{};
    for (std::size_t k = 0; k < n_attr; ++k) at[k] = a.a[k] + t * (b.a[k] - a.a[k]);
    if (found == 0) { s.x4 = x; s.a4 = at; } else { s.x5 = x; s.a5 = at; }
    ++found;
  }
  s.ok = found == 2;
  if (found == 1) { s.x5 = s.x4; s.a5 = s.a4; s.ok = true; }
  return s;
}

attrs at_pixel(const scan_line& s, double xp) {
  if (s.x5 == s.x4) return s.a4;
  const double u = (xp - s.x4) / (s.x5 - s.x4);
  attrs r{};
  for (std::size_t k = 0; k < n_attr; ++k) r[k] = s.a4[k] + u * (s.a5[k] - s.a4[k]);
  return r;
}

glm::dvec3 rgb_of(const attrs& a) { return {a[1], a[2], a[3]}; }
glm::dvec3 normal_of(const attrs& a) { return {a[4], a[5], a[6]}; }
glm::dvec3 position_of(const attrs& a) { return {a[7], a[8], a[9]}; }
void set(attrs& a, std::size_t at, const glm::dvec3& v) { a[at] = v.x; a[at + 1] = v.y; a[at + 2] = v.z; }

// A polygon the loader split: whether a pixel is covered is the even-odd rule
// at its centre on the outline as written (snapped as the core snaps it), not
// the loader's parts, so a wrong split shows as coverage_mismatch. The parts
// only say which one shades a pixel; the first that contains it does.
struct outline_coverage {
  std::vector<grid_point> outline;  // 1/16 px
  std::int64_t i0 = 0, j0 = 0, w = 0, h = 0;
  std::vector<std::uint8_t> claimed;  // pixels of the box some part contains
  bool claim(std::int64_t i, std::int64_t j) {
    const std::size_t at = static_cast<std::size_t>((j - j0) * w + (i - i0));
    if (claimed[at]) return false;
    claimed[at] = 1;
    return true;
  }
};

outline_coverage make_outline_coverage(std::vector<grid_point> outline, int width, int height) {
  outline_coverage oc;
  std::int64_t xmin = outline[0].x, xmax = xmin, ymin = outline[0].y, ymax = ymin;
  for (const grid_point& p : outline) {
    xmin = std::min(xmin, p.x); xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y); ymax = std::max(ymax, p.y);
  }
  oc.i0 = std::max<std::int64_t>(0, xmin / 16 - 1);
  oc.j0 = std::max<std::int64_t>(0, ymin / 16 - 1);
  oc.w = std::max<std::int64_t>(0, std::min<std::int64_t>(width - 1, xmax / 16 + 1) - oc.i0 + 1);
  oc.h = std::max<std::int64_t>(0, std::min<std::int64_t>(height - 1, ymax / 16 + 1) - oc.j0 + 1);
  oc.claimed.assign(static_cast<std::size_t>(oc.w * oc.h), 0);
  oc.outline = std::move(outline);
  return oc;
}

}  // namespace

glm::dvec3 illuminate_double(const material_desc& m, const glm::dvec3& ambient, const std::vector<eye_light>& lights,
                             bool local_viewer, const glm::dvec3& n, const glm::dvec3& p) {
  glm::dvec3 out = m.ka * ambient * m.color;
  const glm::dvec3 view = local_viewer ? unit_or_zero(-p) : glm::dvec3(0.0, 0.0, 1.0);
  for (const eye_light& lt : lights) {
    glm::dvec3 l = lt.l;
    double att = 1.0;
    if (lt.point) {
      const glm::dvec3 d = lt.position - p;
      const double dist = glm::length(d);
      l = unit_or_zero(d);
      const double den = lt.attenuation.x + lt.attenuation.y * dist + lt.attenuation.z * dist * dist;
      if (den > 0.0) att = 1.0 / den;
    }
    const double nl = glm::dot(n, l);
    if (nl <= 0.0) continue;
    double spec = 0.0;
    if (m.ks > 0.0) {
      double s = 0.0;
      if (m.specular == specular_model::blinn) s = glm::dot(n, unit_or_zero(l + view));
      else s = 2.0 * nl * glm::dot(n, view) - glm::dot(l, view);
      s = std::min(s, 1.0);
      spec = s > 0.0 ? std::pow(s, m.shininess) : 0.0;
    }
    out += att * lt.intensity * (m.kd * m.color * nl + m.ks * 255.0 * spec);
  }
  return glm::min(out, glm::dvec3(255.0));
}

reference_frame render_reference(const scene_desc& sd, const frame_geometry_view& geo, std::uint64_t frame) {
  reference_frame rf;
  const int w = sd.output.width, h = sd.output.height;
  rf.width = w;
  rf.height = h;
  const std::size_t npix = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  rf.same_model.resize(3 * npix);
  rf.ideal.resize(3 * npix);
  for (std::size_t i = 0; i < npix; ++i)
    for (std::size_t c = 0; c < 3; ++c)
      rf.same_model[3 * i + c] = rf.ideal[3 * i + c] = sd.output.background[c];
  rf.covered.assign(npix, 0);
  std::vector<std::uint16_t> zbuf(npix, 0xffff);
  // The depth test takes each polygon's 16-bit depths from the core's own
  // raster code, run on the polygon alone: a 16-bit depth is a rounding of an
  // interpolated value, and two renderers that interpolate differently (the
  // core steps fixed point, this one evaluates doubles) round a value near a
  // half differently, so where two surfaces are less than one step apart one
  // of them would see a tie and the other not (a cube resting on a plane).
  // With the same 16-bit depths every such decision, and every tie, is the
  // core's, under the documented rule; how far those depths are from this
  // reference's own is measured (depth_max_err). Hand-made records without a
  // core scene use the reference's own rounding.
  const bool core_depth = geo.scene != nullptr;
  std::vector<std::uint16_t> fragment_z(core_depth ? npix : 0, 0xffff);
  std::vector<std::uint8_t> fragment_rgb(core_depth ? 3 * npix : 0);

  const camera_view cv = make_view(sd.camera);
  std::vector<eye_light> lights, polygon_lights;
  for (const light_desc& ld : sd.lights) {
    lights.push_back(make_light(ld, &cv));
    polygon_lights.push_back(make_light(ld, nullptr));
  }
  std::vector<pose> poses;
  for (const object_desc& od : sd.objects) poses.push_back(make_pose(od, cv, frame));
  std::vector<std::uint32_t> polygon_offset;
  std::uint32_t off = 0;
  for (const screen_polygon_desc& pd : sd.polygons) { polygon_offset.push_back(off); off += static_cast<std::uint32_t>(pd.vertices.size()); }
  std::map<const void*, outline_coverage> outlines;
  for (const screen_polygon_desc& pd : sd.polygons) {
    if (!pd.outline || outlines.count(pd.outline.get())) continue;
    std::vector<grid_point> g;
    for (const glm::dvec2& q : *pd.outline) g.push_back({snap_coordinate(q.x), snap_coordinate(q.y)});
    outlines.emplace(pd.outline.get(), make_outline_coverage(std::move(g), w, h));
  }
  // Faces of objects: the outline's corners as the core projected and
  // snapped them this frame, gathered from the parts; a face any part of
  // which was clipped (a corner the core made) keeps the parts' coverage.
  {
    std::map<const void*, std::map<std::uint32_t, grid_point>> seen;
    std::map<const void*, bool> clipped;
    for (std::uint32_t pi = 0; pi < geo.polygon_count; ++pi) {
      const core::polygon_record& rec = geo.polygons[pi];
      if (rec.object >= sd.objects.size()) continue;
      const core::polygon_corners corners = core::corners_of(rec, geo.vertices, geo.transformed);
      const mesh_desc& mesh = sd.objects[rec.object].mesh;
      const std::int32_t o = mesh.faces[rec.face].outline;
      if (o < 0) continue;
      const void* key = &mesh.outlines[static_cast<std::size_t>(o)];
      for (std::uint32_t k = 0; k < rec.count; ++k) {
        const core::screen_vertex& sv = corners[k];
        if (sv.source == core::no_source) clipped[key] = true;
        else seen[key][sv.source] = {sv.x, sv.y};
      }
    }
    for (const auto& [key, at] : seen) {
      if (clipped[key]) continue;
      std::vector<grid_point> g;
      for (const std::uint32_t v : *static_cast<const std::vector<std::uint32_t>*>(key)) {
        const auto it = at.find(v);
        if (it == at.end()) break;
        g.push_back(it->second);
      }
      if (g.size() == static_cast<const std::vector<std::uint32_t>*>(key)->size())
        outlines.emplace(key, make_outline_coverage(std::move(g), w, h));
    }
  }
  const bool local = sd.camera.local_viewer;
  const std::uint32_t n_objects = static_cast<std::uint32_t>(sd.objects.size());
  const material_desc unlit_material{};

  // Facing, decided here rather than read from the record: a face seen from
  // behind winds clockwise on the y-down screen (twice its signed area > 0),
  // unless the object's scale mirrors it (negative determinant), which
  // reverses every winding. Screen polygons have no back.
  auto seen_from_behind = [&](const core::polygon_record& rec) {
    if (rec.object >= n_objects) return false;
    std::int64_t a2 = 0;
    const core::polygon_corners corners = core::corners_of(rec, geo.vertices, geo.transformed);
    for (std::uint32_t k = 0, j = rec.count - 1; k < rec.count; j = k++) {
      const core::screen_vertex& p = corners[j];
      const core::screen_vertex& q = corners[k];
      a2 += std::int64_t{p.x} * q.y - std::int64_t{q.x} * p.y;
    }
    const glm::dvec3& sc = sd.objects[rec.object].scale;
    return (a2 > 0) != (sc.x * sc.y * sc.z < 0.0);
  };
  // Draw order, the tie rule (docs/scene-format.md): front faces first, then
  // back faces, each in record order; a tie keeps what was drawn first.
  std::vector<std::uint32_t> order, backs;
  for (std::uint32_t pi = 0; pi < geo.polygon_count; ++pi) (seen_from_behind(geo.polygons[pi]) ? backs : order).push_back(pi);
  order.insert(order.end(), backs.begin(), backs.end());

  for (std::size_t oi = 0; oi < order.size(); ++oi) {
    const core::polygon_record& rec = geo.polygons[order[oi]];
    const bool is_object = rec.object < n_objects;
    const core::polygon_corners corners = core::corners_of(rec, geo.vertices, geo.transformed);
    const bool lit = is_object || rec.lit;
    const material_desc& mat = lit ? sd.materials[rec.material] : unlit_material;
    const std::vector<eye_light>& lts = is_object ? lights : polygon_lights;
    // the normals of a face seen from behind are turned towards the viewer
    const double sign = oi < order.size() - backs.size() ? 1.0 : -1.0;
    auto model = [&](const glm::dvec3& n, const glm::dvec3& p) {
      return illuminate_double(mat, sd.ambient, lts, local && is_object, n, p);
    };
    // For screen polygons the core's local viewer also sees the surface at the
    // eye-space origin; V = 0 there. Mirror that.
    auto model_poly = [&](const glm::dvec3& n) {
      return illuminate_double(mat, sd.ambient, lts, local, n, glm::dvec3(0.0));
    };

    std::vector<ref_vertex> verts(rec.count);
    glm::dvec3 flat_value(0.0);
    if (is_object) {
      const object_desc& od = sd.objects[rec.object];
      const pose& ps = poses[rec.object];
      const mesh_desc::face& face = od.mesh.faces[rec.face];
      // eye-space positions, normals (facing the viewer) and Gouraud values of the face's own vertices
      std::vector<glm::dvec3> fp, fn, fi;
      for (std::uint32_t vi : face.vertices) {
        fp.push_back(ps.position(od.mesh.vertices[vi].position));
        fn.push_back(sign * ps.normal(od.mesh.vertices[vi].normal));
        fi.push_back(model(fn.back(), fp.back()));
      }
      for (std::uint32_t k = 0; k < rec.count; ++k) {
        const core::screen_vertex& sv = corners[k];
        ref_vertex& rv = verts[k];
        rv.x = sv.x; rv.y = sv.y;
        rv.a[0] = static_cast<double>(sv.z);
        glm::dvec3 p, n, c;
        if (sv.source != core::no_source) {
          p = ps.position(od.mesh.vertices[sv.source].position);
          n = sign * ps.normal(od.mesh.vertices[sv.source].normal);
          c = model(n, p);
        } else {
          // a clip vertex: the core's eye-space point; on a triangle its
          // barycentric weights give the normal and the Gouraud value exactly
          p = glm::dvec3(static_cast<double>(sv.p[0]), static_cast<double>(sv.p[1]), static_cast<double>(sv.p[2])) / 16777216.0;
          if (fp.size() == 3) {
            const glm::dvec3 e0 = fp[1] - fp[0], e1 = fp[2] - fp[0], e2 = p - fp[0];
            const double d00 = glm::dot(e0, e0), d01 = glm::dot(e0, e1), d11 = glm::dot(e1, e1);
            const double d20 = glm::dot(e2, e0), d21 = glm::dot(e2, e1);
            const double den = d00 * d11 - d01 * d01;
            const double b1 = (d11 * d20 - d01 * d21) / den, b2 = (d00 * d21 - d01 * d20) / den, b0 = 1.0 - b1 - b2;
            n = unit_or_zero(b0 * fn[0] + b1 * fn[1] + b2 * fn[2]);
            c = b0 * fi[0] + b1 * fi[1] + b2 * fi[2];
          } else {
            // on a longer polygon the Gouraud value at a clip vertex is the
            // core's own: interpolated along the clipped edge in eye space (the
            // vertex values of an n-gon are not a plane, so no weights give it)
            n = rec.mode == core::shading::flat
                    ? sign * ps.normal(face.normal)
                    : unit_or_zero(glm::dvec3(sv.n.x, sv.n.y, sv.n.z) / 1073741824.0) * sign;
            c = rec.mode == core::shading::gouraud
                    ? glm::dvec3(sv.rgb[0], sv.rgb[1], sv.rgb[2]) / 65536.0
                    : model(n, p);
          }
        }
        set(rv.a, 1, c);
        set(rv.a, 4, n);
        set(rv.a, 7, p);
      }
      if (rec.mode == core::shading::flat) {
        glm::dvec3 centroid(0.0);
        for (std::uint32_t vi : face.vertices) centroid += od.mesh.vertices[vi].position;
        centroid /= static_cast<double>(face.vertices.size());
        flat_value = model(sign * ps.normal(face.normal), ps.position(centroid));
      }
    } else {
      const std::uint32_t pidx = rec.object - n_objects;
      const screen_polygon_desc& pd = sd.polygons[pidx];
      for (std::uint32_t k = 0; k < rec.count; ++k) {
        const core::screen_vertex& sv = corners[k];
        ref_vertex& rv = verts[k];
        rv.x = sv.x; rv.y = sv.y;
        rv.a[0] = static_cast<double>(sv.z);
        const std::uint32_t local_index = sv.source - polygon_offset[pidx];
        const screen_polygon_desc::vertex& dv = pd.vertices[local_index < pd.vertices.size() ? local_index : 0];
        const glm::dvec3 n = unit_or_zero(dv.normal);
        set(rv.a, 1, pd.lit ? model_poly(n) : dv.intensity);
        set(rv.a, 4, n);
        set(rv.a, 7, glm::dvec3(0.0));
      }
      if (rec.mode == core::shading::flat) flat_value = pd.lit ? model_poly(unit_or_zero(pd.flat_normal)) : pd.flat_intensity;
    }

    outline_coverage* by_outline = nullptr;
    if (!is_object) {
      const screen_polygon_desc& pd = sd.polygons[rec.object - n_objects];
      if (pd.outline) by_outline = &outlines.at(pd.outline.get());
    } else if (const std::int32_t o = sd.objects[rec.object].mesh.faces[rec.face].outline; o >= 0) {
      const auto it = outlines.find(&sd.objects[rec.object].mesh.outlines[static_cast<std::size_t>(o)]);
      if (it != outlines.end()) by_outline = &it->second;
    }
    const bool per_pixel_model = rec.mode == core::shading::phong && lit;
    const int row0 = std::max(rec.row_min, 0), row1 = std::min(rec.row_max, h - 1);
    if (core_depth && row0 <= row1) {
      const std::size_t at = static_cast<std::size_t>(row0) * static_cast<std::size_t>(w);
      const core::band_target t{fragment_rgb.data() + 3 * at, fragment_z.data() + at, w, w, row0, row1 - row0 + 1};
      core::frame_stats st{};
      core::raster_polygon<core::generic_rgb888>(core::raster_context{geo.scene, t, &st}, rec, corners);
    }
    for (const std::vector<ref_vertex>& piece : convex_pieces(verts)) {
      const std::size_t n = piece.size();
      std::int64_t area2 = 0;
      std::int64_t xmin = piece[0].x, xmax = piece[0].x, ymin = piece[0].y, ymax = piece[0].y;
      for (std::size_t i = 0; i < n; ++i) {
        area2 += piece[i].x * piece[(i + 1) % n].y - piece[(i + 1) % n].x * piece[i].y;
        xmin = std::min(xmin, piece[i].x); xmax = std::max(xmax, piece[i].x);
        ymin = std::min(ymin, piece[i].y); ymax = std::max(ymax, piece[i].y);
      }
      if (area2 == 0) continue;
      // edges oriented so that the inside is E > 0 (clockwise on the y-down screen)
      struct edge { std::int64_t ax, ay, dx, dy; bool top_left; };
      std::vector<edge> edges;
      for (std::size_t i = 0; i < n; ++i) {
        const ref_vertex& a = piece[i];
        const ref_vertex& b = piece[(i + 1) % n];
        edge e{a.x, a.y, b.x - a.x, b.y - a.y, false};
        if (area2 < 0) { e.ax = b.x; e.ay = b.y; e.dx = -e.dx; e.dy = -e.dy; }
        e.top_left = e.dy < 0 || (e.dy == 0 && e.dx > 0);  // left edge, or horizontal top edge
        edges.push_back(e);
      }
      const std::int64_t j0 = std::max<std::int64_t>(0, ymin / 16 - 1), j1 = std::min<std::int64_t>(h - 1, ymax / 16 + 1);
      const std::int64_t i0 = std::max<std::int64_t>(0, xmin / 16 - 1), i1 = std::min<std::int64_t>(w - 1, xmax / 16 + 1);
      for (std::int64_t j = j0; j <= j1; ++j) {
        const std::int64_t py = 16 * j + 8;
        const scan_line sl = crossings(piece, static_cast<double>(py));
        if (!sl.ok) continue;
        for (std::int64_t i = i0; i <= i1; ++i) {
          const std::int64_t px = 16 * i + 8;
          bool inside = true;
          for (const edge& e : edges) {
            const std::int64_t f = e.dx * (py - e.ay) - e.dy * (px - e.ax);
            if (f < 0 || (f == 0 && !e.top_left)) { inside = false; break; }
          }
          if (!inside) continue;
          if (by_outline && (!inside_even_odd(by_outline->outline, px, py) || !by_outline->claim(i, j))) continue;
          const attrs a = at_pixel(sl, static_cast<double>(px));
          const std::size_t pix = static_cast<std::size_t>(j) * static_cast<std::size_t>(w) + static_cast<std::size_t>(i);
          const double zq = std::floor(a[0] / 65536.0 + 0.5);
          auto z16 = static_cast<std::uint16_t>(std::clamp(zq, 0.0, 65535.0));
          if (core_depth && fragment_z[pix] != 0xffff) {
            z16 = fragment_z[pix];
            rf.depth_max_err = std::max(rf.depth_max_err, std::abs(static_cast<double>(z16) - a[0] / 65536.0));
          }
          if (z16 >= zbuf[pix]) continue;  // nearer wins; ties keep what was drawn first
          zbuf[pix] = z16;
          rf.covered[pix] = 1;
          glm::dvec3 same(0.0), ideal(0.0);
          if (lit) {
            const glm::dvec3 nn = unit_or_zero(normal_of(a));
            ideal = is_object ? model(nn, position_of(a)) : model_poly(nn);
          } else {
            ideal = rgb_of(a);
          }
          if (rec.mode == core::shading::flat) same = flat_value;
          else if (per_pixel_model) same = ideal;
          else same = rgb_of(a);
          for (std::size_t c = 0; c < 3; ++c) {
            rf.same_model[3 * pix + c] = same[static_cast<glm::length_t>(c)];
            rf.ideal[3 * pix + c] = ideal[static_cast<glm::length_t>(c)];
          }
        }
      }
    }
    if (core_depth && row0 <= row1)
      std::fill(fragment_z.begin() + static_cast<std::ptrdiff_t>(row0) * w, fragment_z.begin() + static_cast<std::ptrdiff_t>(row1 + 1) * w,
                std::uint16_t{0xffff});
  }
  // A pixel the outline covers and no part does is covered for the
  // reference all the same (in the background colour), when nothing else
  // was drawn there: it counts as a coverage mismatch.
  for (auto& [key, oc] : outlines) {
    for (std::int64_t j = oc.j0; j < oc.j0 + oc.h; ++j)
      for (std::int64_t i = oc.i0; i < oc.i0 + oc.w; ++i) {
        if (oc.claimed[static_cast<std::size_t>((j - oc.j0) * oc.w + (i - oc.i0))]) continue;
        if (!inside_even_odd(oc.outline, 16 * i + 8, 16 * j + 8)) continue;
        const std::size_t pix = static_cast<std::size_t>(j) * static_cast<std::size_t>(w) + static_cast<std::size_t>(i);
        if (zbuf[pix] == 0xffff) rf.covered[pix] = 1;
      }
  }
  return rf;
}

error_stats compare_images(const rgb_image& core, const std::vector<std::uint8_t>& core_covered,
                           const std::vector<double>& reference, const std::vector<std::uint8_t>& reference_covered) {
  error_stats s;
  double sum2 = 0.0, sum1 = 0.0;
  const std::size_t npix = core_covered.size();
  for (std::size_t i = 0; i < npix; ++i) {
    const bool a = core_covered[i] != 0, b = reference_covered[i] != 0;
    if (a != b) { ++s.coverage_mismatch; continue; }
    if (!a) continue;
    ++s.compared_pixels;
    for (std::size_t c = 0; c < 3; ++c) {
      const double e = std::abs(static_cast<double>(core.rgb[3 * i + c]) - reference[3 * i + c]);
      s.max_abs_err = std::max(s.max_abs_err, e);
      sum1 += e;
      sum2 += e * e;
    }
  }
  s.rmse = s.compared_pixels > 0 ? std::sqrt(sum2 / (3.0 * static_cast<double>(s.compared_pixels))) : 0.0;
  s.mean_abs_err = s.compared_pixels > 0 ? sum1 / (3.0 * static_cast<double>(s.compared_pixels)) : 0.0;
  s.psnr_db = s.rmse > 0.0 ? 20.0 * std::log10(255.0 / s.rmse) : std::numeric_limits<double>::infinity();
  return s;
}

std::vector<std::uint8_t> core_coverage(const scene_desc& scene, const render_options& options, std::uint64_t frame,
                                        const rgb_image& first) {
  scene_desc other = scene;
  for (int& c : other.output.background) c = c < 128 ? 255 : 0;
  frame_renderer r(other, options);
  const rgb_image second = render_image(r, frame);
  std::vector<std::uint8_t> cov(static_cast<std::size_t>(first.width) * static_cast<std::size_t>(first.height), 0);
  for (std::size_t i = 0; i < cov.size(); ++i)
    cov[i] = first.rgb[3 * i] == second.rgb[3 * i] && first.rgb[3 * i + 1] == second.rgb[3 * i + 1] &&
                     first.rgb[3 * i + 2] == second.rgb[3 * i + 2]
                 ? 1
                 : 0;
  return cov;
}

reference_comparison compare_with_reference(const scene_desc& scene, const numeric_config& numeric, std::uint64_t frame,
                                            int band_lines) {
  reference_comparison rc;
  render_options opt;
  opt.format = pixel_format::rgb888;
  opt.numeric = numeric;
  opt.band_lines = band_lines;
  frame_renderer r(scene, opt);
  rc.core = render_image(r, frame);
  rc.reference = render_reference(scene, r.last_geometry(), frame);
  rc.core_covered = core_coverage(scene, opt, frame, rc.core);
  rc.same_model = compare_images(rc.core, rc.core_covered, rc.reference.same_model, rc.reference.covered);
  rc.model = compare_images(rc.core, rc.core_covered, rc.reference.ideal, rc.reference.covered);
  return rc;
}

// ---- error map ------------------------------------------------------------

namespace {

// 3x5 glyphs, rows top to bottom, bit 2 = left column.
struct glyph { char c; std::uint8_t rows[5]; };
constexpr glyph font[] = {
    {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}}, {'2', {7, 1, 7, 4, 7}}, {'3', {7, 1, 7, 1, 7}},
    {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 7, 1, 7}}, {'6', {7, 4, 7, 5, 7}}, {'7', {7, 1, 1, 1, 1}},
    {'8', {7, 5, 7, 5, 7}}, {'9', {7, 5, 7, 1, 7}}, {'.', {0, 0, 0, 0, 2}}, {'L', {4, 4, 4, 4, 7}},
    {'S', {7, 4, 7, 1, 7}}, {'B', {6, 5, 6, 5, 6}}, {'e', {0, 7, 7, 4, 7}}, {'+', {0, 2, 7, 2, 0}},
    {'-', {0, 0, 7, 0, 0}},
};

void put(rgb_image& im, int x, int y, std::array<std::uint8_t, 3> c) {
  if (x < 0 || y < 0 || x >= im.width || y >= im.height) return;
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(im.width) + static_cast<std::size_t>(x));
  for (std::size_t k = 0; k < 3; ++k) im.rgb[i + k] = c[k];
}

void text(rgb_image& im, int x, int y, const std::string& s, std::array<std::uint8_t, 3> c) {
  for (char ch : s) {
    for (const glyph& g : font)
      if (g.c == ch)
        for (int r = 0; r < 5; ++r)
          for (int b = 0; b < 3; ++b)
            if (g.rows[r] & (4 >> b)) put(im, x + b, y + r, c);
    x += 4;
  }
}

std::array<std::uint8_t, 3> ramp(double t) {
  static constexpr double stops[5][3] = {{0, 0, 0}, {80, 0, 160}, {220, 40, 40}, {255, 160, 0}, {255, 255, 170}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  std::array<std::uint8_t, 3> c{};
  for (std::size_t k = 0; k < 3; ++k)
    c[k] = static_cast<std::uint8_t>(std::lround(stops[i][k] + f * (stops[i + 1][k] - stops[i][k])));
  return c;
}

double nice_ceiling(double v) {
  if (v <= 1.0) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= v) return m * p;
  return 10.0 * p;
}

std::string label(double v) {
  char b[16];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

rgb_image error_map_image(const reference_comparison& c) {
  const int w = c.core.width, h = c.core.height;
  constexpr int panel = 44;
  rgb_image im;
  im.width = w + panel;
  im.height = std::max(h, 72);
  im.rgb.assign(3 * static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height), 24);
  const double vmax = nice_ceiling(c.same_model.max_abs_err);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      const bool a = c.core_covered[i] != 0, b = c.reference.covered[i] != 0;
      if (a != b) { put(im, x, y, {255, 0, 255}); continue; }
      if (!a) { put(im, x, y, {48, 48, 48}); continue; }
      double e = 0.0;
      for (std::size_t k = 0; k < 3; ++k)
        e = std::max(e, std::abs(static_cast<double>(c.core.rgb[3 * i + k]) - c.reference.same_model[3 * i + k]));
      put(im, x, y, ramp(e / vmax));
    }
  // scale bar: vmax at the top, 0 at the bottom
  const int bx = w + 6, top = 10, bottom = im.height - 10;
  text(im, bx, 2, "LSB", {230, 230, 230});
  for (int y = top; y <= bottom; ++y) {
    const auto col = ramp(static_cast<double>(bottom - y) / static_cast<double>(bottom - top));
    for (int x = bx; x < bx + 10; ++x) put(im, x, y, col);
  }
  const std::array<std::uint8_t, 3> white{230, 230, 230};
  for (int k = 0; k <= 4; ++k) {
    const int y = bottom - (bottom - top) * k / 4;
    put(im, bx + 10, y, white);
    put(im, bx + 11, y, white);
    text(im, bx + 13, y - 2, label(vmax * k / 4.0), white);
  }
  return im;
}

}  // namespace scanshade::sim
