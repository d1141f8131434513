// OBJ loading: tinyobjloader parses; a line scan first checks what it would
// accept silently (out-of-range indices only warn, "nan" reads as 0, short
// faces are skipped) so that every error can name its line.
#include "scanshade/sim/obj_mesh.hpp"

#include <tiny_obj_loader.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <glm/geometric.hpp>

namespace scanshade::sim {
namespace {

constexpr double max_coordinate = 1e6;
constexpr std::size_t max_face_corners = 255;

struct index_ref {
  std::int64_t value;
  int line;
};

struct scan_result {
  std::vector<int> face_lines;            // the line of each face, in file order
  std::vector<std::size_t> face_corners;  // and its corner count
  std::int64_t vertex_count = 0;
  std::int64_t normal_count = 0;
};

std::vector<std::string> split_ws(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> tokens;
  for (std::string t; in >> t;) tokens.push_back(t);
  return tokens;
}

bool parse_number(const std::string& token, double& out) {
  errno = 0;
  char* end = nullptr;
  out = std::strtod(token.c_str(), &end);
  return end != token.c_str() && *end == '\0';
}

bool parse_index(const std::string& token, std::int64_t& out) {
  errno = 0;
  char* end = nullptr;
  out = std::strtoll(token.c_str(), &end, 10);  // 64 bits on every target (long is 32 on armhf)
  return end != token.c_str() && *end == '\0' && errno == 0;
}

scan_result scan_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw input_error(path, 0, "cannot open the mesh file");
  scan_result r;
  std::vector<index_ref> positive_v, positive_vn;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    const auto tokens = split_ws(line);
    if (tokens.empty()) continue;
    const std::string& kind = tokens[0];
    auto fail = [&](const std::string& what) { throw input_error(path, line_no, what); };
    if (kind == "v" || kind == "vn") {
      const bool pos = kind == "v";
      if (tokens.size() < 4) fail("'" + kind + "' needs 3 numbers, has " + std::to_string(tokens.size() - 1));
      for (std::size_t i = 1; i < tokens.size(); ++i) {
        double v = 0.0;
        if (!parse_number(tokens[i], v)) fail("'" + kind + "': \"" + tokens[i] + "\" is not a number");
        if (!std::isfinite(v)) fail("'" + kind + "': " + tokens[i] + " is not a finite number");
        if (pos && i <= 3 && std::abs(v) > max_coordinate) {
          fail("'v': coordinate " + tokens[i] + " is outside -1e6..1e6");
        }
      }
      (pos ? r.vertex_count : r.normal_count) += 1;
    } else if (kind == "f") {
      const std::size_t corners = tokens.size() - 1;
      if (corners < 3) fail("face has " + std::to_string(corners) + " vertices, needs at least 3");
      // tinyobjloader keeps a face's corner count in 8 bits: 301 corners would
      // come back as 45 and draw a different polygon without a word.
      if (corners > max_face_corners) {
        fail("face has " + std::to_string(corners) + " vertices, at most " + std::to_string(max_face_corners) +
             " are supported (split the face)");
      }
      for (std::size_t i = 1; i < tokens.size(); ++i) {
        // v, v/vt, v//vn or v/vt/vn
        const std::string& t = tokens[i];
        const auto s1 = t.find('/');
        const std::string vs = t.substr(0, s1);
        std::string ns;
        if (s1 != std::string::npos) {
          const auto s2 = t.find('/', s1 + 1);
          if (s2 != std::string::npos) ns = t.substr(s2 + 1);
        }
        auto check = [&](const std::string& text, std::int64_t count, std::vector<index_ref>& later, const char* what) {
          std::int64_t idx = 0;
          if (!parse_index(text, idx)) fail(std::string("face: ") + what + " index \"" + text + "\" is not an integer");
          if (idx == 0) fail(std::string("face: ") + what + " index 0 (OBJ indices start at 1)");
          if (idx < 0 && idx < -count) {  // not -idx: INT64_MIN has no negation
            fail(std::string("face: ") + what + " index " + text + " refers before the first of the " +
                 std::to_string(count) + " defined so far");
          }
          if (idx > 0) later.push_back({idx, line_no});
        };
        check(vs, r.vertex_count, positive_v, "vertex");
        if (!ns.empty()) check(ns, r.normal_count, positive_vn, "normal");
      }
      r.face_lines.push_back(line_no);
      r.face_corners.push_back(corners);
    }
  }
  for (const auto& ref : positive_v) {
    if (ref.value > r.vertex_count) {
      throw input_error(path, ref.line, "face: vertex index " + std::to_string(ref.value) +
                                            " is outside 1.." + std::to_string(r.vertex_count));
    }
  }
  for (const auto& ref : positive_vn) {
    if (ref.value > r.normal_count) {
      throw input_error(path, ref.line, "face: normal index " + std::to_string(ref.value) +
                                            " is outside 1.." + std::to_string(r.normal_count));
    }
  }
  if (r.face_lines.empty()) throw input_error(path, 0, "the mesh has no faces");
  return r;
}

// tinyobjloader writes "line 12" or "line: 12"; 0 when there is none.
int line_in_message(const std::string& text) {
  for (auto at = text.find("line"); at != std::string::npos; at = text.find("line", at + 1)) {
    std::size_t i = at + 4;
    while (i < text.size() && (text[i] == ':' || text[i] == ' ')) ++i;
    int line = 0;
    bool digits = false;
    for (; i < text.size() && text[i] >= '0' && text[i] <= '9' && line < 100000000; ++i, digits = true) {
      line = line * 10 + (text[i] - '0');
    }
    if (digits) return line;
  }
  return 0;
}

}  // namespace

polygon_soup load_obj_polygons(const std::string& path, bool use_file_normals) {
  const scan_result scan = scan_obj(path);

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, path.c_str(),
                                   nullptr, /*triangulate=*/false);
  if (!ok) {
    std::string text = err.empty() ? "cannot read the OBJ file" : err;
    while (!text.empty() && (text.back() == '\n' || text.back() == '.')) text.pop_back();
    throw input_error(path, line_in_message(text), text);
  }

  polygon_soup soup;
  soup.positions.reserve(attrib.vertices.size() / 3);
  for (std::size_t i = 0; i + 2 < attrib.vertices.size(); i += 3) {
    soup.positions.push_back({attrib.vertices[i], attrib.vertices[i + 1], attrib.vertices[i + 2]});
  }
  const bool with_normals = use_file_normals && !attrib.normals.empty();
  std::size_t face = 0;
  for (const auto& shape : shapes) {
    std::size_t offset = 0;
    for (const auto count : shape.mesh.num_face_vertices) {
      const int line = face < scan.face_lines.size() ? scan.face_lines[face] : 0;
      std::vector<std::uint32_t> poly;
      std::vector<glm::dvec3> normals;
      for (std::size_t c = 0; c < count; ++c) {
        const tinyobj::index_t& idx = shape.mesh.indices[offset + c];
        if (idx.vertex_index < 0 || static_cast<std::size_t>(idx.vertex_index) >= soup.positions.size()) {
          throw input_error(path, line, "face: vertex index out of range");
        }
        poly.push_back(static_cast<std::uint32_t>(idx.vertex_index));
        if (with_normals) {
          if (idx.normal_index < 0 || 3 * static_cast<std::size_t>(idx.normal_index) + 2 >= attrib.normals.size()) {
            throw input_error(path, line,
                              "face corner has no normal, but use_file_normals is set and the file has normals");
          }
          const auto n = 3 * static_cast<std::size_t>(idx.normal_index);
          const glm::dvec3 nrm{attrib.normals[n], attrib.normals[n + 1], attrib.normals[n + 2]};
          const double len = glm::length(nrm);
          if (!(len > 1e-12)) throw input_error(path, line, "face: zero-length normal");
          normals.push_back(nrm / len);
        }
      }
      offset += count;
      if (face < scan.face_corners.size() && scan.face_corners[face] != count) {
        throw input_error(path, line, "face: the OBJ reader saw " + std::to_string(count) + " of its " +
                                          std::to_string(scan.face_corners[face]) + " vertices");
      }
      soup.polygons.push_back(std::move(poly));
      if (with_normals) soup.corner_normals.push_back(std::move(normals));
      ++face;
    }
  }
  if (soup.polygons.empty()) throw input_error(path, 0, "the mesh has no faces");
  return soup;
}

}  // namespace scanshade::sim
