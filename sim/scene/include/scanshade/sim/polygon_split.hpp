// Outlines that are not simple polygons (a hole joined by a bridge edge,
// corners that touch, edges that overlap or cross) as the region the even-odd
// rule gives them, cut into convex parts. Integer coordinates on a grid (the
// core's 1/16 px grid for screen polygons, a fine grid in the face's plane for
// mesh faces), exact predicates throughout.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace scanshade::sim {

struct grid_point {
  std::int64_t x = 0, y = 0;  // |x|, |y| < 2^31: every product fits 128 bits
  friend bool operator==(const grid_point&, const grid_point&) = default;
};

// The even-odd rule at the sample point (px, py), with the core's tie rule: a
// point on the boundary is inside when the region lies to its right (+x), or
// below it (+y) on a horizontal edge: the top-left rule of y-down screens.
// That is the crossing number of the ray to +x counted over edges with
// (a.y <= py) != (b.y <= py) that cross strictly right of px; it equals the
// core's coverage of any set of convex parts that tile the region.
bool inside_even_odd(const std::vector<grid_point>& outline, std::int64_t px, std::int64_t py);

// True when no two edges meet except consecutive ones at their shared corner
// (repeated consecutive corners and straight corners allowed), i.e. the
// existing ear clipping cuts the outline exactly.
bool is_simple_outline(const std::vector<grid_point>& outline);

struct even_odd_parts {
  // The outline's corners first, one entry per distinct position (corner_point
  // maps each corner to it), then the crossing points added where edges cross.
  std::vector<grid_point> points;
  std::vector<std::uint32_t> corner_point;  // per outline corner
  struct crossing {
    std::uint32_t edge_a, edge_b;  // outline edges (edge i: corner i -> i + 1) that cross here
  };
  std::vector<crossing> crossings;  // per added point (points[corner count + k])
  std::size_t first_added = 0;      // index of the first added point
  // Convex parts, counter-clockwise in (x right, y up) terms (positive
  // shoelace area), indices into points, at most max_corners each.
  std::vector<std::vector<std::uint32_t>> parts;
  bool ok = true;                 // false: no parts, for the reason in `problem`
  const char* problem = nullptr;  // what went wrong, for a message
};

// The edge pieces (outline edges split where they meet) a partition takes:
// the work grows with the square of their number and more, so an outline
// whose edges cross each other thousands of times is refused.
inline constexpr std::size_t max_edge_pieces = 8192;

// Cuts the even-odd region of `outline` into convex parts that share exact
// vertices (so they tile under the top-left rule: every sample point of the
// region once, none outside). Crossing points are rounded to the grid; an
// edge is then bent through its rounded point, which moves the region by
// less than one grid step near that point only.
even_odd_parts partition_even_odd(const std::vector<grid_point>& outline, std::size_t max_corners);

}  // namespace scanshade::sim
