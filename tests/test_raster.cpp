// Scan conversion (core/raster.hpp), driven directly with hand-built
// screen_vertex arrays: coverage against an exact edge-function reference
// with the top-left rule, exactly-once coverage on fans and grids of
// polygons sharing edges, windings, degenerate input, and the interpolated
// values against the exact planar (triangles) or classic polygon (more
// vertices) value computed in double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "scanshade/core/features.hpp"
#include "scanshade/core/frame.hpp"
#include "scanshade/core/raster.hpp"
#include "scanshade/core/scene.hpp"

namespace {

using namespace scanshade;
using core::screen_vertex;

constexpr core::features F = [] {
  core::features f = core::generic_rgb888;
  f.depth_test = false;
  return f;
}();

constexpr std::int32_t S = core::subpixel_one;      // 16
constexpr std::int32_t C = core::sample_offset;     // 8

// A pixel centre in 1/16 px.
constexpr std::int32_t centre(int i) { return S * i + C; }

struct canvas {
  int w, h;
  std::vector<std::uint8_t> rgb;
  std::vector<std::uint16_t> depth;
  canvas(int width, int height)
      : w(width), h(height), rgb(static_cast<std::size_t>(3 * width * height), 0),
        depth(static_cast<std::size_t>(width * height), 0xffff) {}
  std::uint8_t at(int x, int y, int c) const { return rgb[static_cast<std::size_t>(3 * (y * w + x) + c)]; }
};

screen_vertex sv(std::int32_t x, std::int32_t y, int r = 255, int g = 255, int b = 255) {
  screen_vertex v{};
  v.x = x;
  v.y = y;
  v.z = 0;
  v.rgb[0] = r << core::intensity_bits;
  v.rgb[1] = g << core::intensity_bits;
  v.rgb[2] = b << core::intensity_bits;
  v.source = 0;
  return v;
}

// Rasterises one polygon into a fresh canvas. Flat (coverage: every covered
// pixel 255, independent of any interpolation) or Gouraud, unlit.
struct drawn {
  canvas img;
  std::uint64_t covered;
};
drawn draw(const std::vector<screen_vertex>& v, int w, int h, core::shading mode = core::shading::flat) {
  core::scene sc{};
  sc.out.width = w;
  sc.out.height = h;
  drawn d{canvas(w, h), 0};
  core::frame_stats stats{};
  const core::raster_context ctx{&sc, core::band_target{d.img.rgb.data(), d.img.depth.data(), w, w, 0, h}, &stats};
  core::polygon_record pr{};
  pr.first_vertex = 0;
  pr.count = static_cast<std::uint32_t>(v.size());
  pr.mode = mode;
  pr.lit = false;
  for (int c = 0; c < 3; ++c) pr.flat.c[c] = 255 << core::intensity_bits;
  pr.object = 0;
  d.covered = core::raster_polygon<F>(ctx, pr, v.data());
  return d;
}

std::vector<std::uint8_t> mask_of(const drawn& d) {
  std::vector<std::uint8_t> m(static_cast<std::size_t>(d.img.w * d.img.h));
  for (int y = 0; y < d.img.h; ++y)
    for (int x = 0; x < d.img.w; ++x) m[static_cast<std::size_t>(y * d.img.w + x)] = d.img.at(x, y, 1) != 0;
  return m;
}

std::int64_t cross(const screen_vertex& a, const screen_vertex& b, std::int64_t px, std::int64_t py) {
  return (std::int64_t{b.x} - a.x) * (py - a.y) - (std::int64_t{b.y} - a.y) * (px - a.x);
}

// The convention itself, written independently of the raster code: the
// centre is inside every edge, or on an edge that is a left edge (interior
// to its right) or a top edge (horizontal, interior below). Convex polygons.
bool inside_top_left(const std::vector<screen_vertex>& v, std::int64_t px, std::int64_t py) {
  std::int64_t area2 = 0;
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i) area2 += std::int64_t{v[i].x} * v[(i + 1) % n].y - std::int64_t{v[(i + 1) % n].x} * v[i].y;
  if (area2 == 0) return false;
  for (std::size_t i = 0; i < n; ++i) {
    screen_vertex a = v[i], b = v[(i + 1) % n];
    if (a.x == b.x && a.y == b.y) continue;
    if (area2 < 0) std::swap(a, b);  // orient so that the interior has cross > 0
    const std::int64_t e = cross(a, b, px, py);
    if (e < 0) return false;
    if (e == 0) {
      const std::int64_t dx = std::int64_t{b.x} - a.x, dy = std::int64_t{b.y} - a.y;
      const bool left = dy < 0, top = dy == 0 && dx > 0;
      if (!left && !top) return false;
    }
  }
  return true;
}

bool convex(const std::vector<screen_vertex>& v, std::size_t* reflex = nullptr) {
  const std::size_t n = v.size();
  std::int64_t area2 = 0;
  for (std::size_t i = 0; i < n; ++i) area2 += std::int64_t{v[i].x} * v[(i + 1) % n].y - std::int64_t{v[(i + 1) % n].x} * v[i].y;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t c = cross(v[(i + n - 1) % n], v[i], v[(i + 1) % n].x, v[(i + 1) % n].y);
    if ((area2 > 0 && c < 0) || (area2 < 0 && c > 0)) {
      if (reflex) *reflex = i;
      return false;
    }
  }
  return true;
}

// Convex polygons directly; a concave quad as the two triangles on either
// side of the diagonal from its reflex vertex (each pixel in exactly one).
std::vector<std::uint8_t> reference_mask(const std::vector<screen_vertex>& v, int w, int h) {
  std::vector<std::uint8_t> m(static_cast<std::size_t>(w * h));
  std::size_t r = 0;
  const bool cv = convex(v, &r);
  if (!cv && v.size() != 4) ADD_FAILURE() << "the reference handles convex polygons and quads only";
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      bool in = false;
      if (cv) in = inside_top_left(v, centre(x), centre(y));
      else
        in = inside_top_left({v[r], v[(r + 1) % 4], v[(r + 2) % 4]}, centre(x), centre(y)) ||
             inside_top_left({v[r], v[(r + 2) % 4], v[(r + 3) % 4]}, centre(x), centre(y));
      m[static_cast<std::size_t>(y * w + x)] = in;
    }
  return m;
}

std::size_t popcount(const std::vector<std::uint8_t>& m) { return static_cast<std::size_t>(std::count(m.begin(), m.end(), 1)); }

// Compares the drawn coverage with the reference and returns the mask.
std::vector<std::uint8_t> expect_coverage(const std::vector<screen_vertex>& v, int w, int h, const char* what) {
  const drawn d = draw(v, w, h);
  const std::vector<std::uint8_t> got = mask_of(d), want = reference_mask(v, w, h);
  int bad = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto i = static_cast<std::size_t>(y * w + x);
      if (got[i] != want[i] && bad++ < 5) {
        std::string vs;
        for (const auto& p : v) vs += "(" + std::to_string(p.x) + "," + std::to_string(p.y) + ") ";
        ADD_FAILURE() << what << ": pixel (" << x << "," << y << ") drawn " << int{got[i]} << ", the rule says "
                      << int{want[i]} << "; vertices (1/16 px) " << vs;
      }
    }
  EXPECT_EQ(d.covered, popcount(got)) << what << ": the returned count of covered pixels";
  return got;
}

// ---- the fill rule on hand cases ---------------------------------------------

TEST(TopLeft, SquareWithEdgesThroughPixelCentres) {
  // corners on the sample points of pixels (2,2) and (6,6): left and top edges
  // are in, right and bottom edges out: pixels 2..5 in x and y.
  const std::vector<screen_vertex> cw = {sv(centre(2), centre(2)), sv(centre(6), centre(2)), sv(centre(6), centre(6)),
                                         sv(centre(2), centre(6))};
  for (int wind = 0; wind < 2; ++wind) {
    std::vector<screen_vertex> v = cw;
    if (wind) std::reverse(v.begin(), v.end());
    const drawn d = draw(v, 10, 10);
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 10; ++x)
        EXPECT_EQ(d.img.at(x, y, 1) != 0, x >= 2 && x < 6 && y >= 2 && y < 6) << x << "," << y << " winding " << wind;
    EXPECT_EQ(d.covered, 16u);
  }
}

TEST(TopLeft, LeftEdgeInRightEdgeOut) {
  // a tall triangle whose vertical left edge runs through the centres of column 3
  const std::vector<screen_vertex> left_vertical = {sv(centre(3), 0), sv(centre(3) + 80, 160), sv(centre(3), 160)};
  const drawn d = draw(left_vertical, 12, 12);
  for (int y = 0; y < 10; ++y) EXPECT_NE(d.img.at(3, y, 1), 0) << "row " << y;
  // vertical right edge through the centres of column 7: column 7 out
  const std::vector<screen_vertex> right_vertical = {sv(centre(7), 0), sv(centre(7), 160), sv(centre(7) - 80, 160)};
  const drawn e = draw(right_vertical, 12, 12);
  for (int y = 0; y < 10; ++y) {
    EXPECT_EQ(e.img.at(7, y, 1), 0) << "row " << y;
    // the left edge runs from x = 7.5 at y = 0 to 2.5 at y = 10: it passes 6.5 at y = 2
    EXPECT_EQ(e.img.at(6, y, 1) != 0, y >= 2) << "row " << y;
  }
  // sloped edges through centres: (2,2)-(6,6) diagonal
  expect_coverage({sv(centre(2), centre(2)), sv(centre(8), centre(2)), sv(centre(8), centre(8))}, 12, 12, "upper right");
  expect_coverage({sv(centre(2), centre(2)), sv(centre(8), centre(8)), sv(centre(2), centre(8))}, 12, 12, "lower left");
}

TEST(TopLeft, TopEdgeInBottomEdgeOut) {
  // horizontal edges through the centres of rows 2 (top) and 7 (bottom)
  const std::vector<screen_vertex> v = {sv(centre(1), centre(2)), sv(centre(9), centre(2)), sv(centre(9), centre(7)),
                                        sv(centre(1), centre(7))};
  const drawn d = draw(v, 12, 12);
  for (int x = 1; x < 9; ++x) {
    EXPECT_NE(d.img.at(x, 2, 1), 0) << x;
    EXPECT_EQ(d.img.at(x, 7, 1), 0) << x;
    EXPECT_NE(d.img.at(x, 6, 1), 0) << x;
  }
  // triangles with a flat top and a flat bottom through centres
  expect_coverage({sv(centre(1), centre(2)), sv(centre(9), centre(2)), sv(centre(5), centre(9))}, 12, 12, "flat top");
  expect_coverage({sv(centre(5), centre(1)), sv(centre(9), centre(8)), sv(centre(1), centre(8))}, 12, 12, "flat bottom");
}

TEST(TopLeft, VerticesOnSamplePoints) {
  // every vertex exactly on a sample point, and edges crossing many centres
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b) {
      const std::vector<screen_vertex> v = {sv(centre(a), centre(0)), sv(centre(11), centre(b)), sv(centre(7 - a), centre(11))};
      expect_coverage(v, 12, 12, "on sample points");
      std::vector<screen_vertex> r(v.rbegin(), v.rend());
      expect_coverage(r, 12, 12, "on sample points, reversed");
    }
}

TEST(TopLeft, TwoTrianglesSharingADiagonalThroughCentres) {
  const int w = 12, h = 12;
  const screen_vertex a = sv(centre(1), centre(1)), b = sv(centre(10), centre(1)), c = sv(centre(10), centre(10)),
                      d = sv(centre(1), centre(10));
  const auto m1 = expect_coverage({a, b, c}, w, h, "upper");
  const auto m2 = expect_coverage({a, c, d}, w, h, "lower");
  const auto whole = reference_mask({a, b, c, d}, w, h);
  for (std::size_t i = 0; i < m1.size(); ++i) {
    EXPECT_LE(m1[i] + m2[i], 1) << "pixel " << i % w << "," << i / w << " drawn twice";
    EXPECT_EQ(m1[i] + m2[i], whole[i]) << "pixel " << i % w << "," << i / w;
  }
}

// ---- exactly-once coverage on meshes of shared edges ---------------------------

// Draws each polygon alone, checks each against the rule, and counts writes.
std::vector<int> write_counts(const std::vector<std::vector<screen_vertex>>& polys, int w, int h, const char* what) {
  std::vector<int> count(static_cast<std::size_t>(w * h), 0);
  for (const auto& p : polys) {
    const auto m = expect_coverage(p, w, h, what);
    for (std::size_t i = 0; i < m.size(); ++i) count[i] += m[i];
  }
  return count;
}

TEST(ExactlyOnce, RandomFansWithSubPixelVertices) {
  const int w = 64, h = 48;
  for (unsigned seed = 1; seed <= 150; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> cx(20 * S, 44 * S), cy(14 * S, 34 * S);
    const screen_vertex ctr = sv(cx(rng), cy(rng));
    const int n = 3 + static_cast<int>(rng() % 14);
    const bool convex = seed % 2 == 0;  // odd seeds: star-shaped with random radii, reaching off the canvas
    std::vector<screen_vertex> ring;
    for (int k = 0; k < n; ++k) {
      const double ang = 2 * M_PI * (k + 0.3 * static_cast<double>(rng() % 100u) / 100.0) / n;
      const double rad = convex ? 18.0 * S : static_cast<double>((5 + rng() % 40u) * S);
      ring.push_back(sv(ctr.x + static_cast<std::int32_t>(std::lround(rad * std::cos(ang))),
                        ctr.y + static_cast<std::int32_t>(std::lround(rad * std::sin(ang)))));
    }
    std::vector<std::vector<screen_vertex>> tris;
    for (int k = 0; k < n; ++k) {
      std::vector<screen_vertex> t = {ctr, ring[static_cast<std::size_t>(k)], ring[static_cast<std::size_t>((k + 1) % n)]};
      if (rng() % 2) std::reverse(t.begin(), t.end());  // windings mixed
      tris.push_back(t);
    }
    const std::vector<int> count = write_counts(tris, w, h, "fan");
    for (std::size_t i = 0; i < count.size(); ++i) ASSERT_LE(count[i], 1) << "seed " << seed << " pixel " << i % w << "," << i / w;
    if (convex) {
      // the fan's union is the outer polygon, drawn by the same rule
      const auto outer = reference_mask(ring, w, h);
      for (std::size_t i = 0; i < count.size(); ++i)
        ASSERT_EQ(count[i], outer[i]) << "seed " << seed << " pixel " << i % w << "," << i / w;
    }
  }
}

TEST(ExactlyOnce, FanAroundACentreOnASamplePoint) {
  // the shared centre and every ring vertex on sample points: edges through centres
  const int w = 40, h = 40;
  const screen_vertex ctr = sv(centre(20), centre(20));
  const int ring_px[][2] = {{30, 20}, {28, 28}, {20, 32}, {12, 29}, {8, 20}, {12, 12}, {20, 6}, {27, 11}};
  std::vector<screen_vertex> ring;
  for (const auto& p : ring_px) ring.push_back(sv(centre(p[0]), centre(p[1])));
  std::vector<std::vector<screen_vertex>> tris;
  for (std::size_t k = 0; k < ring.size(); ++k) tris.push_back({ctr, ring[k], ring[(k + 1) % ring.size()]});
  const std::vector<int> count = write_counts(tris, w, h, "fan on sample points");
  const auto outer = reference_mask(ring, w, h);
  for (std::size_t i = 0; i < count.size(); ++i) EXPECT_EQ(count[i], outer[i]) << "pixel " << i % w << "," << i / w;
}

struct grid {
  int nx, ny;
  std::vector<screen_vertex> v;  // (nx + 1) * (ny + 1)
  const screen_vertex& at(int i, int j) const { return v[static_cast<std::size_t>(j * (nx + 1) + i)]; }
};

grid make_grid(int nx, int ny, std::int32_t x0, std::int32_t y0, std::int32_t step, int jitter, unsigned seed) {
  grid g{nx, ny, {}};
  std::mt19937 rng(seed);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const bool boundary = i == 0 || j == 0 || i == nx || j == ny;
      const int jx = boundary || jitter == 0 ? 0 : static_cast<int>(rng() % (2 * jitter + 1)) - jitter;
      const int jy = boundary || jitter == 0 ? 0 : static_cast<int>(rng() % (2 * jitter + 1)) - jitter;
      g.v.push_back(sv(x0 + i * step + jx, y0 + j * step + jy));
    }
  return g;
}

void check_grid(const grid& g, int w, int h, bool triangles, const char* what, unsigned seed) {
  std::vector<std::vector<screen_vertex>> polys;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const screen_vertex &a = g.at(i, j), &b = g.at(i + 1, j), &c = g.at(i + 1, j + 1), &d = g.at(i, j + 1);
      if (!triangles) polys.push_back({a, b, c, d});
      else if ((i + j) % 2) { polys.push_back({a, b, c}); polys.push_back({a, c, d}); }
      else { polys.push_back({a, b, d}); polys.push_back({b, c, d}); }
    }
  const std::vector<int> count = write_counts(polys, w, h, what);
  const auto outer = reference_mask({g.at(0, 0), g.at(g.nx, 0), g.at(g.nx, g.ny), g.at(0, g.ny)}, w, h);
  for (std::size_t i = 0; i < count.size(); ++i)
    ASSERT_EQ(count[i], outer[i]) << what << " seed " << seed << ": pixel " << i % w << "," << i / w << " written " << count[i]
                                  << " times";
}

TEST(ExactlyOnce, GridsOfQuadsAndTriangles) {
  const int w = 64, h = 64;
  // on sample points: every edge runs through pixel centres
  check_grid(make_grid(6, 6, centre(2), centre(2), 9 * S, 0, 0), w, h, false, "quads on sample points", 0);
  check_grid(make_grid(6, 6, centre(2), centre(2), 9 * S, 0, 0), w, h, true, "triangles on sample points", 0);
  for (unsigned seed = 1; seed <= 25; ++seed) {
    // sub-pixel offsets of the whole grid and of the interior vertices
    const std::int32_t ox = static_cast<std::int32_t>(seed * 7 % 16), oy = static_cast<std::int32_t>(seed * 5 % 16);
    const grid g = make_grid(7, 6, 3 * S + ox, 2 * S + oy, 8 * S + static_cast<std::int32_t>(seed % 5), 3 * S, seed);
    check_grid(g, w, h, false, "jittered quads", seed);
    check_grid(g, w, h, true, "jittered triangles", seed);
  }
}

// ---- windings and degenerate input ------------------------------------------------

TEST(Degenerate, WindingsGiveTheSameCoverageAndValues) {
  std::mt19937 rng(77);
  std::uniform_int_distribution<int> px(-10 * S, 50 * S);
  for (int i = 0; i < 300; ++i) {
    std::vector<screen_vertex> v;
    for (int k = 0; k < 3; ++k) v.push_back(sv(px(rng), px(rng), static_cast<int>(rng() % 256), 255, static_cast<int>(rng() % 256)));
    std::vector<screen_vertex> r(v.rbegin(), v.rend());
    const drawn a = draw(v, 40, 40, core::shading::gouraud), b = draw(r, 40, 40, core::shading::gouraud);
    EXPECT_EQ(a.covered, b.covered);
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x) {
        ASSERT_EQ(a.img.at(x, y, 1), b.img.at(x, y, 1)) << i << ": coverage at " << x << "," << y;
        // values: each within the interpolation bound of the exact value; 1 LSB apart at most
        ASSERT_LE(std::abs(a.img.at(x, y, 0) - b.img.at(x, y, 0)), 1) << i;
      }
  }
}

TEST(Degenerate, ZeroAreaDrawsNothing) {
  EXPECT_EQ(draw({sv(16, 16), sv(160, 160), sv(320, 320)}, 30, 30).covered, 0u);         // collinear
  EXPECT_EQ(draw({sv(16, 40), sv(300, 40), sv(100, 40)}, 30, 30).covered, 0u);           // horizontal line
  EXPECT_EQ(draw({sv(40, 16), sv(40, 300), sv(40, 100), sv(40, 50)}, 30, 30).covered, 0u);  // vertical line
  EXPECT_EQ(draw({sv(50, 50), sv(50, 50), sv(50, 50)}, 30, 30).covered, 0u);             // a point
  EXPECT_EQ(draw({sv(50, 50), sv(200, 50)}, 30, 30).covered, 0u);                         // two vertices
  const drawn d = draw({sv(16, 16), sv(160, 160), sv(320, 320)}, 30, 30);
  for (auto b : d.img.rgb) ASSERT_EQ(b, 0);
}

TEST(Degenerate, RepeatedVerticesDrawTheSame) {
  const screen_vertex a = sv(21, 13, 10, 255, 200), b = sv(300, 61, 250, 255, 0), c = sv(97, 290, 128, 255, 64);
  const drawn base = draw({a, b, c}, 24, 24, core::shading::gouraud);
  ASSERT_GT(base.covered, 0u);
  for (const auto& v : std::vector<std::vector<screen_vertex>>{{a, a, b, c}, {a, b, b, c}, {a, b, c, c}, {a, b, c, a}, {a, a, b, b, c, c}}) {
    const drawn d = draw(v, 24, 24, core::shading::gouraud);
    EXPECT_EQ(d.covered, base.covered);
    EXPECT_EQ(d.img.rgb, base.img.rgb) << v.size() << " vertices";
  }
}

// ---- interpolated values -------------------------------------------------------------

// Exact planar value of channel c over a triangle at (px, py) (1/16 px).
double planar(const std::vector<screen_vertex>& v, int c, double px, double py) {
  const double x0 = v[0].x, y0 = v[0].y, x1 = v[1].x, y1 = v[1].y, x2 = v[2].x, y2 = v[2].y;
  const double d = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
  const double l1 = ((px - x0) * (y2 - y0) - (x2 - x0) * (py - y0)) / d;
  const double l2 = ((x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)) / d;
  const double i0 = v[0].rgb[c], i1 = v[1].rgb[c], i2 = v[2].rgb[c];
  return (i0 + l1 * (i1 - i0) + l2 * (i2 - i0)) / 65536.0;
}

// The classic polygon value (scene-format.md): values at the two edge
// crossings of the scan line, interpolated along their edges, then along the
// span. Convex polygons.
bool classic(const std::vector<screen_vertex>& v, int c, double px, double py, double& out) {
  double xl = 1e300, xr = -1e300, il = 0, ir = 0;
  const std::size_t n = v.size();
  for (std::size_t k = 0; k < n; ++k) {
    const screen_vertex &a = v[k], &b = v[(k + 1) % n];
    const double ya = a.y, yb = b.y;
    if (ya == yb) continue;
    const double lo = std::min(ya, yb), hi = std::max(ya, yb);
    if (py < lo || py > hi) continue;
    const double t = (py - ya) / (yb - ya);
    const double x = a.x + t * (b.x - a.x);
    const double i = a.rgb[c] + t * (b.rgb[c] - a.rgb[c]);
    if (x < xl) { xl = x; il = i; }
    if (x > xr) { xr = x; ir = i; }
  }
  if (!(xr > xl)) return false;
  out = (il + (px - xl) / (xr - xl) * (ir - il)) / 65536.0;
  return true;
}

struct value_error {
  double max_beyond_half = 0;  // max |drawn - exact| - 0.5, LSB
  std::uint64_t pixels = 0;
};

template <class Exact>
void measure_values(const std::vector<screen_vertex>& v, int w, int h, Exact exact, value_error& e, const char* what) {
  const drawn d = draw(v, w, h, core::shading::gouraud);
  const drawn cover = draw(v, w, h, core::shading::flat);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (cover.img.at(x, y, 1) == 0) {
        ASSERT_EQ(d.img.at(x, y, 1), 0) << what << ": Gouraud covers (" << x << "," << y << "), flat does not";
        continue;
      }
      for (int c : {0, 1, 2}) {
        double want = 0;
        if (!exact(v, c, centre(x), centre(y), want)) continue;
        want = std::clamp(want, 0.0, 255.0);
        const double err = std::fabs(d.img.at(x, y, c) - want) - 0.5;
        e.max_beyond_half = std::max(e.max_beyond_half, err);
        ++e.pixels;
        if (err > 0.002) {
          ADD_FAILURE() << what << ": pixel (" << x << "," << y << ") channel " << c << " drawn " << int{d.img.at(x, y, c)}
                        << ", exact " << want;
          return;
        }
      }
    }
}

TEST(Interpolation, SteepGouraudGradientsMatchThePlane) {
  // 255 LSB across 1.5 px, 3 px, across sub-pixel-placed vertices: the
  // pre-step to the first pixel centre matters by many LSB here.
  value_error e;
  auto plane = [](const std::vector<screen_vertex>& v, int c, double px, double py, double& out) {
    out = planar(v, c, px, py);
    return true;
  };
  for (int i = 0; i < 16; ++i) {
    const std::int32_t o = i;  // sub-pixel offset
    measure_values({sv(40 + o, 8 + o, 0, 255, 255), sv(64 + o, 13, 255, 255, 0), sv(45, 400 + o, 0, 255, 128)}, 32, 32, plane, e,
                   "steep x");
    measure_values({sv(8 + o, 40, 0, 255, 0), sv(400, 47 + o, 30, 255, 255), sv(11, 88 + o, 255, 255, 10)}, 32, 32, plane, e,
                   "steep y");
  }
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> px(-8 * S, 40 * S);
  for (int i = 0; i < 3000; ++i) {
    std::vector<screen_vertex> v;
    for (int k = 0; k < 3; ++k) v.push_back(sv(px(rng), px(rng), static_cast<int>(rng() % 256), 255, static_cast<int>(rng() % 256)));
    measure_values(v, 32, 32, plane, e, "random triangle");
  }
  std::printf("triangles: %llu values, max |drawn - exact| = 0.5 + %.4f LSB\n", static_cast<unsigned long long>(e.pixels),
              e.max_beyond_half);
  EXPECT_GT(e.pixels, 100000u);
  EXPECT_LE(e.max_beyond_half, 0.002);  // measured 0.0002
}

TEST(Interpolation, ConstantValuesStayConstantOnWideSpans) {
  // every vertex the same intensity: every covered pixel has it, on triangles
  // and on polygons with more vertices (spans 1 to 30 px wide)
  for (int n = 3; n <= 6; ++n)
    for (int width = 1; width <= 30; width += 3) {
      std::vector<screen_vertex> v;
      for (int k = 0; k < n; ++k) {
        const double a = 2 * M_PI * k / n;
        v.push_back(sv(static_cast<std::int32_t>(std::lround((16 + width * std::cos(a)) * S)),
                       static_cast<std::int32_t>(std::lround((16 + width * std::sin(a)) * S)), 77, 200, 255));
      }
      const drawn d = draw(v, 32, 32, core::shading::gouraud);
      const drawn f = draw(v, 32, 32, core::shading::flat);
      int bad = 0;
      for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
          if (f.img.at(x, y, 1) == 0) continue;
          if ((d.img.at(x, y, 0) != 77 || d.img.at(x, y, 1) != 200 || d.img.at(x, y, 2) != 255) && bad++ < 3)
            ADD_FAILURE() << n << " vertices, radius " << width << " px: pixel (" << x << "," << y << ") is ("
                          << int{d.img.at(x, y, 0)} << "," << int{d.img.at(x, y, 1)} << "," << int{d.img.at(x, y, 2)}
                          << "), every vertex has (77,200,255)";
        }
    }
}

TEST(Interpolation, PolygonsInterpolatedTheClassicWay) {
  value_error e;
  std::mt19937 rng(123);
  for (int i = 0; i < 1500; ++i) {
    // convex polygons of 4..9 vertices on a jittered ellipse, random intensities
    const int n = 4 + static_cast<int>(rng() % 6);
    const double cx = 16 + static_cast<double>(rng() % 16u), cy = 16 + static_cast<double>(rng() % 16u);
    const double rx = 6 + static_cast<double>(rng() % 20u), ry = 6 + static_cast<double>(rng() % 20u);
    std::vector<screen_vertex> v;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * (k + 0.4 * static_cast<double>(rng() % 100u) / 100.0) / n;
      v.push_back(sv(static_cast<std::int32_t>(std::lround((cx + rx * std::cos(a)) * S)),
                     static_cast<std::int32_t>(std::lround((cy + ry * std::sin(a)) * S)), static_cast<int>(rng() % 256), 255,
                     static_cast<int>(rng() % 256)));
    }
    if (i % 2) std::reverse(v.begin(), v.end());
    measure_values(v, 40, 40, classic, e, "polygon");
  }
  // a quad whose classic value differs from any plane (a bilinear-like patch)
  measure_values({sv(2 * S, 2 * S, 0, 255, 255), sv(30 * S, 3 * S, 255, 255, 0), sv(33 * S, 30 * S, 0, 255, 255),
                  sv(4 * S, 28 * S, 255, 255, 0)},
                 40, 40, classic, e, "twisted quad");
  std::printf("polygons: %llu values, max |drawn - exact| = 0.5 + %.4f LSB\n", static_cast<unsigned long long>(e.pixels),
              e.max_beyond_half);
  EXPECT_GT(e.pixels, 100000u);
  EXPECT_LE(e.max_beyond_half, 0.002);  // measured 0.0002
}

}  // namespace

namespace {

// span_between_wide against span_between: the same integers wherever the
// wide form takes a span (spans of 1 px to 65,536 px, any offsets and deltas
// inside its bounds, ties of every rounding), and it declines outside them.
template <int K>
void compare_span_between(std::mt19937_64& rng, std::uint64_t& taken, std::uint64_t& declined) {
  auto pick = [&](std::int64_t lo, std::int64_t hi) {
    return lo + static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
  };
  core::edge_walk l{}, r{};
  const int e = static_cast<int>(pick(30, 50));  // widths around and beyond the bounds 2^32 .. 2^48
  // a width of a power of two makes inv one too, and then the roundings of
  // deltas and offsets with few significant bits meet their ties
  const bool ties = rng() % 2 == 0;
  const std::int64_t w = std::int64_t{1} << (e - 1) | (ties ? 0 : pick(0, (std::int64_t{1} << (e - 1)) - 1));
  l.x = pick(-(std::int64_t{1} << 45), std::int64_t{1} << 45);
  if (ties) l.x = (l.x >> 24) << 24;
  r.x = l.x + (rng() % 64 == 0 ? -w : w);
  const std::int64_t x0 = (l.x >> 32) + pick(-2, 2) + (rng() % 4 == 0 ? (w >> 32) : 0);
  for (int k = 0; k < K; ++k) {
    const int bits = static_cast<int>(pick(0, 51));
    const std::int64_t m = bits == 0 ? 0 : pick(-(std::int64_t{1} << bits) + 1, (std::int64_t{1} << bits) - 1);
    l.a[k] = pick(-(std::int64_t{1} << 48), std::int64_t{1} << 48);
    // deltas with many low zero bits, so that roundings meet their ties
    r.a[k] = l.a[k] + (ties ? (m >> (bits / 2)) << (bits / 2) : m);
  }
  std::int64_t g0[core::max_attributes] = {}, f0[core::max_attributes] = {};
  std::int64_t g1[core::max_attributes] = {}, f1[core::max_attributes] = {};
  core::detail::span_between<K, true>(l, r, x0, g0, f0);
  if (!core::detail::span_between_wide<K>(l, r, x0, g1, f1)) {
    ++declined;
    return;
  }
  ++taken;
  for (int k = 0; k < K; ++k) {
    ASSERT_EQ(g1[k], g0[k]) << "gradient " << k << " w " << w << " x0 " << x0 << " lx " << l.x;
    ASSERT_EQ(f1[k], f0[k]) << "first value " << k << " w " << w << " x0 " << x0 << " lx " << l.x;
  }
}

TEST(Interpolation, WideSpanInterpolationIsTheGeneralOnesIntegers) {
  std::mt19937_64 rng(9);
  std::uint64_t taken = 0, declined = 0;
  for (int i = 0; i < 200000; ++i) {
    compare_span_between<1>(rng, taken, declined);
    compare_span_between<4>(rng, taken, declined);
    compare_span_between<7>(rng, taken, declined);
  }
#if defined(__SIZEOF_INT128__)
  EXPECT_GT(taken, 100000u);
  EXPECT_GT(declined, 10000u);
#else
  EXPECT_EQ(taken, 0u);
#endif
}

}  // namespace
