// One frame, stage by stage: transform -> clip -> bins by first band ->
// set-up -> spans -> shade -> pack. build_frame runs the vertex stage and
// bins each polygon under the band of its first row; render_band keeps the
// active list (the polygons crossing its band): it sets up a polygon once
// (setup.hpp) when its first band comes up, steps the stored set-ups
// (raster.hpp), and retires a polygon after its last row. Everything lives in
// caller memory; nothing allocates.
#pragma once

#include <cstdint>
#include <type_traits>

#include "scanshade/core/features.hpp"
#include "scanshade/core/frame.hpp"
#include "scanshade/core/illumination.hpp"
#include "scanshade/core/pixel.hpp"
#include "scanshade/core/raster.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/core/setup.hpp"
#include "scanshade/core/vertex.hpp"

namespace scanshade::core {

// Pool slot i of frame memory, for feature set F.
template <features F>
inline polygon_setup_of<F>& setup_slot(const frame_memory& mem, std::uint32_t i) {
  return static_cast<polygon_setup_of<F>*>(mem.setups)[i];
}

// The band of a row without a division: floor(r / b) = (r m) >> k for a row
// 0 <= r <= 2^12 (max_image_px) and b = band_lines in [1, 2^12], with
// 2^c >= b > 2^(c-1), k = 12 + c and m = ceil(2^k / b). Writing
// m = (2^k + t) / b, 0 <= t < b: r m / 2^k = r / b + r t / (b 2^k), and
// r t < 2^12 b <= 2^k keeps the added part below 1 / b, which is the least
// gap from r / b to the next integer. m <= 2^13, so r m <= 2^25: one 32-bit
// product per row, one 32-bit division per frame (band_reciprocal).
static_assert(max_image_px <= (1 << 12), "band_of_row's rows fit 12 bits");
constexpr void band_reciprocal(std::uint32_t band_lines, std::uint32_t& m, std::uint32_t& shift) {
  std::uint32_t c = 0;
  while ((1u << c) < band_lines) ++c;
  shift = 12 + c;
  m = ((1u << shift) - 1) / band_lines + 1;
}
constexpr std::uint32_t band_of_row(std::uint32_t row, std::uint32_t m, std::uint32_t shift) { return (row * m) >> shift; }

namespace detail {

// rows clamped to [-1, height]: the same bands, in 16 bits
constexpr std::int16_t clamp_row(std::int32_t row, std::int32_t height) {
  return static_cast<std::int16_t>(row < -1 ? -1 : row > height ? height : row);
}

// The bands that rows [row_min, row_max] (clamped, clamp_row) touch, [b0, b1]
// (b1 < b0: none), clamped to the frame's (rows and bands below max_image_px:
// 32 bits).
constexpr void bands_of_rows(std::int32_t row_min, std::int32_t row_max, const frame_geometry& geo, std::int32_t height,
                             std::int32_t& b0, std::int32_t& b1) {
  auto band_of = [&geo](std::int32_t row) {
    return static_cast<std::int32_t>(band_of_row(static_cast<std::uint32_t>(row), geo.band_m, geo.band_shift));
  };
  const std::int32_t lo = row_min < 0 ? 0 : row_min;
  const std::int32_t hi = row_max >= height ? height - 1 : row_max;
  b0 = band_of(lo);
  b1 = hi < lo ? b0 - 1 : band_of(hi);
  if (b1 >= static_cast<std::int32_t>(geo.band_count)) b1 = static_cast<std::int32_t>(geo.band_count) - 1;
}

// The rows a polygon's corners may cover, clamped to [-1, height]
// (clamp_row): its record's (ref.own), or those of its mesh corners, the
// object's transformed vertices.
template <features F, class Ref>
SCANSHADE_HOT inline void corner_rows(const scene& sc, const frame_memory& mem, const Ref& ref, std::int32_t& row_min,
                                      std::int32_t& row_max) {
  std::int32_t lo, hi;
  if (ref.flags & polygon_ref::own) {
    const polygon_record& r = mem.polygons[ref.index];
    lo = r.row_min;
    hi = r.row_max;
  } else {
    const mesh& me = sc.meshes[sc.objects[ref.object].mesh];
    const mesh_face& face = me.faces[ref.index];
    struct indexed {
      const transformed_vertex_of<F>* tv;
      const std::uint32_t* index;
      const transformed_vertex_of<F>& operator[](std::uint32_t j) const { return tv[index[j]]; }
    };
    // (a set of triangles only: three corners, the loop unrolled)
    const std::uint32_t n = F.polygon_vertices == 3 ? 3u : face.count < max_polygon_vertices ? face.count : max_polygon_vertices;
    polygon_rows(indexed{vertices_of<F>(mem) + mem.objects[ref.object].first_vertex, me.indices + face.first_index}, n, lo,
                 hi);
  }
  row_min = clamp_row(lo, sc.out.height);
  row_max = clamp_row(hi, sc.out.height);
}

constexpr vec3_q30 negate(const vec3_q30& v) { return {-v.x, -v.y, -v.z}; }

template <features F>
struct emitter {
  const scene* sc;
  frame_memory* mem;
  frame_geometry* geo;
  frame_stats* stats;
  std::int32_t height;
  std::uint32_t vertex_count = 0;  // transformed vertices of the objects emitted so far
  // refs this set can keep: none in memory without refs of its width (refs_of)
  std::uint32_t ref_capacity = refs_of<F>(*mem) != nullptr ? mem->ref_capacity : 0;

  // room for a polygon with n corners of its own and its record
  screen_vertex* reserve(std::uint32_t n) {
    if (geo->screen_vertex_count + n > mem->screen_vertex_capacity || geo->record_count >= mem->polygon_capacity ||
        geo->polygon_count >= ref_capacity)
      return nullptr;
    return mem->screen_vertices + geo->screen_vertex_count;
  }
  // room for a polygon whose corners are transformed vertices (no copy, no record)
  bool ref_room() const { return geo->polygon_count < ref_capacity; }
  // The record the next commit keeps, filled in place (valid once reserve
  // has succeeded): a record built elsewhere and copied in costs more than
  // the rest of a small polygon's emission.
  polygon_record& slot() { return mem->polygons[geo->record_count]; }
  // index: a face of object `object`'s mesh, or (own) a record; rows: its
  // rows (polygon_rows), or null: derived from its corners (corner_rows, the
  // one derivation a narrow set's code keeps)
  SCANSHADE_HOT void add_ref(std::uint32_t index, std::uint32_t object, std::uint8_t flags, const std::int32_t* rows) {
    auto& r = refs_of<F>(*mem)[geo->polygon_count++];
    using ref = std::remove_reference_t<decltype(r)>;
    r.index = static_cast<decltype(ref::index)>(index);  // (narrow: fewer than 65,535 polygons, 256 objects)
    r.object = static_cast<decltype(ref::object)>(object);
    r.flags = flags;
    std::int32_t lo, hi;
    if (rows != nullptr) {
      lo = clamp_row(rows[0], height);
      hi = clamp_row(rows[1], height);
    } else {
      corner_rows<F>(*sc, *mem, r, lo, hi);
    }
    if constexpr (F.wide_indices) {
      r.unused = 0;
      r.row_min = static_cast<std::int16_t>(lo);
      r.row_max = static_cast<std::int16_t>(hi);
    }  // (a narrow ref keeps no rows: ref_rows derives them again)
    // counted under the band of its first row (the bins' counting sort, build_frame)
    std::int32_t b0, b1;
    bands_of_rows(lo, hi, *geo, height, b0, b1);
    if (b0 <= b1) ++mem->bin_starts[b0 + 1];
    if (flags & polygon_ref::back_face) ++geo->back_faces;
    ++stats->polygons_emitted;
  }
  // n corners of its own, the ones reserve returned, and the record slot() filled
  SCANSHADE_HOT void commit(std::uint32_t n) {
    polygon_record& r = slot();
    r.first_vertex = geo->screen_vertex_count;
    r.count = n;
    r.corners = nullptr;
    polygon_rows(mem->screen_vertices + r.first_vertex, n, r.row_min, r.row_max);
    r.drawn = false;
    const std::int32_t rows[2] = {r.row_min, r.row_max};
    add_ref(geo->record_count, 0, static_cast<std::uint8_t>(polygon_ref::own | (r.back_face ? polygon_ref::back_face : 0)),
            rows);
    ++geo->record_count;
    geo->screen_vertex_count += n;
  }
  // face fi of object oi, whose n corners are the object's transformed
  // vertices tv[index[k]] (a wide set takes its rows from them here; a narrow
  // one's code derives them in one place, corner_rows)
  template <class TV>
  SCANSHADE_HOT void commit_shared(std::uint32_t n, const TV* tv, const std::uint32_t* index, std::uint32_t oi,
                                   std::uint32_t fi, bool back) {
    const std::uint8_t flags = back ? polygon_ref::back_face : 0;
    if constexpr (F.wide_indices) {
      struct indexed {
        const TV* tv;
        const std::uint32_t* index;
        const TV& operator[](std::uint32_t k) const { return tv[index[k]]; }
      };
      std::int32_t rows[2];
      polygon_rows(indexed{tv, index}, n, rows[0], rows[1]);
      add_ref(fi, oi, flags, rows);
    } else {
      (void)n, (void)tv, (void)index;
      add_ref(fi, oi, flags, nullptr);
    }
  }
};

// A flat face's intensity: its normal (flipped for a back face) lit at its centroid.
template <features F>
inline rgb_q16 face_flat(const scene& sc, const object& ob, const object_pose& pose, const mesh_face& face, bool back) {
  const bool uniform = !F.non_uniform_scale || pose.uniform;
  vec3_q30 fn = mat_apply(pose.normal, face.normal);
  if (!uniform) fn = renormalise(fn);
  if (back) fn = negate(fn);
  std::int64_t centroid[3] = {0, 0, 0};  // (read only by point lights and a local viewer: illuminate)
  if constexpr (F.point || F.local_viewer) transform_position(pose, face.centroid, centroid);
  return illuminate<F>(sc, sc.lights, sc.light_count, sc.materials[ob.material], fn, centroid);
}

}  // namespace detail

// The rows emitted polygon k may cover, clamped to [-1, height] (clamp_row),
// the rows the emitter counted it under: a wide ref's own; a narrow ref's
// (which keeps none) derived again from its corners (corner_rows).
template <features F>
SCANSHADE_HOT inline void ref_rows(const scene& sc, const frame_memory& mem, std::uint32_t k, std::int32_t& row_min,
                                   std::int32_t& row_max) {
  const polygon_ref_of<F>& ref = refs_of<F>(mem)[k];
  if constexpr (F.wide_indices) {
    row_min = ref.row_min;
    row_max = ref.row_max;
  } else {
    detail::corner_rows<F>(sc, mem, ref, row_min, row_max);
  }
}

// The record of emitted polygon `ref`: its own, or one derived from its
// object's mesh and frame (corners named by the mesh's indices, a flat
// face's intensity lit now, the same integers the vertex stage would have
// stored). Without `rows` (the raster stage, whose set-ups and kernels read
// none) a mesh face's rows are not derived, and left empty (0, -1).
// record_into writes it in place, every member (the raster stage's records:
// a record built and then copied costs a 48-byte copy a polygon).
template <features F>
inline void record_into(polygon_record& r, const scene& sc, const frame_memory& mem, std::uint32_t k, bool rows = true) {
  const polygon_ref_of<F>& ref = refs_of<F>(mem)[k];
  if (ref.flags & polygon_ref::own) {
    r = mem.polygons[ref.index];
    r.drawn = (ref.flags & polygon_ref::drawn) != 0;
    return;
  }
  const object& ob = sc.objects[ref.object];
  const mesh& me = sc.meshes[ob.mesh];
  const mesh_face& face = me.faces[ref.index];
  const object_frame& of = mem.objects[ref.object];
  r.first_vertex = of.first_vertex;
  r.count = face.count < max_polygon_vertices ? face.count : max_polygon_vertices;
  r.corners = me.indices + face.first_index;
  r.material = ob.material;
  if (rows) {
    ref_rows<F>(sc, mem, k, r.row_min, r.row_max);
  } else {
    r.row_min = 0;
    r.row_max = -1;
  }
  r.object = ref.object;
  r.face = face.source_face;
  r.mode = ob.mode;
  r.lit = true;
  r.back_face = (ref.flags & polygon_ref::back_face) != 0;
  r.drawn = (ref.flags & polygon_ref::drawn) != 0;
  r.flat.c[0] = r.flat.c[1] = r.flat.c[2] = 0;  // (three stores, not a memset call)
  if constexpr (F.flat) {
    if (ob.mode == shading::flat) r.flat = detail::face_flat<F>(sc, ob, of.pose, face, r.back_face);
  }
}
template <features F>
inline polygon_record record_of(const scene& sc, const frame_memory& mem, std::uint32_t k, bool rows = true) {
  polygon_record r;
  record_into<F>(r, sc, mem, k, rows);
  return r;
}

namespace detail {

template <features F>
inline void emit_object(const scene& sc, std::uint32_t oi, std::uint64_t frame, frame_memory& mem, emitter<F>& em) {
  const object& ob = sc.objects[oi];
  const mesh& me = sc.meshes[ob.mesh];
  const material& mat = sc.materials[ob.material];
  const object_pose pose = pose_at_frame(sc, ob, frame);
  const shading mode = ob.mode;
  // an object that needs code this build does not have is not drawn (the scene loader never asks)
  if (!draws(F, mode, true) || (ob.two_sided && !F.two_sided) || (!ob.uniform_scale && !F.non_uniform_scale)) {
    em.stats->polygons += me.face_count;
    em.stats->dropped += me.face_count;
    return;
  }
  // the object's vertices follow the previous objects' (a face's record may
  // name them as its corners until the frame is drawn)
  if (oi >= mem.object_capacity) {
    em.stats->polygons += me.face_count;
    em.stats->dropped += me.face_count;
    return;
  }
  const std::uint32_t base = em.vertex_count;
  const std::uint32_t room = mem.vertex_capacity - base;
  const std::uint32_t nv = me.vertex_count <= room ? me.vertex_count : room;
  mem.objects[oi] = {pose, base, nv};
  using vertex = transformed_vertex_of<F>;
  constexpr bool compact = compact_vertices(F);
  vertex* const tvs = vertices_of<F>(mem) + base;
  // A negative determinant (an odd number of negative scale components)
  // mirrors the mesh: its front faces then wind clockwise as seen, so the
  // snapped winding is read the other way round. (Normals need nothing: the
  // inverse transpose keeps them pointing out of the mirrored surface.)
  const bool mirrored = ((ob.scale[0] < 0) != (ob.scale[1] < 0)) != (ob.scale[2] < 0);
  const bool two_sided = F.two_sided && ob.two_sided;
  const bool uniform = !F.non_uniform_scale || pose.uniform;
  const bool fast_gouraud = mode == shading::gouraud && !mirrored;
  auto light_at = [&](const vec3_q30& n, const std::int64_t p[3]) -> rgb_q16 {
    return illuminate<F>(sc, sc.lights, sc.light_count, mat, n, p);
  };
  // mesh vertex i's unit normal in eye space
  auto eye_normal = [&](std::uint32_t i) {
    const vec3_q30 n = mat_apply(pose.normal, me.vertices[i].normal);
    return uniform ? n : renormalise(n);
  };
  // A compact vertex is lit where a face that is drawn first names it (the
  // vertices only culled faces name, half of a closed mesh's, never are)
  // when its light reads no position (directional_only: its normal is taken
  // from the mesh again then); otherwise as it is transformed, while its eye
  // position lives. Until then its intensity is unlit (no light sum is: they
  // start from an ambient term, 0 or more, and add terms of 0 or more).
  constexpr bool lit_when_drawn = compact && F.gouraud && directional_only<F>;
  constexpr std::int32_t unlit = INT32_MIN;
  for (std::uint32_t i = 0; i < nv; ++i) {
    vertex& tv = tvs[i];
    if constexpr (compact) {
      // the eye position and normal live only here
      std::int64_t p[3];
      transform_position(pose, me.vertices[i].position, p);
      const std::uint8_t outside = outside_mask(clip_distance(sc.cam, p));
      if constexpr (F.clipping) tv.outside = outside;
      if (outside != 0) {
        if constexpr (!F.clipping) tv.x = outside_x;
        continue;
      }
      std::uint32_t z = 0;
      project_snap<F.depth_test>(sc.cam, p, tv.x, tv.y, z);
      if constexpr (F.depth_test) tv.z = z;
      if constexpr (F.gouraud) {
        if (mode == shading::gouraud) {
          if constexpr (lit_when_drawn) {
            tv.rgb[0] = unlit;
          } else {  // (a vertex inside every clip plane: a face may name it as a corner)
            const rgb_q16 l = light_at(eye_normal(i), p);
            for (int j = 0; j < 3; ++j) tv.rgb[j] = l.c[j];
          }
        }
      }
    } else {
      transform_position(pose, me.vertices[i].position, tv.p);
      if constexpr (F.gouraud || F.phong) {
        if (mode != shading::flat) {
          tv.n = eye_normal(i);
        }
      }
      tv.outside = outside_mask(clip_distance(sc.cam, tv.p));
      if (tv.outside == 0) project_snap<F.depth_test>(sc.cam, tv.p, tv.x, tv.y, tv.z);
      tv.source = i;
      tv.lit = 0;
    }
  }
  em.vertex_count += nv;
  em.stats->polygons += me.face_count;
  // vertex i's Gouraud intensities, once per frame (a compact vertex lit as
  // it was transformed has them already)
  auto light = [&](std::uint32_t i) {
    vertex& t = tvs[i];
    if constexpr (!compact) {
      if (t.lit) return;
      const rgb_q16 l = light_at(t.n, t.p);
      for (int j = 0; j < 3; ++j) t.rgb[j] = l.c[j];
      t.lit = 1;
    } else if constexpr (lit_when_drawn) {
      if (t.rgb[0] != unlit) return;
      const rgb_q16 l = light_at(eye_normal(i), nullptr);  // (directional_only: no position read)
      for (int j = 0; j < 3; ++j) t.rgb[j] = l.c[j];
    } else {
      (void)t;
    }
  };
  // the record of a face with corners of its own
  auto face_record = [&](polygon_record& rec, const mesh_face& face) {
    rec = polygon_record{};
    rec.mode = mode;
    rec.lit = true;
    rec.material = ob.material;
    rec.object = oi;
    rec.face = face.source_face;
  };
  for (std::uint32_t fi = 0; fi < me.face_count; ++fi) {
    const mesh_face& face = me.faces[fi];
    const std::uint32_t* idx = me.indices + face.first_index;
    const std::uint32_t cn = face.count < max_polygon_vertices ? face.count : max_polygon_vertices;
    if constexpr (F.polygon_vertices < static_cast<int>(max_polygon_vertices)) {
      if (cn > static_cast<std::uint32_t>(F.polygon_vertices)) { ++em.stats->dropped; continue; }  // no code for it
    }
    if constexpr (F.gouraud) {
      // The common case first, in few instructions: a Gouraud triangle inside
      // every clip plane of an object that is not mirrored. Culled here when
      // it faces away; emitted here when it faces the eye (its corners are
      // its mesh vertices, lit once); anything else takes the general path below.
      if (cn == 3 && fast_gouraud && idx[0] < nv && idx[1] < nv && idx[2] < nv) {
        vertex& v0 = tvs[idx[0]];
        vertex& v1 = tvs[idx[1]];
        vertex& v2 = tvs[idx[2]];
        if ((outside_bits<F>(v0) | outside_bits<F>(v1) | outside_bits<F>(v2)) == 0) {
          const std::int64_t a2 = cross3(v0, v1, v2);
          if (a2 == 0 || (a2 > 0 && !two_sided)) continue;
          if (a2 < 0) {
            if (!em.ref_room()) { ++em.stats->dropped; continue; }
            light(idx[0]);
            light(idx[1]);
            light(idx[2]);
            em.commit_shared(3, tvs, idx, oi, fi, false);
            continue;
          }
        }
      }
    }
    std::uint8_t any = 0, all = 0xff;
    bool in_range = true;
    for (std::uint32_t k = 0; k < cn; ++k) {
      if (idx[k] >= nv) { in_range = false; break; }
      any = static_cast<std::uint8_t>(any | outside_bits<F>(tvs[idx[k]]));
      all = static_cast<std::uint8_t>(all & outside_bits<F>(tvs[idx[k]]));
    }
    if (!in_range || all != 0) continue;

    bool back = false;
    std::uint32_t n = 0;
    screen_vertex* out = nullptr;  // corners of its own; none: the record names its mesh vertices
    if (any == 0) {
      // facing first, from the snapped positions: a culled face takes no
      // memory. Twice the signed area as a fan of triangles from the first
      // corner (the shoelace sum's integer, by the same identity: two
      // products a triangle, not two a corner)
      std::int64_t a2 = 0;
      for (std::uint32_t k = 1; k + 1 < cn; ++k) a2 += cross3(tvs[idx[0]], tvs[idx[k]], tvs[idx[k + 1]]);
      if (mirrored) a2 = -a2;
      if (a2 == 0 || (a2 > 0 && !two_sided)) continue;
      back = a2 > 0;
      n = cn;
      bool own = false;
      if constexpr (F.gouraud && F.two_sided) {
        if (back && mode == shading::gouraud) {
          // a Gouraud back face is lit with flipped normals: corners of its own
          out = em.reserve(cn);
          if (out == nullptr) { ++em.stats->dropped; continue; }
          for (std::uint32_t k = 0; k < cn; ++k) {
            const vertex& tv = tvs[idx[k]];
            screen_vertex& s = out[k];
            s.x = tv.x; s.y = tv.y; s.z = tv.z;
            s.source = idx[k];
            const rgb_q16 l = light_at(negate(tv.n), tv.p);
            for (int j = 0; j < 3; ++j) s.rgb[j] = l.c[j];
          }
          own = true;
        }
      }
      if (!own) {
        if (!em.ref_room()) { ++em.stats->dropped; continue; }
        if constexpr (F.gouraud) {
          if (mode == shading::gouraud)
            for (std::uint32_t k = 0; k < cn; ++k) light(idx[k]);
        }
      }
    } else if constexpr (!F.clipping) {
      ++em.stats->dropped;  // the set has no clipper (the scene loader proved no polygon needs it)
      continue;
    } else {
      out = em.reserve(max_polygon_vertices);
      if (out == nullptr) { ++em.stats->dropped; continue; }
      // facing from the eye-space plane, then clip, project, snap
      ++em.stats->clipped;
      clip_vertex cv[max_polygon_vertices], scratch[max_polygon_vertices];
      vec3_q30 fnormal = mat_apply(pose.normal, face.normal);
      const transformed_vertex& t0 = tvs[idx[0]];
      const std::int64_t facing = mul_shift_round(fnormal.x, t0.p[0], 30) + mul_shift_round(fnormal.y, t0.p[1], 30) +
                                  mul_shift_round(fnormal.z, t0.p[2], 30);
      if (facing >= 0 && !two_sided) continue;
      back = facing >= 0;
      for (std::uint32_t k = 0; k < cn; ++k) {
        vertex& tv = tvs[idx[k]];
        clip_vertex& c = cv[k];
        for (int j = 0; j < 3; ++j) c.p[j] = tv.p[j];
        c.n = tv.n;
        c.source = idx[k];
        if constexpr (F.gouraud) {
          if (mode == shading::gouraud) {
            if (back) {
              const rgb_q16 l = light_at(negate(tv.n), tv.p);
              for (int j = 0; j < 3; ++j) c.rgb[j] = l.c[j];
            } else {
              light(idx[k]);
              for (int j = 0; j < 3; ++j) c.rgb[j] = tv.rgb[j];
            }
          }
        }
      }
      n = clip_polygon(sc.cam, cv, cn, scratch, any);
      if (n < 3) continue;
      for (std::uint32_t k = 0; k < n; ++k) {
        screen_vertex& s = out[k];
        project_snap<F.depth_test>(sc.cam, cv[k].p, s.x, s.y, s.z);
        for (int j = 0; j < 3; ++j) { s.rgb[j] = cv[k].rgb[j]; s.p[j] = cv[k].p[j]; }
        s.n = cv[k].n;
        s.source = cv[k].source;
      }
      const std::int64_t a2 = signed_area2(out, n);
      if (a2 == 0 || ((a2 > 0) != mirrored) != back) continue;
    }
    if (out == nullptr) {  // the record is derived from the mesh when it is set up (record_of)
      em.commit_shared(n, tvs, idx, oi, fi, back);
      continue;
    }
    polygon_record& rec = em.slot();
    face_record(rec, face);
    rec.back_face = back;
    if constexpr (F.flat) {
      if (mode == shading::flat) rec.flat = face_flat<F>(sc, ob, pose, face, back);
    }
    em.commit(n);
  }
}

template <features F>
inline void emit_screen_polygons(const scene& sc, emitter<F>& em) {
  const std::int64_t origin[3] = {0, 0, 0};  // screen polygons: lights see the surface at the eye-space origin
  for (std::uint32_t pi = 0; pi < sc.polygon_count; ++pi) {
    const screen_polygon& sp = sc.polygons[pi];
    ++em.stats->polygons;
    if (!draws(F, sp.mode, sp.lit) || sp.count > static_cast<std::uint32_t>(F.polygon_vertices)) {
      ++em.stats->dropped;  // no code of this build draws it
      continue;
    }
    const std::uint32_t n = sp.count < max_polygon_vertices ? sp.count : max_polygon_vertices;
    screen_vertex* out = em.reserve(n);
    if (out == nullptr) { ++em.stats->dropped; continue; }
    polygon_record& rec = em.slot();
    rec = polygon_record{};
    rec.mode = sp.mode;
    rec.lit = sp.lit;
    rec.material = sp.material;
    rec.object = sc.object_count + pi;
    rec.face = 0;
    for (std::uint32_t k = 0; k < n; ++k) {
      const screen_polygon_vertex& pv = sc.polygon_vertices[sp.first_vertex + k];
      screen_vertex& s = out[k];
      s.x = pv.x; s.y = pv.y; s.z = pv.z;
      s.n = pv.normal;
      for (int j = 0; j < 3; ++j) { s.p[j] = 0; s.rgb[j] = pv.rgb[j]; }
      s.source = sp.first_vertex + k;
      if constexpr (F.gouraud) {
        if (sp.lit && sp.mode == shading::gouraud) {
          const rgb_q16 l = illuminate<F>(sc, sc.polygon_lights, sc.light_count, sc.materials[sp.material], pv.normal, origin);
          for (int j = 0; j < 3; ++j) s.rgb[j] = l.c[j];
        }
      }
    }
    if constexpr (F.flat) {
      if (sp.mode == shading::flat) {
        if (sp.lit) rec.flat = illuminate<F>(sc, sc.polygon_lights, sc.light_count, sc.materials[sp.material], sp.flat_normal, origin);
        else for (int j = 0; j < 3; ++j) rec.flat.c[j] = sp.flat_rgb[j];
      }
    }
    em.commit(n);
  }
}

}  // namespace detail

// A record's corners as set-up and the walkers read them. A set with compact
// vertices keeps no screen_vertex for a corner that is a transformed vertex:
// its corners are copied into buf (position, depth, intensities: what they
// read), on the stack for as long as the set-up or the walk.
template <features F>
struct corner_buffer {
  screen_vertex v[compact_vertices(F) ? polygon_order_of(F) : 1];
};
template <features F>
inline polygon_corners corners_for(const polygon_record& pr, const frame_memory& mem, corner_buffer<F>& buf) {
  if constexpr (compact_vertices(F)) {
    if (pr.corners == nullptr) return {mem.screen_vertices + pr.first_vertex, nullptr, nullptr};
    const transformed_vertex_of<F>* tv = vertices_of<F>(mem) + pr.first_vertex;
    constexpr auto most = static_cast<std::uint32_t>(polygon_order_of(F));
    const std::uint32_t n = pr.count < most ? pr.count : most;
    for (std::uint32_t k = 0; k < n; ++k) {
      const transformed_vertex_of<F>& t = tv[pr.corners[k]];
      screen_vertex& s = buf.v[k];
      s.x = t.x;
      s.y = t.y;
      if constexpr (F.depth_test) s.z = t.z;
      else s.z = 0;  // (no kernel of the set reads depth)
      if constexpr (F.gouraud)
        for (int j = 0; j < 3; ++j) s.rgb[j] = t.rgb[j];
    }
    return {buf.v, nullptr, nullptr};
  } else {
    (void)buf;
    return corners_of(pr, mem.screen_vertices, vertices_of<F>(mem));
  }
}

namespace detail {

// The bands polygon k touches, [b0, b1] (b1 < b0: none), clamped to the frame's.
template <features F>
SCANSHADE_HOT inline void band_range(const scene& sc, const frame_memory& mem, std::uint32_t k, const frame_geometry& geo,
                                     std::int32_t& b0, std::int32_t& b1) {
  std::int32_t row_min, row_max;
  ref_rows<F>(sc, mem, k, row_min, row_max);
  bands_of_rows(row_min, row_max, geo, sc.out.height, b0, b1);
}

// Draw order, the tie rule of the depth test: front faces before back faces,
// each in emission order (objects in scene order, faces in mesh order, then
// screen polygons). A tie keeps what was drawn first, so a front face wins it
// against a back face. A frame without back faces (single-sided objects)
// takes one pass. draw_key is the polygon's place in that order.
template <features F, class Visit>
inline void in_draw_order(const frame_memory& mem, const frame_geometry& geo, Visit&& visit) {
  if (!F.two_sided || geo.back_faces == 0) {
    for (std::uint32_t i = 0; i < geo.polygon_count; ++i) visit(i);
    return;
  }
  for (std::uint32_t i = 0; i < geo.polygon_count; ++i)
    if (!(refs_of<F>(mem)[i].flags & polygon_ref::back_face)) visit(i);
  for (std::uint32_t i = 0; i < geo.polygon_count; ++i)
    if (refs_of<F>(mem)[i].flags & polygon_ref::back_face) visit(i);
}
template <features F>
constexpr std::uint32_t draw_key(const frame_memory& mem, const frame_geometry& geo, std::uint32_t i) {
  return F.two_sided && (refs_of<F>(mem)[i].flags & polygon_ref::back_face) ? geo.polygon_count + i : i;
}

}  // namespace detail

// Vertex stage and binning for one frame. band_lines 0 means the whole frame.
// Set-up waits for the band of a polygon's first row (render_band): the bins
// are the classic scan-line algorithm's edge table, each polygon once, under
// the band its first row lies in, in draw order.
template <features F>
inline frame_geometry build_frame(const scene& sc, std::uint64_t frame, frame_memory& mem, std::uint32_t band_lines,
                                  frame_stats& stats) {
  frame_geometry geo{};
  const auto height = static_cast<std::uint32_t>(sc.out.height);
  geo.band_lines = band_lines == 0 || band_lines > height ? height : band_lines;
  geo.band_count = (height + geo.band_lines - 1) / geo.band_lines;
  band_reciprocal(geo.band_lines, geo.band_m, geo.band_shift);
  if (geo.band_count > mem.band_capacity) geo.band_count = mem.band_capacity;
  // the bins' counting sort: the emitter counts each polygon under its first band
  std::uint32_t* starts = mem.bin_starts;
  for (std::uint32_t b = 0; b <= geo.band_count; ++b) starts[b] = 0;
  detail::emitter<F> em{&sc, &mem, &geo, &stats, sc.out.height};
  const std::uint32_t vertex_slot = mem.vertex_bytes != 0 ? mem.vertex_bytes : static_cast<std::uint32_t>(sizeof(transformed_vertex));
  for (std::uint32_t oi = 0; oi < sc.object_count; ++oi) {
    if (vertex_slot >= vertex_bytes<F>) {
      detail::emit_object<F>(sc, oi, frame, mem, em);
    } else {  // memory sized for smaller vertices than this set's: nothing of the object fits
      const std::uint32_t faces = sc.meshes[sc.objects[oi].mesh].face_count;
      stats.polygons += faces;
      stats.dropped += faces;
    }
  }
  if constexpr (F.screen_polygons) detail::emit_screen_polygons<F>(sc, em);

  const std::uint32_t slot_bytes = mem.setup_bytes != 0 ? mem.setup_bytes : static_cast<std::uint32_t>(sizeof(polygon_setup));
  if (geo.polygon_count > mem.bin_entry_capacity || mem.setup_capacity == 0 || mem.active_capacity == 0 ||
      slot_bytes < setup_bytes<F> ||
      (keeps_records(F) && mem.slot_records == nullptr)) {
    // cannot bin or set up: keep nothing rather than write past the caller's memory
    stats.dropped += geo.polygon_count;
    geo.polygon_count = 0;
    for (std::uint32_t b = 0; b <= geo.band_count; ++b) starts[b] = 0;
    return geo;
  }
  // an empty active list for band 0, every pool slot free
  geo.next_band = 0;
  geo.active_count = 0;
  geo.free_count = 0;
  geo.fresh_slots = 0;
  geo.kept_now = 0;
  // the polygons that reach the frame's rows, placed by their first band, in draw order
  for (std::uint32_t b = 0; b < geo.band_count; ++b) starts[b + 1] += starts[b];
  detail::in_draw_order<F>(mem, geo, [&](std::uint32_t i) SCANSHADE_HOT_LAMBDA {
    std::int32_t b0, b1;
    detail::band_range<F>(sc, mem, i, geo, b0, b1);
    if (b0 <= b1) set_bin_entry(mem, starts[b0]++, i);
  });
  for (std::uint32_t b = geo.band_count; b > 0; --b) starts[b] = starts[b - 1];
  starts[0] = 0;
  return geo;
}

namespace detail {

// The pool slot where polygons without a kept set-up are set up as they are
// drawn (the last; the slots below it are kept from band to band).
inline std::uint32_t scratch_slot(const frame_memory& mem) { return mem.setup_capacity - 1; }

// Draws the list's polygons in order. A polygon's set-up is kept from band to
// band where it crosses into a later band and a slot is free: it takes one
// at its first band's draw and frees it at its last's. Any other is set up
// as it is drawn, at each band, in the scratch slot. A slot is so held only
// from a polygon's first band to its last, and set-up happens as late as it
// can (a fresh set-up drawn from a later band covers the same pixels with
// the same values as one stepped down from its first row).
//
// A fast Phong set, where the build optimises for speed (setups_batched),
// takes the polygons in batches: every fresh polygon of the batch is set up,
// into a free slot of its own, before the batch is drawn, so that set-up's
// code and then the kernels' stay in the instruction cache (interleaved,
// fast Phong's large set-up and its kernels missed a 32 KiB cache about
// 64,000 times a bench-sphere frame, batched about 15,000; Gouraud and exact
// Phong miss it under 300 times unbatched, so they keep the plain loop). A
// batch ends where no slot is free (drawing it frees the slots of the
// polygons that end in this band). The order of drawing is the same, and so
// are the kept set-ups: kept_now counts, in list order, the slots of the
// polygons that cross into a later band as the unbatched loop holds them.
template <features F>
inline constexpr bool setups_batched = !build_for_size && F.phong && F.fast_phong;

template <features F>
inline void draw_active(const raster_context& ctx, frame_memory& mem, frame_geometry& geo, active_polygon_of<F>* list,
                        std::uint32_t n, std::uint32_t band, frame_stats& stats, corner_buffer<F>& buf) {
  polygon_record derived;  // (the record of a polygon set up in the scratch slot, or walked from its corners: set before it is read)
  const scene& sc = *ctx.sc;
  using entry = active_polygon_of<F>;
  using index = typename entry::index;
  index* const free_slots = free_slots_of<F>(mem);
  // a free pool slot for a fresh polygon, where one is (else it stays unkept)
  auto take_slot = [&](entry& a) __attribute__((always_inline)) {
    if (geo.free_count > 0) a.slot = free_slots[--geo.free_count];
    else if (geo.fresh_slots < scratch_slot(mem)) a.slot = static_cast<index>(geo.fresh_slots++);
  };
  // where a polygon's set-up and record are: its slot, else the scratch slot and `derived`
  struct place {
    bool kept;
    polygon_setup_of<F>* ps;
    polygon_record* pr;
  };
  auto place_of = [&](const entry& a) __attribute__((always_inline)) {
    place p;
    p.kept = a.slot != entry::unkept;
    const std::uint32_t slot = p.kept ? a.slot : scratch_slot(mem);
    p.ps = &setup_slot<F>(mem, slot);
    p.pr = &derived;
    if constexpr (keeps_records(F)) {
      if (p.kept) p.pr = &mem.slot_records[slot];
    }
    return p;
  };
  // a fresh polygon's record and set-up
  auto set_up = [&](const entry& a, const place& p) __attribute__((always_inline)) {
    record_into<F>(*p.pr, sc, mem, a.polygon, false);
    setup_polygon<F>(*p.ps, *p.pr, sc, corners_for<F>(*p.pr, mem, buf));
  };
  // draws a set-up polygon and frees its slot at its last band (in_derived:
  // `derived` holds its record); true where it wrote its record into `derived`
  auto draw = [&](entry& a, const place& p, bool in_derived) __attribute__((always_inline)) {
    bool wrote = false;
    polygon_setup_of<F>& ps = *p.ps;
    // the triangle kernels step what set-up stored; the polygon walkers read corners
    const bool walked = ps.k == kernel::convex || ps.k == kernel::convex_565 || ps.k == kernel::concave;
    if constexpr (!keeps_records(F)) {
      // (no kernel of the set but these reads the record: keeps_records)
      if (!in_derived && (walked || ps.k == kernel::triangle)) {
        record_into<F>(derived, sc, mem, a.polygon, false);
        wrote = true;
      }
    }
    // (each member stored: GCC -Os on a Cortex-M0+ clears a 12-byte value with a memset call)
    polygon_corners corners;
    corners.own = nullptr;
    corners.shared = nullptr;
    corners.index = nullptr;
    if (!compact_vertices(F) || walked) corners = corners_for<F>(*p.pr, mem, buf);
    const std::uint64_t covered = draw_polygon<F>(ctx, *p.pr, ps, corners);
    auto& ref = refs_of<F>(mem)[a.polygon];
    if (covered > 0 && !(ref.flags & polygon_ref::drawn)) {
      ref.flags = static_cast<std::uint8_t>(ref.flags | polygon_ref::drawn);
      ++stats.polygons_drawn;
    }
    if (p.kept && a.last_band <= band) {  // its last band: the slot is free again
      free_slots[geo.free_count++] = a.slot;
      a.slot = entry::unkept;
    }
    return wrote;
  };
  if constexpr (!setups_batched<F>) {
    for (std::uint32_t e = 0; e < n; ++e) {
      entry& a = list[e];
      const bool fresh = a.slot == entry::unkept;
      if (fresh && a.last_band > band) take_slot(a);  // crosses into a later band: keep its set-up, where a slot is free
      const place p = place_of(a);
      if (fresh) set_up(a, p);  // set up now, from this band's first row
      // (fresh: `derived` holds its record where the set keeps none)
      draw(a, p, fresh && p.pr == &derived);
    }
    // (a freed slot is taken again before a new one: the slots taken since the
    // list was built are the most kept at once)
    if (geo.fresh_slots > geo.most_kept) geo.most_kept = geo.fresh_slots;
    return;
  }
  // batches: set up the fresh polygons from e on, as many as have slots, then draw them
  std::uint32_t e = 0;
  while (e < n) {
    std::uint32_t end = e, in_derived = n;  // in_derived: the entry whose record `derived` holds (none)
    for (; end < n; ++end) {
      entry& a = list[end];
      if (a.slot != entry::unkept) {  // kept from an earlier band
        if (a.last_band <= band) --geo.kept_now;  // its last band: freed as it is drawn
        continue;
      }
      take_slot(a);
      if (a.slot == entry::unkept && end > e) break;  // draw the batch: the slots it frees may serve this one
      const bool crosses = a.last_band > band;        // into a later band: kept, as unbatched
      if (a.slot != entry::unkept && crosses && ++geo.kept_now > geo.most_kept) geo.most_kept = geo.kept_now;
      const place p = place_of(a);
      set_up(a, p);
      if (p.pr == &derived) in_derived = end;
      if (a.slot == entry::unkept) {  // alone, in the scratch slot
        ++end;
        break;
      }
    }
    for (; e < end; ++e)
      if (draw(list[e], place_of(list[e]), e == in_derived)) in_derived = n;  // (derived no longer holds its set-up's record)
  }
}

// Every polygon crossing `band`, in draw order: as the active list when they
// fit (set up as draw_active says), else in passes of a full list each (the
// band's depth buffer keeps what earlier passes drew, so the pixels are those
// of one pass), leaving the list to be built anew at the next band. A fresh
// set-up drawn from a later band covers the same pixels with the same values
// as one stepped down from its first row (setup.hpp).
template <features F>
[[gnu::noinline]] inline void rebuild_band(const scene& sc, const raster_context& ctx, frame_memory& mem, frame_geometry& geo,
                         std::uint32_t band, frame_stats& stats, corner_buffer<F>& buf) {
  const std::uint32_t room = mem.active_capacity;
  std::uint32_t n = 0, total = 0;
  bool split = false;
  geo.free_count = 0;
  geo.fresh_slots = 0;
  geo.kept_now = 0;
  in_draw_order<F>(mem, geo, [&](std::uint32_t i) {
    std::int32_t b0, b1;
    band_range<F>(sc, mem, i, geo, b0, b1);
    if (b0 > static_cast<std::int32_t>(band) || b1 < static_cast<std::int32_t>(band)) return;
    if (n == room) {  // the list is full: draw this pass, start the next
      draw_active<F>(ctx, mem, geo, active_of<F>(mem), n, band, stats, buf);
      ++geo.passes;
      split = true;
      n = 0;
    }
    using entry = active_polygon_of<F>;
    using index = typename entry::index;
    entry& a = active_of<F>(mem)[n];
    a.polygon = static_cast<index>(i);
    a.slot = entry::unkept;
    a.last_band = static_cast<index>(b1);
    ++n;
    ++total;
  });
  draw_active<F>(ctx, mem, geo, active_of<F>(mem), n, band, stats, buf);
  if (total > geo.most_active) geo.most_active = total;
  if (split) {
    geo.next_band = geo.band_count;  // no list to continue
    geo.active_count = 0;
    return;
  }
  geo.active_count = n;
  geo.next_band = band + 1;
}

}  // namespace detail

// Clears a band to the background and draws the polygons crossing it, in
// draw order: the active list of the band above, less the polygons whose last
// row was above this band, plus those whose first row is in it (set up as they
// are drawn: draw_active).
template <features F>
inline void render_band(const scene& sc, frame_memory& mem, frame_geometry& geo, std::uint32_t band,
                        const band_target& target, frame_stats& stats) {
  const std::uint16_t bg565 = target_order<F>(pack_rgb565(sc.out.background[0], sc.out.background[1], sc.out.background[2]));
  for (int row = 0; row < target.lines; ++row) {
    if constexpr (is_rgb565(F.format)) {
      fill_u16(static_cast<std::uint16_t*>(target.color) + row * target.stride, target.width, bg565);
    } else {
      auto* p = static_cast<std::uint8_t*>(target.color) + 3 * row * target.stride;
      for (int x = 0; x < target.width; ++x)
        for (int c = 0; c < 3; ++c) p[3 * x + c] = sc.out.background[c];
    }
    if constexpr (F.depth_test) fill_u16(depth_row<F>(target, row), target.width, 0xffff);
  }
  if (band >= geo.band_count || geo.polygon_count == 0) return;
  // the 8-lane loops count the band's pixels in one counter, summed once
  lanes::counter band_lanes;
  // exact Phong's light terms, kept over the band (a Phong set under directional lights, viewer
  // at infinity; no stack elsewhere)
  constexpr bool phong_terms_kept = F.phong && directional_only<F>;
  struct no_cache {};
  [[maybe_unused]] std::conditional_t<phong_terms_kept, directional_cache, no_cache> phong_terms;
  directional_cache* kept_terms = nullptr;
  if constexpr (phong_terms_kept) kept_terms = &phong_terms;
  const raster_context ctx{&sc, target, &stats, F.span_lanes > 1 ? &band_lanes : nullptr, kept_terms};
  struct add_lanes {  // at every return below
    lanes::counter& c;
    frame_stats& st;
    ~add_lanes() {
      if constexpr (F.span_lanes > 1) st.pixels_shaded += c.sum();
    }
  } const add{band_lanes, stats};
  corner_buffer<F> buf;  // a polygon's corners, copied out where the set keeps compact vertices
  if (band != geo.next_band) {
    detail::rebuild_band<F>(sc, ctx, mem, geo, band, stats, buf);
    return;
  }
  // retire the polygons whose last row lies above this band (their slots
  // were freed as their last band was drawn)
  using entry = active_polygon_of<F>;
  using index = typename entry::index;
  entry* list = active_of<F>(mem);
  std::uint32_t kept = 0;
  for (std::uint32_t e = 0; e < geo.active_count; ++e)
    if (list[e].last_band >= band) copy_entry(list[kept++], list[e]);
  const std::uint32_t first = mem.bin_starts[band], fresh = mem.bin_starts[band + 1] - first;
  if (kept + fresh > mem.active_capacity) {  // more than the list holds cross this band
    geo.active_count = kept;
    detail::rebuild_band<F>(sc, ctx, mem, geo, band, stats, buf);
    return;
  }
  // set up the band's new polygons and merge them into the list, both in draw
  // order, from the back (the list has room for all)
  std::uint32_t i = kept, j = fresh, w = kept + fresh;
  while (j > 0) {
    const std::uint32_t p = bin_entry(mem, first + j - 1);
    if (i > 0 && detail::draw_key<F>(mem, geo, list[i - 1].polygon) > detail::draw_key<F>(mem, geo, p)) {
      copy_entry(list[--w], list[--i]);
      continue;
    }
    std::int32_t b0, b1;
    detail::band_range<F>(sc, mem, p, geo, b0, b1);
    entry& a = list[--w];  // free: the entries not yet moved lie below w
    a.polygon = static_cast<index>(p);
    a.slot = entry::unkept;  // (set up when drawn: draw_active)
    a.last_band = static_cast<index>(b1);
    --j;
  }
  geo.active_count = kept + fresh;
  geo.next_band = band + 1;
  if (geo.active_count > geo.most_active) geo.most_active = geo.active_count;
  detail::draw_active<F>(ctx, mem, geo, list, geo.active_count, band, stats, buf);
}

}  // namespace scanshade::core
