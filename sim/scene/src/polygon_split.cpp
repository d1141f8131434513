// The even-odd region of an outline in exact integer arithmetic: split the
// edges where they meet, drop the pieces covered an even number of times
// (a bridge walked both ways, edges that overlap), orient what is left with
// the region on its left, trace it into loops, join each hole to its outer
// loop by a bridge, ear-clip, and merge the ears while they stay convex.
#include "scanshade/sim/polygon_split.hpp"

#include <algorithm>
#include <map>
#include <utility>

namespace scanshade::sim {
namespace {

// Products of 2^31 coordinates and sums of them need more than 64 bits.
#if defined(__SIZEOF_INT128__)
__extension__ typedef __int128 i128;
#else
// 32-bit targets (armhf) have no __int128: the same two's-complement values
// on two 64-bit halves, with the operations this file uses. Division is bit
// by bit (only crossing points divide), truncating toward zero as `/` does.
class i128 {
 public:
  constexpr i128(std::int64_t v = 0)  // implicit, as __int128 converts
      : hi_(v < 0 ? ~std::uint64_t{0} : 0), lo_(static_cast<std::uint64_t>(v)) {}
  explicit constexpr operator std::int64_t() const { return static_cast<std::int64_t>(lo_); }

  friend constexpr i128 operator+(i128 a, i128 b) {
    const std::uint64_t lo = a.lo_ + b.lo_;
    return {a.hi_ + b.hi_ + (lo < a.lo_ ? 1u : 0u), lo};
  }
  friend constexpr i128 operator-(i128 a) { return i128(~a.hi_, ~a.lo_) + 1; }
  friend constexpr i128 operator-(i128 a, i128 b) { return a + -b; }
  i128& operator+=(i128 b) { return *this = *this + b; }
  // the low 128 bits of the product, which two's complement makes the signed product
  friend constexpr i128 operator*(i128 a, i128 b) {
    const std::uint64_t a0 = a.lo_ & 0xffffffffu, a1 = a.lo_ >> 32, b0 = b.lo_ & 0xffffffffu, b1 = b.lo_ >> 32;
    const std::uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    const std::uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
    const std::uint64_t hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32) + a.lo_ * b.hi_ + a.hi_ * b.lo_;
    return {hi, (mid << 32) | (p00 & 0xffffffffu)};
  }
  friend constexpr i128 operator/(i128 a, i128 b) {
    i128 q, r;
    divide(a, b, q, r);
    return q;
  }
  friend constexpr i128 operator%(i128 a, i128 b) {
    i128 q, r;
    divide(a, b, q, r);
    return r;
  }
  friend constexpr bool operator==(i128 a, i128 b) { return a.hi_ == b.hi_ && a.lo_ == b.lo_; }
  friend constexpr bool operator<(i128 a, i128 b) {
    const auto ah = static_cast<std::int64_t>(a.hi_), bh = static_cast<std::int64_t>(b.hi_);
    return ah < bh || (ah == bh && a.lo_ < b.lo_);
  }
  friend constexpr bool operator>(i128 a, i128 b) { return b < a; }
  friend constexpr bool operator<=(i128 a, i128 b) { return !(b < a); }
  friend constexpr bool operator>=(i128 a, i128 b) { return !(a < b); }

 private:
  constexpr i128(std::uint64_t hi, std::uint64_t lo) : hi_(hi), lo_(lo) {}
  constexpr bool negative() const { return static_cast<std::int64_t>(hi_) < 0; }
  // q = a / b truncated, r = a - q b (the sign of a), as for __int128
  static constexpr void divide(i128 a, i128 b, i128& q, i128& r) {
    const bool qneg = a.negative() != b.negative(), rneg = a.negative();
    const i128 n = a.negative() ? -a : a, d = b.negative() ? -b : b;
    i128 uq(0, 0), ur(0, 0);
    for (int bit = 127; bit >= 0; --bit) {
      const std::uint64_t in = (bit >= 64 ? n.hi_ >> (bit - 64) : n.lo_ >> bit) & 1u;
      ur = i128((ur.hi_ << 1) | (ur.lo_ >> 63), (ur.lo_ << 1) | in);
      if (!unsigned_less(ur, d)) {
        ur = ur - d;
        if (bit >= 64) uq.hi_ |= std::uint64_t{1} << (bit - 64);
        else uq.lo_ |= std::uint64_t{1} << bit;
      }
    }
    q = qneg ? -uq : uq;
    r = rneg ? -ur : ur;
  }
  static constexpr bool unsigned_less(i128 a, i128 b) { return a.hi_ < b.hi_ || (a.hi_ == b.hi_ && a.lo_ < b.lo_); }
  std::uint64_t hi_, lo_;
};
#endif

i128 cross(grid_point o, grid_point a, grid_point b) {
  return static_cast<i128>(a.x - o.x) * (b.y - o.y) - static_cast<i128>(a.y - o.y) * (b.x - o.x);
}
i128 cross_dir(grid_point a, grid_point b) { return static_cast<i128>(a.x) * b.y - static_cast<i128>(a.y) * b.x; }
i128 dot_dir(grid_point a, grid_point b) { return static_cast<i128>(a.x) * b.x + static_cast<i128>(a.y) * b.y; }
grid_point sub(grid_point a, grid_point b) { return {a.x - b.x, a.y - b.y}; }
int sign(i128 v) { return (v > 0) - (v < 0); }

bool on_segment(grid_point a, grid_point b, grid_point p) {
  return cross(a, b, p) == 0 && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}
// The interiors cross in one point that is no endpoint.
bool proper_cross(grid_point a, grid_point b, grid_point c, grid_point d) {
  return sign(cross(a, b, c)) * sign(cross(a, b, d)) < 0 && sign(cross(c, d, a)) * sign(cross(c, d, b)) < 0;
}
bool segments_meet(grid_point a, grid_point b, grid_point c, grid_point d) {
  return proper_cross(a, b, c, d) || on_segment(a, b, c) || on_segment(a, b, d) || on_segment(c, d, a) ||
         on_segment(c, d, b);
}

// n / d rounded to nearest, halves up.
std::int64_t div_round_nearest(i128 n, i128 d) {
  if (d < 0) { n = -n; d = -d; }
  const i128 t = 2 * n + d, q = t / (2 * d);
  return static_cast<std::int64_t>(t % (2 * d) < 0 ? q - 1 : q);
}

// The crossing of lines ab and cd, rounded to the grid.
grid_point crossing_rounded(grid_point a, grid_point b, grid_point c, grid_point d) {
  const grid_point r = sub(b, a), s = sub(d, c);
  const i128 den = cross_dir(r, s), num = cross_dir(sub(c, a), s);
  return {a.x + div_round_nearest(num * r.x, den), a.y + div_round_nearest(num * r.y, den)};
}

// Parity of the crossings of the ray from (px, py) to +x, the half-open rule
// in y and strictly right of the point (see inside_even_odd).
bool ray_crosses(grid_point a, grid_point b, std::int64_t px, std::int64_t py) {
  if ((a.y <= py) == (b.y <= py)) return false;
  const i128 f = static_cast<i128>(a.x - px) * (b.y - a.y) + static_cast<i128>(py - a.y) * (b.x - a.x);
  return sign(f) * sign(static_cast<i128>(b.y - a.y)) > 0;
}

// Strictly inside the wedge of a loop corner v (region on the left of
// prev -> v and v -> next), direction d.
bool in_wedge(grid_point prev, grid_point v, grid_point next, grid_point d) {
  const grid_point a = sub(next, v), b = sub(prev, v);
  const i128 ab = cross_dir(a, b);
  if (ab > 0) return cross_dir(a, d) > 0 && cross_dir(d, b) > 0;
  if (ab < 0) return !(cross_dir(b, d) >= 0 && cross_dir(d, a) >= 0);
  if (dot_dir(a, b) < 0) return cross_dir(a, d) > 0;             // straight corner
  return !(cross_dir(a, d) == 0 && dot_dir(a, d) > 0);            // a spike: all but its own direction
}

constexpr const char* no_cut = "the even-odd split found no way to cut its region (please report it)";

struct arrangement {
  std::vector<grid_point>& pts;
  std::map<std::pair<std::int64_t, std::int64_t>, std::uint32_t> index;
  std::uint32_t add(grid_point p) {
    auto [it, fresh] = index.try_emplace({p.x, p.y}, static_cast<std::uint32_t>(pts.size()));
    if (fresh) pts.push_back(p);
    return it->second;
  }
};

struct segment {
  std::uint32_t a, b, edge;
};

// True when the segment a-b meets nothing of `loops` but at its own ends.
bool clear_of(const std::vector<grid_point>& P, std::uint32_t a, std::uint32_t b,
              const std::vector<const std::vector<std::uint32_t>*>& loops) {
  const grid_point A = P[a], B = P[b];
  for (const auto* loop : loops) {
    const std::size_t n = loop->size();
    for (std::size_t i = 0; i < n; ++i) {
      const grid_point C = P[(*loop)[i]], D = P[(*loop)[(i + 1) % n]];
      if (proper_cross(A, B, C, D)) return false;
      if (!(C == A) && !(C == B) && on_segment(A, B, C)) return false;
    }
  }
  return true;
}

bool convex_loop(const std::vector<grid_point>& P, const std::vector<std::uint32_t>& loop) {
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) {
    const grid_point a = P[loop[(i + n - 1) % n]], b = P[loop[i]], c = P[loop[(i + 1) % n]];
    const i128 c2 = cross(a, b, c);
    if (c2 < 0 || (c2 == 0 && dot_dir(sub(b, a), sub(c, b)) <= 0)) return false;
  }
  return true;
}

i128 twice_area(const std::vector<grid_point>& P, const std::vector<std::uint32_t>& loop) {
  i128 s = 0;
  for (std::size_t i = 0, n = loop.size(); i < n; ++i) s += cross_dir(P[loop[i]], P[loop[(i + 1) % n]]);
  return s;
}

}  // namespace

bool inside_even_odd(const std::vector<grid_point>& outline, std::int64_t px, std::int64_t py) {
  bool in = false;
  for (std::size_t i = 0, n = outline.size(); i < n; ++i) in ^= ray_crosses(outline[i], outline[(i + 1) % n], px, py);
  return in;
}

bool is_simple_outline(const std::vector<grid_point>& outline) {
  std::vector<grid_point> v;
  for (const grid_point& p : outline)
    if (v.empty() || !(p == v.back())) v.push_back(p);
  while (v.size() > 1 && v.front() == v.back()) v.pop_back();
  const std::size_t m = v.size();
  if (m < 3) return true;
  for (std::size_t i = 0; i < m; ++i) {
    const grid_point a = v[i], b = v[(i + 1) % m], c = v[(i + 2) % m];
    if (cross(a, b, c) == 0 && dot_dir(sub(b, a), sub(c, b)) < 0) return false;  // folds back over itself
    for (std::size_t j = i + 2; j < m; ++j) {
      if (i == 0 && j == m - 1) continue;  // adjacent round the end
      if (segments_meet(a, b, v[j], v[(j + 1) % m])) return false;
    }
  }
  return true;
}

even_odd_parts partition_even_odd(const std::vector<grid_point>& outline, std::size_t max_corners) {
  even_odd_parts out;
  std::vector<grid_point>& P = out.points;
  arrangement arr{P, {}};
  const std::size_t n = outline.size();
  for (const grid_point& p : outline) out.corner_point.push_back(arr.add(p));
  out.first_added = P.size();

  // 1. Split every edge where another one crosses it or ends on it. A
  // crossing off the grid is rounded to it, which bends both edges a little,
  // so repeat until nothing is split (in practice one or two rounds).
  std::vector<segment> segs;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t a = out.corner_point[i], b = out.corner_point[(i + 1) % n];
    if (a != b) segs.push_back({a, b, static_cast<std::uint32_t>(i)});
  }
  bool settled = false;
  for (int round = 0; round < 32 && !settled; ++round) {
    std::vector<std::vector<std::uint32_t>> at(segs.size());
    for (std::size_t s = 0; s < segs.size(); ++s) {
      for (std::size_t t = s + 1; t < segs.size(); ++t) {
        const grid_point A = P[segs[s].a], B = P[segs[s].b], C = P[segs[t].a], D = P[segs[t].b];
        if (std::max(A.x, B.x) < std::min(C.x, D.x) || std::max(C.x, D.x) < std::min(A.x, B.x) ||
            std::max(A.y, B.y) < std::min(C.y, D.y) || std::max(C.y, D.y) < std::min(A.y, B.y))
          continue;
        if (proper_cross(A, B, C, D)) {
          const grid_point q = crossing_rounded(A, B, C, D);
          const std::size_t before = P.size();
          const std::uint32_t qi = arr.add(q);
          if (P.size() > before) out.crossings.push_back({segs[s].edge, segs[t].edge});
          if (qi != segs[s].a && qi != segs[s].b) at[s].push_back(qi);
          if (qi != segs[t].a && qi != segs[t].b) at[t].push_back(qi);
          continue;
        }
        for (std::uint32_t e : {segs[t].a, segs[t].b})
          if (e != segs[s].a && e != segs[s].b && on_segment(A, B, P[e])) at[s].push_back(e);
        for (std::uint32_t e : {segs[s].a, segs[s].b})
          if (e != segs[t].a && e != segs[t].b && on_segment(C, D, P[e])) at[t].push_back(e);
      }
    }
    settled = true;
    std::vector<segment> next;
    for (std::size_t s = 0; s < segs.size(); ++s) {
      if (at[s].empty()) { next.push_back(segs[s]); continue; }
      settled = false;
      const grid_point A = P[segs[s].a], dir = sub(P[segs[s].b], A);
      auto& cut = at[s];
      std::sort(cut.begin(), cut.end(), [&](std::uint32_t u, std::uint32_t v) {
        return dot_dir(sub(P[u], A), dir) < dot_dir(sub(P[v], A), dir);
      });
      cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
      std::uint32_t from = segs[s].a;
      for (std::uint32_t c : cut) { next.push_back({from, c, segs[s].edge}); from = c; }
      next.push_back({from, segs[s].b, segs[s].edge});
    }
    segs = std::move(next);
    if (segs.size() > max_edge_pieces) {
      out.ok = false;
      out.problem = "its edges cross each other into more than 8192 pieces; the even-odd split takes at most that many";
      return out;
    }
  }
  if (!settled) {
    out.ok = false;
    out.problem = "its edges cross so often near one another that the crossings did not settle on the grid";
    return out;
  }

  // 2. A piece walked an even number of times bounds nothing.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> count;
  for (const segment& s : segs) ++count[{std::min(s.a, s.b), std::max(s.a, s.b)}];
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bound;
  for (const auto& [key, c] : count)
    if (c % 2 == 1) bound.push_back(key);

  // 3. Orient each with the region on its left: the parity of the crossings
  // from its midpoint (coordinates doubled so that it is a grid point) says
  // on which side the region lies.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> directed;
  for (const auto& [u, v] : bound) {
    const grid_point U = P[u], V = P[v];
    const grid_point M{U.x + V.x, U.y + V.y};
    const bool horizontal = U.y == V.y;
    bool in = false;
    for (const auto& [s, t] : bound) {
      if (s == u && t == v) continue;
      grid_point S{2 * P[s].x, 2 * P[s].y}, T{2 * P[t].x, 2 * P[t].y}, Q = M;
      if (horizontal) { std::swap(S.x, S.y); std::swap(T.x, T.y); std::swap(Q.x, Q.y); }
      in ^= ray_crosses(S, T, Q.x, Q.y);
    }
    // region towards +x (or +y for a horizontal piece) when `in`
    const bool forward = horizontal ? (in == (U.x < V.x)) : (in == (U.y > V.y));
    directed.push_back(forward ? std::pair{u, v} : std::pair{v, u});
  }

  // 4. Loops: at each point leave by the edge that turns furthest right, so
  // that regions touching at a point come out as separate loops.
  std::vector<std::vector<std::uint32_t>> leaving(P.size());
  for (std::size_t e = 0; e < directed.size(); ++e) leaving[directed[e].first].push_back(static_cast<std::uint32_t>(e));
  std::vector<bool> used(directed.size(), false);
  std::vector<std::vector<std::uint32_t>> loops;
  for (std::size_t e0 = 0; e0 < directed.size(); ++e0) {
    if (used[e0]) continue;
    std::vector<std::uint32_t> loop;
    std::size_t e = e0;
    while (!used[e]) {
      used[e] = true;
      loop.push_back(directed[e].first);
      const std::uint32_t from = directed[e].first, at_point = directed[e].second;
      const grid_point back = sub(P[from], P[at_point]);
      auto half = [&](grid_point d) { const i128 c = cross_dir(back, d); return (c > 0 || (c == 0 && dot_dir(back, d) > 0)) ? 0 : 1; };
      std::size_t best = directed.size();
      for (std::uint32_t f : leaving[at_point]) {
        if (used[f] && f != e0) continue;
        if (best == directed.size()) { best = f; continue; }
        const grid_point d1 = sub(P[directed[f].second], P[at_point]), d0 = sub(P[directed[best].second], P[at_point]);
        const int h1 = half(d1), h0 = half(d0);
        if (h1 > h0 || (h1 == h0 && cross_dir(d0, d1) > 0)) best = f;  // larger turn counter-clockwise from `back`
      }
      if (best == directed.size()) {
        out.ok = false;
        out.problem = no_cut;
        return out;
      }
      e = best;
    }
    loops.push_back(std::move(loop));
  }

  // 5. Outer loops wind counter-clockwise, holes clockwise; a hole belongs to
  // the smallest outer loop around the midpoint of one of its edges.
  std::vector<std::size_t> outers, holes;
  std::vector<i128> area(loops.size());
  for (std::size_t l = 0; l < loops.size(); ++l) {
    area[l] = twice_area(P, loops[l]);
    if (area[l] > 0) outers.push_back(l);
    else if (area[l] < 0) holes.push_back(l);
  }
  std::vector<std::vector<std::size_t>> holes_of(loops.size());
  for (std::size_t h : holes) {
    const grid_point U = P[loops[h][0]], V = P[loops[h][1]];
    const grid_point M{U.x + V.x, U.y + V.y};
    std::size_t owner = loops.size();
    for (std::size_t o : outers) {
      bool in = false;
      const auto& L = loops[o];
      for (std::size_t i = 0; i < L.size(); ++i) {
        const grid_point S{2 * P[L[i]].x, 2 * P[L[i]].y}, T{2 * P[L[(i + 1) % L.size()]].x, 2 * P[L[(i + 1) % L.size()]].y};
        in ^= ray_crosses(S, T, M.x, M.y);
      }
      if (in && (owner == loops.size() || area[o] < area[owner])) owner = o;
    }
    if (owner == loops.size()) {
      out.ok = false;
      out.problem = no_cut;
      return out;
    }
    holes_of[owner].push_back(h);
  }

  for (std::size_t o : outers) {
    // 6. Bridges, leftmost hole first (then nothing of a later hole lies to
    // the left of its leftmost point): to the nearest corner of the loop so
    // far that the bridge sees from inside at both ends.
    std::vector<std::uint32_t> poly = loops[o];
    auto& hs = holes_of[o];
    auto leftmost = [&](std::size_t h) {
      std::size_t k = 0;
      for (std::size_t i = 1; i < loops[h].size(); ++i) {
        const grid_point a = P[loops[h][i]], b = P[loops[h][k]];
        if (a.x < b.x || (a.x == b.x && a.y < b.y)) k = i;
      }
      return k;
    };
    std::sort(hs.begin(), hs.end(), [&](std::size_t a, std::size_t b) {
      const grid_point pa = P[loops[a][leftmost(a)]], pb = P[loops[b][leftmost(b)]];
      return pa.x < pb.x || (pa.x == pb.x && pa.y < pb.y);
    });
    for (std::size_t hi = 0; hi < hs.size(); ++hi) {
      const auto& H = loops[hs[hi]];
      const std::size_t hn = H.size();
      std::vector<const std::vector<std::uint32_t>*> blockers{&poly};
      for (std::size_t hj = hi; hj < hs.size(); ++hj) blockers.push_back(&loops[hs[hj]]);
      // candidate pairs (hole corner, loop corner), nearest first
      struct candidate { i128 d2; std::size_t k, j; };
      std::vector<candidate> cands;
      for (std::size_t k = 0; k < hn; ++k)
        for (std::size_t j = 0; j < poly.size(); ++j) {
          const grid_point d = sub(P[poly[j]], P[H[k]]);
          if (d.x == 0 && d.y == 0) continue;
          cands.push_back({dot_dir(d, d), k, j});
        }
      std::sort(cands.begin(), cands.end(), [](const candidate& a, const candidate& b) { return a.d2 < b.d2; });
      bool joined = false;
      for (const candidate& c : cands) {
        const std::size_t pn = poly.size();
        const grid_point M = P[H[c.k]], O = P[poly[c.j]];
        if (!in_wedge(P[poly[(c.j + pn - 1) % pn]], O, P[poly[(c.j + 1) % pn]], sub(M, O))) continue;
        if (!in_wedge(P[H[(c.k + hn - 1) % hn]], M, P[H[(c.k + 1) % hn]], sub(O, M))) continue;
        if (!clear_of(P, H[c.k], poly[c.j], blockers)) continue;
        std::vector<std::uint32_t> merged(poly.begin(), poly.begin() + static_cast<std::ptrdiff_t>(c.j + 1));
        for (std::size_t i = 0; i <= hn; ++i) merged.push_back(H[(c.k + i) % hn]);
        merged.insert(merged.end(), poly.begin() + static_cast<std::ptrdiff_t>(c.j), poly.end());
        poly = std::move(merged);
        joined = true;
        break;
      }
      if (!joined) {
        out.ok = false;
        out.problem = no_cut;
        return out;
      }
    }

    // 7. Ear clipping: an ear is a strictly convex corner whose diagonal lies
    // inside at both ends and meets no edge or corner on the way.
    std::vector<std::vector<std::uint32_t>> tris;
    const std::vector<const std::vector<std::uint32_t>*> self{&poly};
    bool relaxed = false;
    while (poly.size() > 3) {
      bool cut = false;
      for (std::size_t i = 0, m = poly.size(); i < m && !cut; ++i) {
        const std::uint32_t a = poly[(i + m - 1) % m], b = poly[i], c = poly[(i + 1) % m];
        const i128 turn = cross(P[a], P[b], P[c]);
        // A repeated, straight or folded corner has no area; one that another
        // corner touches stays (dropping it would leave a T-junction).
        if (P[a] == P[b] || P[b] == P[c] || (turn == 0 && (relaxed || std::count_if(poly.begin(), poly.end(), [&](std::uint32_t q) { return P[q] == P[b]; }) == 1))) {
          poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(i));
          cut = true;
          break;
        }
        if (turn < 0 || P[a] == P[c]) continue;
        const std::uint32_t pa = poly[(i + m - 2) % m], nc = poly[(i + 2) % m];
        if (!in_wedge(P[pa], P[a], P[b], sub(P[c], P[a])) || !in_wedge(P[b], P[c], P[nc], sub(P[a], P[c]))) continue;
        if (!clear_of(P, a, c, self)) continue;
        bool empty = true;
        for (std::size_t j = 0; j < m && empty; ++j) {
          const grid_point q = P[poly[j]];
          if (q == P[a] || q == P[b] || q == P[c]) continue;
          empty = !(cross(P[a], P[b], q) > 0 && cross(P[b], P[c], q) > 0 && cross(P[c], P[a], q) > 0);
        }
        if (!empty) continue;
        tris.push_back({a, b, c});
        poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(i));
        cut = true;
      }
      if (!cut && !relaxed) { relaxed = true; continue; }
      if (!cut) {
        out.ok = false;
        out.problem = no_cut;
        return out;
      }
      relaxed = false;
    }
    if (poly.size() == 3 && cross(P[poly[0]], P[poly[1]], P[poly[2]]) > 0) tris.push_back(poly);

    // 8. Hertel-Mehlhorn: merge across a shared diagonal while convex.
    for (bool merged = true; merged;) {
      merged = false;
      std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> owner;
      for (std::size_t p = 0; p < tris.size(); ++p)
        for (std::size_t i = 0; i < tris[p].size(); ++i) owner[{tris[p][i], tris[p][(i + 1) % tris[p].size()]}] = p;
      std::vector<bool> dead(tris.size(), false);
      for (std::size_t p = 0; p < tris.size(); ++p) {
        if (dead[p]) continue;
        for (std::size_t i = 0; i < tris[p].size(); ++i) {
          const auto& Pp = tris[p];
          const std::uint32_t a = Pp[i], b = Pp[(i + 1) % Pp.size()];
          const auto it = owner.find({b, a});
          if (it == owner.end() || it->second == p || dead[it->second]) continue;
          const auto& Q = tris[it->second];
          const std::size_t j = static_cast<std::size_t>(std::find(Q.begin(), Q.end(), b) - Q.begin());
          if (j == Q.size() || Q[(j + 1) % Q.size()] != a) continue;
          std::vector<std::uint32_t> u;
          for (std::size_t k = 0; k < Pp.size(); ++k) u.push_back(Pp[(i + 1 + k) % Pp.size()]);
          for (std::size_t k = 2; k < Q.size(); ++k) u.push_back(Q[(j + k) % Q.size()]);
          if (u.size() > max_corners || !convex_loop(P, u)) continue;
          std::vector<std::uint32_t> sorted = u;
          std::sort(sorted.begin(), sorted.end());
          if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) continue;
          dead[it->second] = true;
          tris[p] = std::move(u);
          merged = true;
          break;
        }
      }
      if (merged) {
        std::vector<std::vector<std::uint32_t>> alive;
        for (std::size_t p = 0; p < tris.size(); ++p)
          if (!dead[p]) alive.push_back(std::move(tris[p]));
        tris = std::move(alive);
      }
    }
    for (auto& t : tris) out.parts.push_back(std::move(t));
  }
  return out;
}

}  // namespace scanshade::sim
