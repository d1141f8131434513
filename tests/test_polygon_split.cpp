// Outlines that are not simple polygons: the convex parts of
// partition_even_odd cover each pixel centre of the even-odd region exactly
// once under the core's top-left rule, and none outside it. Checked against
// an oracle written here in doubles (crossing number at pixel centres), on
// rings, frames, keyholes, touching corners, overlapping edges, the issue's
// bowtie and pentagram, and a random family of self-intersecting outlines.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "scanshade/sim/mesh_build.hpp"
#include "scanshade/sim/polygon_split.hpp"
#include "scanshade/sim/reference.hpp"
#include "scanshade/sim/scene_desc.hpp"

using namespace scanshade::sim;

namespace {

constexpr int grid = 16;  // the core's 1/16 px

std::vector<grid_point> pixels_to_grid(const std::vector<std::pair<double, double>>& px) {
  std::vector<grid_point> g;
  for (auto [x, y] : px) g.push_back({std::llround(x * grid), std::llround(y * grid)});
  return g;
}

// Even-odd at the pixel centre (16 i + 8, 16 j + 8), in doubles, for points
// that are on no edge (the oracle for outlines whose edges miss every centre).
bool oracle_inside(const std::vector<grid_point>& o, double px, double py) {
  bool in = false;
  for (std::size_t i = 0, n = o.size(); i < n; ++i) {
    const double ax = static_cast<double>(o[i].x), ay = static_cast<double>(o[i].y);
    const double bx = static_cast<double>(o[(i + 1) % n].x), by = static_cast<double>(o[(i + 1) % n].y);
    if ((ay > py) == (by > py)) continue;
    if (ax + (py - ay) * (bx - ax) / (by - ay) > px) in = !in;
  }
  return in;
}

// The core's coverage of one convex part: centre inside, or on a left or
// top edge (scene.hpp's definition), written out here on its own.
bool part_covers(const std::vector<grid_point>& pts, const std::vector<std::uint32_t>& part, std::int64_t px,
                 std::int64_t py) {
  const std::size_t n = part.size();
  long double area2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const grid_point a = pts[part[i]], b = pts[part[(i + 1) % n]];
    area2 += static_cast<long double>(a.x) * static_cast<long double>(b.y) -
             static_cast<long double>(b.x) * static_cast<long double>(a.y);
  }
  for (std::size_t i = 0; i < n; ++i) {
    grid_point a = pts[part[i]], b = pts[part[(i + 1) % n]];
    if (area2 < 0) std::swap(a, b);  // then the inside is f > 0
    const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
    const std::int64_t f = dx * (py - a.y) - dy * (px - a.x);
    const bool top_left = dy < 0 || (dy == 0 && dx > 0);  // a left edge, or a horizontal top edge (y down)
    if (f < 0 || (f == 0 && !top_left)) return false;
  }
  return true;
}

struct tally {
  int region = 0;     // centres the oracle puts inside
  int covered = 0;    // centres covered by exactly one part
  int doubled = 0;    // centres covered by two or more parts
  int outside = 0;    // centres covered outside the region
  int missing = 0;    // centres inside the region that no part covers
  std::vector<grid_point> differ;  // the centres counted in outside and missing
};

// Runs the partition and counts over the w x h pixels; `oracle` decides the region.
template <class Oracle>
tally count(const std::vector<grid_point>& outline, int w, int h, Oracle oracle, even_odd_parts* keep = nullptr) {
  const even_odd_parts parts = partition_even_odd(outline, 64);
  EXPECT_TRUE(parts.ok);
  for (const auto& p : parts.parts) EXPECT_LE(p.size(), 64u);
  tally t;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const std::int64_t px = grid * i + grid / 2, py = grid * j + grid / 2;
      int k = 0;
      for (const auto& p : parts.parts) k += part_covers(parts.points, p, px, py) ? 1 : 0;
      const bool in = oracle(px, py);
      t.region += in;
      if (k == 1 && in) ++t.covered;
      if (k > 1) ++t.doubled;
      if (k > 0 && !in) ++t.outside;
      if (k == 0 && in) ++t.missing;
      if ((k > 0) != in) t.differ.push_back({px, py});
    }
  if (keep) *keep = parts;
  return t;
}

// How far (grid steps) the farthest of `centres` lies from the outline.
double farthest_from(const std::vector<grid_point>& o, const std::vector<grid_point>& centres) {
  double farthest = 0.0;
  for (const grid_point& c : centres) {
    double d = 1e30;
    for (std::size_t k = 0; k < o.size(); ++k) {
      const grid_point a = o[k], b = o[(k + 1) % o.size()];
      const double ux = static_cast<double>(b.x - a.x), uy = static_cast<double>(b.y - a.y);
      const double wx = static_cast<double>(c.x - a.x), wy = static_cast<double>(c.y - a.y);
      const double len2 = ux * ux + uy * uy;
      const double u = len2 > 0 ? std::clamp((wx * ux + wy * uy) / len2, 0.0, 1.0) : 0.0;
      d = std::min(d, std::hypot(wx - u * ux, wy - u * uy));
    }
    farthest = std::max(farthest, d);
  }
  return farthest;
}

tally count_exact(const std::vector<grid_point>& outline, int w, int h) {
  return count(outline, w, h, [&](std::int64_t px, std::int64_t py) { return inside_even_odd(outline, px, py); });
}

void expect_exact(const tally& t, int region) {
  EXPECT_EQ(t.region, region);
  EXPECT_EQ(t.covered, region);
  EXPECT_EQ(t.doubled, 0);
  EXPECT_EQ(t.outside, 0);
  EXPECT_EQ(t.missing, 0);
}

}  // namespace

TEST(EvenOddRule, TieRuleIsTopLeft) {
  // the square (0,0)-(2,2) px: centres on its left and top edges are in
  const std::vector<grid_point> sq{{0, 0}, {32, 0}, {32, 32}, {0, 32}};
  EXPECT_TRUE(inside_even_odd(sq, 0, 0));     // top-left corner
  EXPECT_TRUE(inside_even_odd(sq, 0, 16));    // left edge
  EXPECT_TRUE(inside_even_odd(sq, 16, 0));    // top edge
  EXPECT_FALSE(inside_even_odd(sq, 32, 16));  // right edge
  EXPECT_FALSE(inside_even_odd(sq, 16, 32));  // bottom edge
  EXPECT_FALSE(inside_even_odd(sq, 32, 0));   // top-right corner
}

TEST(OutlineSimplicity, Classes) {
  EXPECT_TRUE(is_simple_outline(pixels_to_grid({{0, 0}, {10, 0}, {10, 10}, {0, 10}})));
  EXPECT_TRUE(is_simple_outline(pixels_to_grid({{0, 0}, {5, 0}, {10, 0}, {10, 10}, {0, 10}})));  // straight corner
  EXPECT_FALSE(is_simple_outline(pixels_to_grid({{0, 0}, {10, 10}, {10, 0}, {0, 10}})));         // bowtie
  EXPECT_FALSE(is_simple_outline(pixels_to_grid({{0, 0}, {10, 0}, {10, 10}, {5, 0}, {0, 10}})));  // touches an edge
  EXPECT_FALSE(is_simple_outline(pixels_to_grid({{0, 0}, {10, 0}, {5, 0}, {5, 10}})));            // folds back
}

// The issue's ring: 80 x 80 with a 40 x 40 hole, the bridge at the top.
TEST(EvenOddParts, IssueRing) {
  const auto ring = pixels_to_grid({{10, 10}, {10, 90}, {90, 90}, {90, 10}, {50, 10}, {50, 30}, {70, 30}, {70, 70},
                                    {30, 70}, {30, 30}, {50, 30}, {50, 10}});
  expect_exact(count_exact(ring, 100, 100), 4800);
  expect_exact(count(ring, 100, 100, [&](std::int64_t x, std::int64_t y) { return oracle_inside(ring, static_cast<double>(x), static_cast<double>(y)); }), 4800);
}

TEST(EvenOddParts, IssueBowtieAndPentagram) {
  const auto bowtie = pixels_to_grid({{10, 10}, {90, 90}, {90, 10}, {10, 90}});
  expect_exact(count_exact(bowtie, 100, 100), 3200);
  const auto star = pixels_to_grid({{50, 5}, {79, 96}, {2, 40}, {98, 40}, {21, 96}});
  const tally t = count_exact(star, 100, 100);
  EXPECT_EQ(t.region, 1953);
  EXPECT_EQ(t.doubled, 0);
  // the pentagram's crossings are off the grid: see CrossingsOffTheGrid
  EXPECT_EQ(t.outside + t.missing, 3);
  EXPECT_LE(farthest_from(star, t.differ), 0.5);  // each within 1/32 px of an edge
  std::printf("[ measured ] pentagram: %d differ, at most %.3f grid steps from an edge\n", t.outside + t.missing,
              farthest_from(star, t.differ));
}

TEST(EvenOddParts, RingsFramesKeyholesTouching) {
  // square frame, bridge on the left side
  expect_exact(count_exact(pixels_to_grid({{10, 10}, {10, 50}, {20, 50}, {20, 20}, {80, 20}, {80, 80}, {20, 80},
                                           {20, 50}, {10, 50}, {10, 90}, {90, 90}, {90, 10}}),
                           100, 100),
               80 * 80 - 60 * 60);
  // thin frame (1 px wide), bridge at a corner, inner loop the same way round
  expect_exact(count_exact(pixels_to_grid({{10, 10}, {10, 90}, {90, 90}, {90, 10}, {10, 10}, {11, 11}, {89, 11},
                                           {89, 89}, {11, 89}, {11, 11}}),
                           100, 100),
               80 * 80 - 78 * 78);
  // circular ring, 48 sides, bridge along the +x axis, odd places
  for (int at : {0, 7, 30}) {
    std::vector<std::pair<double, double>> c;
    const int n = 48;
    for (int k = 0; k <= n; ++k) {
      const double a = 2 * 3.14159265358979 * (k + at) / n;
      c.push_back({50 + 40 * std::cos(a), 50 + 40 * std::sin(a)});
    }
    for (int k = 0; k <= n; ++k) {
      const double a = -2 * 3.14159265358979 * (k - at) / n;
      c.push_back({50 + 25 * std::cos(a), 50 + 25 * std::sin(a)});
    }
    const auto ring = pixels_to_grid(c);
    const tally t = count_exact(ring, 100, 100);
    expect_exact(t, t.region);
    EXPECT_GT(t.region, 2500);
    EXPECT_EQ(t.region, count(ring, 100, 100, [&](std::int64_t x, std::int64_t y) {
                          return oracle_inside(ring, static_cast<double>(x), static_cast<double>(y));
                        }).region);
  }
  // two squares touching at a corner, one outline
  expect_exact(count_exact(pixels_to_grid({{10, 10}, {50, 10}, {50, 50}, {90, 50}, {90, 90}, {50, 90}, {50, 50}, {10, 50}}),
                           100, 100),
               2 * 1600);
  // a hole touching the outer edge at one corner
  expect_exact(count_exact(pixels_to_grid({{10, 10}, {50, 10}, {30, 40}, {70, 40}, {50, 10}, {90, 10}, {90, 90}, {10, 90}}),
                           100, 100),
               6400 - 600);
  // collinear overlapping edges: a square whose top edge is walked three times
  expect_exact(count_exact(pixels_to_grid({{10, 10}, {90, 10}, {30, 10}, {70, 10}, {90, 10}, {90, 90}, {10, 90}}), 100, 100),
               6400);
}

// Two holes and an island in one hole, one outline: outer 80 x 80, holes
// 20 x 20 and 30 x 30 (each reached over its own bridge), and in the second
// hole a 10 x 10 island reached over a bridge from that hole.
TEST(EvenOddParts, TwoHolesAndAnIsland) {
  const auto o = pixels_to_grid({{10, 10}, {10, 90}, {90, 90}, {90, 10},
                                 // bridge down to hole 1 (20..40 x 20..40), walked clockwise on screen
                                 {30, 10}, {30, 20}, {40, 20}, {40, 40}, {20, 40}, {20, 20}, {30, 20}, {30, 10},
                                 // bridge down to hole 2 (50..80 x 50..80), then to the island (60..70)
                                 {60, 10}, {60, 50}, {80, 50}, {80, 80}, {60, 80}, {60, 70}, {60, 60}, {70, 60},
                                 {70, 70}, {60, 70}, {60, 80}, {50, 80}, {50, 50}, {60, 50}, {60, 10}});
  expect_exact(count_exact(o, 100, 100), 6400 - 400 - 900 + 100);
  expect_exact(count(o, 100, 100, [&](std::int64_t x, std::int64_t y) {
                 return oracle_inside(o, static_cast<double>(x), static_cast<double>(y));
               }), 6400 - 400 - 900 + 100);
}

// Weakly simple rings: random convex outer and inner polygons (the inner one
// inside the outer), the bridge from a random outer corner to a random inner
// one, the inner loop walked either way round (either way the even-odd rule
// makes it a hole). A bridge that passes through the hole crosses inner
// edges; where such a crossing is off the grid the centres may differ by the
// rounding bound of RandomSelfIntersectingFamily, elsewhere the parts are exact.
TEST(EvenOddParts, RandomKeyholes) {
  std::mt19937 rng(7);
  int exact = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const int no = 3 + static_cast<int>(rng() % 30), ni = 3 + static_cast<int>(rng() % 30);
    const double r_in = (0.2 + 0.7 * static_cast<double>(rng() % 100) / 100.0) * 30.0 * std::cos(3.14159265358979 / no);
    std::vector<std::pair<double, double>> outer, inner, c;
    for (int k = 0; k < no; ++k) {
      const double a = 2 * 3.14159265358979 * k / no;
      outer.push_back({32 + 30 * std::cos(a), 32 + 30 * std::sin(a)});
    }
    for (int k = 0; k < ni; ++k) {
      const double a = 2 * 3.14159265358979 * k / ni;
      inner.push_back({32 + r_in * std::cos(a), 32 + r_in * std::sin(a)});
    }
    if (trial % 2) std::reverse(inner.begin(), inner.end());
    const std::size_t bo = rng() % outer.size();
    std::size_t bi = rng() % inner.size();
    if (trial % 4 >= 2) {  // half of them: the bridge to the nearest inner corner, clear of the hole
      auto d2 = [&](std::size_t k) { return std::pow(inner[k].first - outer[bo].first, 2) + std::pow(inner[k].second - outer[bo].second, 2); };
      for (std::size_t k = 0; k < inner.size(); ++k)
        if (d2(k) < d2(bi)) bi = k;
    }
    for (std::size_t k = 0; k <= outer.size(); ++k) c.push_back(outer[(bo + k) % outer.size()]);
    for (std::size_t k = 0; k <= inner.size(); ++k) c.push_back(inner[(bi + k) % inner.size()]);
    const auto o = pixels_to_grid(c), og = pixels_to_grid(outer), ig = pixels_to_grid(inner);
    const tally t = count(o, 64, 64, [&](std::int64_t x, std::int64_t y) {
      return inside_even_odd(og, x, y) && !inside_even_odd(ig, x, y);
    });
    SCOPED_TRACE(trial);
    EXPECT_GT(t.region, 0);
    if (partition_even_odd(o, 64).crossings.empty()) {
      expect_exact(t, t.region);
      ++exact;
    } else {
      EXPECT_EQ(t.doubled, 0);
      EXPECT_LE(farthest_from(o, t.differ), std::sqrt(0.5));
    }
  }
  std::printf("[ measured ] random keyholes: %d of 100 without a crossing, those exact\n", exact);
  EXPECT_GT(exact, 50);
}

// Random outlines of 5 to 24 corners. Rectilinear ones cross only on the
// grid: exact. Others cross off it; a crossing is rounded to the nearest
// grid point (it moves at most sqrt(1/2) grid step) and the two edges bend
// through it, so a centre that close to an edge next to a crossing may
// change side: every centre that differs from the rule must be that close to
// the outline.
TEST(EvenOddParts, RandomSelfIntersectingFamily) {
  std::mt19937 rng(13);
  int crossings = 0, mismatched = 0, region = 0, far = 0;
  const double bound = std::sqrt(0.5);  // a point rounded to nearest in x and y moves at most this far
  double farthest = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 5 + static_cast<int>(rng() % 20);
    const bool rectilinear = trial % 3 == 0;  // also repeats, collinear overlaps, touching corners
    std::vector<grid_point> o;
    auto coord = [&] { return static_cast<std::int64_t>(rectilinear ? (rng() % 9) * 7 * grid : rng() % (60 * grid)); };
    for (int k = 0; k < n; ++k) {
      if (rectilinear) {
        const std::int64_t x = k % 2 ? o.back().x : coord(), y = k % 2 || k == 0 ? coord() : o.back().y;
        o.push_back({x, y});
      } else {
        o.push_back({coord(), coord()});
      }
    }
    if (rectilinear && n % 2) o.push_back({o.front().x, o.back().y});  // close with a vertical then horizontal edge
    if (rectilinear) o.push_back({o.back().x, o.front().y});
    const tally t = count_exact(o, 64, 64);
    const even_odd_parts parts = partition_even_odd(o, 64);
    EXPECT_EQ(t.doubled, 0) << trial;
    region += t.region;
    mismatched += t.outside + t.missing;
    crossings += static_cast<int>(parts.crossings.size());
    if (rectilinear) {
      EXPECT_EQ(t.outside + t.missing, 0) << trial;
    }
    const double d = farthest_from(o, t.differ);
    far += d <= bound ? 0 : 1;
    farthest = std::max(farthest, d);
  }
  std::printf("random family: %d centres in the regions, %d crossings added, %d centres differ (%.3f%%), "
              "at most %.3f grid steps from the outline\n",
              region, crossings, mismatched, 100.0 * mismatched / region, farthest);
  EXPECT_EQ(far, 0);
  EXPECT_GT(crossings, 1000);
}

// The issue's three [[polygon]] scenes through the loader, the core and the
// reference (which decides coverage from the outline): what the core covers
// and how many pixels the two disagree on. The ring and the bowtie cross only
// on the grid; the pentagram's five crossings are off it, and rounding them
// leaves three pixel centres that lie within 1/32 px of an edge on the other
// side (the core covers 1,952 of the rule's 1,953 centres). thin-ring is an
// OBJ face with a hole written with a bridge (radii 1 and 0.85, 64 sides,
// 50 px per unit); before the even-odd split it drew 7,860 px, a disc.
// u-shape is simple and concave: split as before, 4,000 px.
TEST(EvenOddScenes, IssueExamplesThroughCoreAndReference) {
  const struct { const char* name; std::uint64_t core_pixels, mismatch; } cases[] = {
      {"ring", 4800, 0}, {"bowtie", 3200, 0}, {"pentagram", 1952, 3}, {"thin-ring", 2204, 0}, {"u-shape", 4000, 0}};
  for (const auto& c : cases) {
    const scene_desc s = load_scene(std::string(SCANSHADE_TEST_DATA) + "/polygon-split/" + c.name + ".toml");
    for (const shading_mode mode : {shading_mode::flat, shading_mode::gouraud}) {
      scene_desc m = s;
      override_shading(m, mode);
      const reference_comparison rc = compare_with_reference(m, numeric_config{}, 0);
      const auto core_pixels = static_cast<std::uint64_t>(std::count(rc.core_covered.begin(), rc.core_covered.end(), 1));
      EXPECT_EQ(core_pixels, c.core_pixels) << c.name;
      EXPECT_EQ(rc.same_model.coverage_mismatch, c.mismatch) << c.name;
      EXPECT_LE(rc.same_model.max_abs_err, 1.0) << c.name;
      if (std::string(c.name) == "thin-ring") {  // within 2 % of the two 64-gons' area difference
        const double area = 0.5 * 64 * std::sin(2 * 3.14159265358979323846 / 64) * (1.0 - 0.85 * 0.85) * 50 * 50;
        EXPECT_NEAR(static_cast<double>(core_pixels), area, 0.02 * area);
      }
      std::printf("[ measured ] %s: core %llu px, coverage_mismatch %llu, max_abs_err %.3f\n", c.name,
                  static_cast<unsigned long long>(core_pixels),
                  static_cast<unsigned long long>(rc.same_model.coverage_mismatch), rc.same_model.max_abs_err);
    }
  }
}

// Mesh building: a face with a hole written with a bridge edge comes out as
// convex parts of the ring alone, all facing the face's way and sharing the
// outline; a pentagram face as its five points.
TEST(EvenOddMesh, RingAndPentagramFaces) {
  auto area = [](const mesh_desc& m) {
    double a = 0.0;
    for (const auto& f : m.faces)
      for (std::size_t k = 0; k < f.vertices.size(); ++k) {
        const glm::dvec3 p = m.vertices[f.vertices[k]].position, q = m.vertices[f.vertices[(k + 1) % f.vertices.size()]].position;
        a += 0.5 * (p.x * q.y - q.x * p.y);
      }
    return a;
  };
  polygon_soup ring;
  ring.positions = {{0, 0, 0}, {8, 0, 0}, {8, 8, 0}, {0, 8, 0}, {2, 2, 0}, {2, 6, 0}, {6, 6, 0}, {6, 2, 0}};
  ring.polygons = {{0, 1, 2, 3, 0, 4, 5, 6, 7, 4}};
  const mesh_desc m = build_mesh(ring, {});
  EXPECT_DOUBLE_EQ(area(m), 64.0 - 16.0);
  ASSERT_EQ(m.outlines.size(), 1u);
  for (const auto& f : m.faces) {
    EXPECT_EQ(f.outline, 0);
    EXPECT_EQ(f.normal, glm::dvec3(0, 0, 1));
  }
  polygon_soup star;
  for (int k = 0; k < 5; ++k) {
    const double a = 3.14159265358979 / 2 + 4 * 3.14159265358979 * k / 5;
    star.positions.push_back({std::cos(a), std::sin(a), 0.0});
  }
  star.polygons = {{0, 1, 2, 3, 4}};
  const mesh_desc ms = build_mesh(star, {});
  EXPECT_EQ(ms.faces.size(), 5u);          // the five points; the centre (wound twice) is left out
  EXPECT_EQ(ms.vertices.size(), 10u);      // five corners and five crossings
  // the points: ten triangles centre-corner-crossing (the filled star) less
  // the inner pentagon; crossings at radius cos 72 / cos 36
  const double pi = 3.14159265358979323846, ri = std::cos(2 * pi / 5) / std::cos(pi / 5);
  const double star_area = 10 * 0.5 * ri * std::sin(pi / 5), pent = 2.5 * ri * ri * std::sin(2 * pi / 5);
  EXPECT_NEAR(area(ms), star_area - pent, 1e-6);
}

// An uneven figure eight: both loops are filled and both face the way of the
// Newell normal (the larger loop's), although the small one is wound the
// other way.
TEST(EvenOddMesh, FigureEightFacesOneWay) {
  polygon_soup eight;
  eight.positions = {{0, 0, 0}, {4, 4, 0}, {4, 0, 0}, {0, 4, 0}, {-1, 4, 0}, {-1, 0, 0}};
  // (0,0) -> (4,4) -> (4,0) -> (0,4) -> (-1,4) -> (-1,0): crossing at (2,2)
  eight.polygons = {{0, 1, 2, 3, 4, 5}};
  const mesh_desc m = build_mesh(eight, {});
  double area = 0.0;
  for (const auto& f : m.faces) {
    EXPECT_EQ(f.normal, glm::dvec3(0, 0, 1));
    for (std::size_t k = 0; k < f.vertices.size(); ++k) {
      const glm::dvec3 p = m.vertices[f.vertices[k]].position, q = m.vertices[f.vertices[(k + 1) % f.vertices.size()]].position;
      area += 0.5 * (p.x * q.y - q.x * p.y);  // positive: counter-clockwise seen from +z
    }
  }
  EXPECT_DOUBLE_EQ(area, 4.0 + 8.0);  // the right lobe (4, clockwise as written) and the left one (8)
  // a symmetric bowtie's windings cancel: no front, dropped like a face without area
  polygon_soup bowtie;
  bowtie.positions = {{0, 0, 0}, {4, 4, 0}, {4, 0, 0}, {0, 4, 0}};
  bowtie.polygons = {{0, 1, 2, 3}};
  mesh_build_stats st;
  EXPECT_TRUE(build_mesh(bowtie, {}, &st).faces.empty());
  EXPECT_EQ(st.dropped_degenerate, 1u);
}
