// Mesh building: clean polygons, split concave ones into convex parts, Newell
// face normals, crease-angle vertex normals, shared vertices.
#include "scanshade/sim/mesh_build.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include <glm/geometric.hpp>

#include "scanshade/core/frame.hpp"
#include "scanshade/sim/polygon_split.hpp"

namespace scanshade::sim {
namespace {

using index_list = std::vector<std::uint32_t>;

double cross2(glm::dvec2 a, glm::dvec2 b) { return a.x * b.y - a.y * b.x; }

double signed_area_2d(const std::vector<glm::dvec2>& pts) {
  double twice = 0.0;
  for (std::size_t i = 0, n = pts.size(); i < n; ++i) twice += cross2(pts[i], pts[(i + 1) % n]);
  return 0.5 * twice;
}

// Sign of the turn at b (a -> b -> c), 0 when collinear within a relative
// tolerance (so that snapped or generated points on a line count as on it).
int turn_sign(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  const glm::dvec2 e0 = b - a, e1 = c - b;
  const double cr = cross2(e0, e1);
  const double tol = 1e-12 * glm::length(e0) * glm::length(e1);
  return cr > tol ? 1 : (cr < -tol ? -1 : 0);
}

bool convex_ccw(const std::vector<glm::dvec2>& pts, const index_list& poly) {
  std::vector<glm::dvec2> p;
  p.reserve(poly.size());
  for (auto i : poly) p.push_back(pts[i]);
  return is_convex_2d(p) && signed_area_2d(p) > 0.0;
}

// Strictly inside or on the boundary of the CCW triangle abc.
bool in_triangle(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  return cross2(b - a, p - a) >= 0.0 && cross2(c - b, p - b) >= 0.0 &&
         cross2(a - c, p - c) >= 0.0;
}

// Ear clipping of a CCW simple polygon into triangles (indices into pts).
std::vector<index_list> ear_clip_ccw(const std::vector<glm::dvec2>& pts, index_list ring) {
  std::vector<index_list> tris;
  while (ring.size() > 3) {
    const std::size_t n = ring.size();
    std::size_t ear = n;
    for (std::size_t i = 0; i < n && ear == n; ++i) {
      const auto ia = ring[(i + n - 1) % n], ib = ring[i], ic = ring[(i + 1) % n];
      const int turn = turn_sign(pts[ia], pts[ib], pts[ic]);
      if (turn == 0) {  // a straight corner: no area to clip, just drop it
        ear = i;
        break;
      }
      if (turn < 0) continue;
      bool blocked = false;
      for (std::size_t j = 0; j < n && !blocked; ++j) {
        const auto ip = ring[j];
        if (ip == ia || ip == ib || ip == ic) continue;
        blocked = in_triangle(pts[ip], pts[ia], pts[ib], pts[ic]);
      }
      if (!blocked) ear = i;
    }
    // No ear means the polygon is not simple (or rounding); clip the first
    // corner anyway so the loop ends with every vertex used.
    if (ear == n) ear = 0;
    const auto ia = ring[(ear + n - 1) % n], ib = ring[ear], ic = ring[(ear + 1) % n];
    if (turn_sign(pts[ia], pts[ib], pts[ic]) != 0) tris.push_back({ia, ib, ic});
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(ear));
  }
  if (ring.size() == 3 && turn_sign(pts[ring[0]], pts[ring[1]], pts[ring[2]]) != 0) {
    tris.push_back(ring);
  }
  return tris;
}

// Hertel-Mehlhorn: merge parts across shared diagonals while the union stays
// convex. At most four times as many parts as the optimum, and usually one.
void merge_convex(const std::vector<glm::dvec2>& pts, std::vector<index_list>& parts) {
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t p = 0; p < parts.size() && !merged; ++p) {
      for (std::size_t q = p + 1; q < parts.size() && !merged; ++q) {
        const index_list& P = parts[p];
        const index_list& Q = parts[q];
        for (std::size_t i = 0; i < P.size() && !merged; ++i) {
          const auto a = P[i], b = P[(i + 1) % P.size()];
          auto it = std::find(Q.begin(), Q.end(), b);
          if (it == Q.end()) continue;
          const auto j = static_cast<std::size_t>(it - Q.begin());
          if (Q[(j + 1) % Q.size()] != a) continue;
          // P from b round to a, then Q strictly between a and b.
          index_list u;
          for (std::size_t k = 0; k < P.size(); ++k) u.push_back(P[(i + 1 + k) % P.size()]);
          for (std::size_t k = 2; k < Q.size(); ++k) u.push_back(Q[(j + k) % Q.size()]);
          if (!convex_ccw(pts, u)) continue;
          parts[p] = std::move(u);
          parts.erase(parts.begin() + static_cast<std::ptrdiff_t>(q));
          merged = true;
        }
      }
    }
  }
}

std::vector<index_list> partition(const std::vector<glm::dvec2>& pts, bool merge) {
  const auto n = static_cast<std::uint32_t>(pts.size());
  index_list ring(n);
  for (std::uint32_t i = 0; i < n; ++i) ring[i] = i;
  const bool cw = signed_area_2d(pts) < 0.0;
  if (cw) std::reverse(ring.begin(), ring.end());
  std::vector<index_list> parts;
  if (merge && is_convex_2d(pts)) {
    parts.push_back(ring);
  } else if (!merge) {
    parts = ear_clip_ccw(pts, ring);
  } else {
    // Which ears are cut first decides how well they merge: for small
    // polygons try every starting corner and keep the fewest parts.
    const std::size_t starts = n <= 48 ? n : 1;
    for (std::size_t start = 0; start < starts; ++start) {
      index_list rotated(ring.begin() + static_cast<std::ptrdiff_t>(start), ring.end());
      rotated.insert(rotated.end(), ring.begin(), ring.begin() + static_cast<std::ptrdiff_t>(start));
      auto candidate = ear_clip_ccw(pts, rotated);
      merge_convex(pts, candidate);
      if (start == 0 || candidate.size() < parts.size()) parts = std::move(candidate);
    }
  }
  if (cw) {
    for (auto& part : parts) std::reverse(part.begin(), part.end());
  }
  return parts;
}

struct dvec3_less {
  bool operator()(const glm::dvec3& a, const glm::dvec3& b) const {
    return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
  }
};

struct source_face {
  std::vector<std::uint32_t> pos;        // unique position ids, cleaned
  std::vector<glm::dvec3> file_normals;  // per corner, when given
  glm::dvec3 normal;                     // unit Newell normal
  std::size_t source = 0;                // index in the soup
};

}  // namespace

glm::dvec3 newell_normal(const std::vector<glm::dvec3>& c) {
  glm::dvec3 n{0.0};
  for (std::size_t i = 0, k = c.size(); i < k; ++i) {
    const glm::dvec3& a = c[i];
    const glm::dvec3& b = c[(i + 1) % k];
    n.x += (a.y - b.y) * (a.z + b.z);
    n.y += (a.z - b.z) * (a.x + b.x);
    n.z += (a.x - b.x) * (a.y + b.y);
  }
  const double len = glm::length(n);
  return len > 0.0 ? n / len : glm::dvec3{0.0};
}

bool is_convex_2d(const std::vector<glm::dvec2>& pts) {
  const std::size_t n = pts.size();
  if (n < 3) return false;
  int sign = 0;
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 a = pts[(i + n - 1) % n], b = pts[i], c = pts[(i + 1) % n];
    const int s = turn_sign(a, b, c);
    if (s != 0) {
      if (sign != 0 && s != sign) return false;
      sign = s;
    }
    const glm::dvec2 e0 = b - a, e1 = c - b;
    turning += std::atan2(cross2(e0, e1), glm::dot(e0, e1));
  }
  // A pentagram turns one way at every corner but winds twice.
  return sign != 0 && std::abs(std::abs(turning) - 2.0 * std::numbers::pi) < 1e-6;
}

std::vector<std::vector<std::uint32_t>> convex_partition_2d(const std::vector<glm::dvec2>& pts) {
  if (pts.size() < 3) return {};
  return partition(pts, true);
}

mesh_desc build_mesh(const polygon_soup& soup, const mesh_build_options& options,
                     mesh_build_stats* stats) {
  mesh_build_stats st;
  st.polygons_in = soup.polygons.size();
  const bool file_normals = !soup.corner_normals.empty();
  if (file_normals && soup.corner_normals.size() != soup.polygons.size()) {
    throw std::invalid_argument("build_mesh: corner_normals does not match polygons");
  }

  // Identical positions are one position, whatever their index in the file.
  std::map<glm::dvec3, std::uint32_t, dvec3_less> pos_id;
  std::vector<glm::dvec3> positions;
  std::vector<std::uint32_t> id_of(soup.positions.size());
  for (std::size_t i = 0; i < soup.positions.size(); ++i) {
    auto [it, fresh] = pos_id.try_emplace(soup.positions[i], static_cast<std::uint32_t>(positions.size()));
    if (fresh) positions.push_back(soup.positions[i]);
    id_of[i] = it->second;
  }

  // 1. Clean every polygon and compute its normal.
  std::vector<source_face> faces;
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    const auto& poly = soup.polygons[f];
    source_face sf;
    sf.source = f;
    for (std::size_t c = 0; c < poly.size(); ++c) {
      if (poly[c] >= soup.positions.size()) {
        throw std::invalid_argument("build_mesh: vertex index out of range");
      }
      sf.pos.push_back(id_of[poly[c]]);
      if (file_normals) sf.file_normals.push_back(soup.corner_normals[f].at(c));
    }
    const std::size_t given = sf.pos.size();
    // Repeated corners, then corners on the straight line through their
    // neighbours (including zero-width spikes), until none is left.
    bool changed = true;
    while (changed && sf.pos.size() >= 3) {
      changed = false;
      for (std::size_t i = 0; i < sf.pos.size() && sf.pos.size() >= 3; ++i) {
        const std::size_t n = sf.pos.size();
        const glm::dvec3 a = positions[sf.pos[(i + n - 1) % n]];
        const glm::dvec3 b = positions[sf.pos[i]];
        const glm::dvec3 c = positions[sf.pos[(i + 1) % n]];
        const glm::dvec3 e0 = b - a, e1 = c - b;
        const double l0 = glm::length(e0), l1 = glm::length(e1);
        if (l0 == 0.0 || glm::length(glm::cross(e0, e1)) <= 1e-12 * l0 * l1) {
          sf.pos.erase(sf.pos.begin() + static_cast<std::ptrdiff_t>(i));
          if (file_normals) sf.file_normals.erase(sf.file_normals.begin() + static_cast<std::ptrdiff_t>(i));
          changed = true;
          break;
        }
      }
    }
    st.vertices_removed += given - sf.pos.size();
    if (sf.pos.size() < 3) {
      ++st.dropped_degenerate;
      continue;
    }
    std::vector<glm::dvec3> corners;
    for (auto p : sf.pos) corners.push_back(positions[p]);
    sf.normal = newell_normal(corners);
    if (sf.normal == glm::dvec3{0.0}) {
      ++st.dropped_degenerate;
      continue;
    }
    faces.push_back(std::move(sf));
  }

  // 2. Vertex normals: N_v = sum N_k / |sum N_k| over the faces k at the
  // corner's position whose normal is within the crease angle of this face's.
  std::vector<std::vector<std::uint32_t>> faces_at(positions.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (auto p : faces[f].pos) {
      auto& list = faces_at[p];
      const auto fi = static_cast<std::uint32_t>(f);
      if (std::find(list.begin(), list.end(), fi) == list.end()) list.push_back(fi);
    }
  }
  const double crease = std::clamp(options.crease_deg, 0.0, 180.0);
  const double cos_crease = crease >= 180.0 ? -2.0 : std::cos(crease * std::numbers::pi / 180.0) - 1e-12;

  mesh_desc mesh;
  std::map<std::tuple<std::uint32_t, double, double, double>, std::uint32_t> vertex_of;
  auto output_vertex = [&](std::uint32_t p, const glm::dvec3& nrm) {
    auto [it, fresh] = vertex_of.try_emplace({p, nrm.x, nrm.y, nrm.z}, static_cast<std::uint32_t>(mesh.vertices.size()));
    if (fresh) mesh.vertices.push_back({positions[p], nrm});
    return it->second;
  };

  for (const auto& sf : faces) {
    const std::size_t n = sf.pos.size();
    std::vector<std::uint32_t> corner_vertex(n);
    for (std::size_t c = 0; c < n; ++c) {
      glm::dvec3 nrm;
      if (file_normals) {
        nrm = sf.file_normals[c];
      } else {
        glm::dvec3 sum{0.0};
        std::size_t count = 0;
        for (auto k : faces_at[sf.pos[c]]) {
          if (glm::dot(faces[k].normal, sf.normal) >= cos_crease) {
            sum += faces[k].normal;
            ++count;
          }
        }
        const double len = glm::length(sum);
        nrm = len < 1e-12 * static_cast<double>(count) ? sf.normal : sum / len;
      }
      corner_vertex[c] = output_vertex(sf.pos[c], nrm);
    }

    // 3. Convex parts, in the face's plane.
    const glm::dvec3 nz = sf.normal;
    const glm::dvec3 helper = std::abs(nz.x) < 0.9 ? glm::dvec3{1, 0, 0} : glm::dvec3{0, 1, 0};
    const glm::dvec3 ux = glm::normalize(glm::cross(helper, nz));
    const glm::dvec3 uy = glm::cross(nz, ux);
    std::vector<glm::dvec2> flat(n);
    glm::dvec3 centre{0.0};
    double extent = 0.0;
    for (std::size_t c = 0; c < n; ++c) centre += positions[sf.pos[c]];
    centre /= static_cast<double>(n);
    double off_plane = 0.0;
    for (std::size_t c = 0; c < n; ++c) {
      const glm::dvec3 d = positions[sf.pos[c]] - centre;
      flat[c] = {glm::dot(d, ux), glm::dot(d, uy)};
      extent = std::max(extent, glm::length(d));
      off_plane = std::max(off_plane, std::abs(glm::dot(d, nz)));
    }
    const bool planar = off_plane <= 1e-6 * extent;
    std::vector<index_list> parts;
    std::int32_t outline = -1;
    if (planar && is_convex_2d(flat)) {
      index_list all(n);
      for (std::uint32_t c = 0; c < n; ++c) all[c] = c;
      parts.push_back(std::move(all));
    } else {
      ++st.polygons_split;
      if (planar) {
        outline = static_cast<std::int32_t>(mesh.outlines.size());
        mesh.outlines.push_back(corner_vertex);
      }
      // On a grid of 2^-28 of the face's size in its plane: an outline that
      // meets itself becomes the parts of its even-odd region.
      const double scale = std::ldexp(1.0, 28) / extent;
      std::vector<grid_point> g;
      for (const glm::dvec2& q : flat) g.push_back({std::llround(q.x * scale), std::llround(q.y * scale)});
      if (planar && !is_simple_outline(g)) {
        const even_odd_parts eo = partition_even_odd(g, core::max_polygon_vertices);
        if (!eo.ok) throw input_error("", 0, "face " + std::to_string(sf.source + 1) + ": " + eo.problem);  // the loader names the file
        // Corner k of the parts: an outline corner, or a new vertex where two
        // edges cross (the mean of the points and normals along both edges).
        std::vector<std::uint32_t> vertex_of_point(eo.points.size());
        for (std::size_t c = n; c-- > 0;) vertex_of_point[eo.corner_point[c]] = corner_vertex[c];
        auto along = [&](std::uint32_t edge, const grid_point& at, glm::dvec3& pos, glm::dvec3& nrm) {
          const std::size_t a = edge, b = (edge + 1) % n;
          const glm::dvec2 d = flat[b] - flat[a];
          const glm::dvec2 w = glm::dvec2(static_cast<double>(at.x), static_cast<double>(at.y)) / scale - flat[a];
          const double t = std::clamp(glm::dot(w, d) / glm::dot(d, d), 0.0, 1.0);
          pos += positions[sf.pos[a]] + t * (positions[sf.pos[b]] - positions[sf.pos[a]]);
          nrm += mesh.vertices[corner_vertex[a]].normal + t * (mesh.vertices[corner_vertex[b]].normal - mesh.vertices[corner_vertex[a]].normal);
        };
        for (std::size_t k = eo.first_added; k < eo.points.size(); ++k) {
          glm::dvec3 pos{0.0}, nrm{0.0};
          along(eo.crossings[k - eo.first_added].edge_a, eo.points[k], pos, nrm);
          along(eo.crossings[k - eo.first_added].edge_b, eo.points[k], pos, nrm);
          vertex_of_point[k] = static_cast<std::uint32_t>(mesh.vertices.size());
          mesh.vertices.push_back({0.5 * pos, glm::length(nrm) > 1e-12 ? glm::normalize(nrm) : nz});
        }
        for (const auto& part : eo.parts) {
          const std::size_t fan = options.triangulate ? 3 : part.size();
          for (std::size_t k = 1; k + 1 < part.size(); k += fan - 2) {
            mesh_desc::face face;
            face.vertices.push_back(vertex_of_point[part[0]]);
            for (std::size_t c = k; c < std::min(part.size(), k + fan - 1); ++c) face.vertices.push_back(vertex_of_point[part[c]]);
            face.normal = nz;
            face.outline = outline;
            mesh.faces.push_back(std::move(face));
          }
        }
        continue;
      }
      parts = partition(flat, planar);  // non-planar: triangles, each flat
    }
    for (const auto& part : parts) {
      glm::dvec3 part_normal = nz;
      if (!planar) {
        std::vector<glm::dvec3> pc;
        for (auto c : part) pc.push_back(positions[sf.pos[c]]);
        const glm::dvec3 own = newell_normal(pc);
        if (own != glm::dvec3{0.0}) part_normal = own;
      }
      auto emit = [&](index_list corners) {
        mesh_desc::face face;
        for (auto c : corners) face.vertices.push_back(corner_vertex[c]);
        face.normal = part_normal;
        face.outline = outline;
        mesh.faces.push_back(std::move(face));
      };
      if (options.triangulate && part.size() > 3) {
        for (std::size_t k = 1; k + 1 < part.size(); ++k) emit({part[0], part[k], part[k + 1]});
      } else {
        emit(part);
      }
    }
  }
  if (stats) *stats = st;
  return mesh;
}

}  // namespace scanshade::sim
