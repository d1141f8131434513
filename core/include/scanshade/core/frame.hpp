// What one frame's stages hand each other, all in caller-owned memory:
// transform -> clip -> set-up -> bins per band -> spans. Sizes are computed
// from the scene by capacity() (frame_driver.hpp); the stages never
// write past them, and count what they had to drop.
#pragma once

#include <cstdint>
#include <type_traits>

#include "scanshade/core/features.hpp"
#include "scanshade/core/illumination.hpp"
#include "scanshade/core/math.hpp"
#include "scanshade/core/scene.hpp"

namespace scanshade::core {

inline constexpr std::uint32_t max_polygon_vertices = 64;       // after clipping
inline constexpr std::uint32_t clip_planes = 6;                 // near, far, 4 guard-band sides
inline constexpr std::uint32_t no_source = 0xffffffffu;

// A vertex after the vertex stage, in screen space (snapped) with what the
// shading mode interpolates.
struct screen_vertex {
  std::int64_t p[3];     // eye-space position, Q24 (Phong with point lights / local viewer)
  std::int32_t x, y;     // 1/16 px
  std::uint32_t z;       // depth raw
  std::int32_t rgb[3];   // Q16 intensity (Gouraud)
  vec3_q30 n;            // unit eye-space normal (Phong)
  std::uint32_t source;  // mesh vertex index (or polygon vertex), no_source for a clip vertex
};

struct polygon_record {
  // the corners: corners == nullptr, screen_vertices[first_vertex + k]; else
  // (a face whose corners are its mesh vertices' own: inside every clip
  // plane, not a Gouraud back face) vertices[first_vertex + corners[k]], the
  // object's transformed vertices named by its mesh's indices (no copy)
  std::uint32_t first_vertex;
  std::uint32_t count;
  const std::uint32_t* corners;
  std::uint32_t material;
  rgb_q16 flat;                // flat intensity
  std::int32_t row_min, row_max;  // pixel rows that may be covered (inclusive)
  std::uint32_t object;        // object index, or object_count + polygon index
  std::uint32_t face;          // face index in the mesh
  // (the one-byte fields last, together: 48 bytes on a 32-bit target)
  shading mode;
  bool lit;                    // false: intensities given (screen polygons)
  bool back_face;              // two-sided object seen from behind (normals flipped)
  bool drawn;                  // set by the raster stage when a pixel was covered
};
static_assert(sizeof(void*) != 4 || sizeof(polygon_record) == 48, "a record in 12 words on a 32-bit target");

// Whether feature set f draws polygons of this mode (lit: lighting applies;
// an unlit Phong polygon interpolates given intensities, as Gouraud does).
constexpr bool draws(const features& f, shading mode, bool lit) {
  switch (mode) {
    case shading::flat: return f.flat;
    case shading::gouraud: return f.gouraud;
    case shading::phong: return lit ? f.phong : f.gouraud;
  }
  return false;
}
constexpr bool draws(const features& f, const polygon_record& pr) { return draws(f, pr.mode, pr.lit); }

// Per object vertex, per frame: the screen vertex a face inside every clip
// plane uses as its corner (x, y, z snapped then; rgb once lit; n and p eye
// space; source the mesh vertex index), and what the vertex stage asks of it.
struct transformed_vertex : screen_vertex {
  std::uint8_t outside;  // bit per clip plane the vertex is outside of
  std::uint8_t lit;      // rgb computed (Gouraud)
};

// The transformed vertex of a set that lights at vertices, never clips and
// draws front faces only (compact_vertices): what set-up reads of a corner
// (position, and the depth and intensities where the set has them), none of
// what the vertex stage needs only while it transforms (eye position,
// normal: the vertex is lit as it is transformed). A member the set does
// not need takes no bytes ([[no_unique_address]] of an empty type): 8 to 28
// bytes against 72 (the Gouraud bench sphere without the depth test, 20).
constexpr bool compact_vertices(const features& f) { return !f.clipping && !f.two_sided && !f.phong; }
template <int>
struct absent_member {};
template <bool Rgb, bool Depth, bool Clip>
struct compact_vertex {
  std::int32_t x, y;  // 1/16 px; without Clip, x = outside_x for a vertex outside a clip plane
  [[no_unique_address]] std::conditional_t<Depth, std::uint32_t, absent_member<0>> z;      // depth raw
  [[no_unique_address]] std::conditional_t<Rgb, std::int32_t[3], absent_member<1>> rgb;    // Q16 intensity
  [[no_unique_address]] std::conditional_t<Clip, std::uint8_t, absent_member<2>> outside;  // bit per clip plane
};
static_assert(sizeof(compact_vertex<true, false, false>) == 20 && sizeof(compact_vertex<false, false, false>) == 8 &&
              sizeof(compact_vertex<true, true, true>) == 28);
// a compact vertex's x where it is outside a clip plane and the set keeps no
// outside bits (a set without the clipper: the loader proved no vertex is,
// so such a face is only counted as dropped)
inline constexpr std::int32_t outside_x = INT32_MIN;
template <features F>
using transformed_vertex_of =
    std::conditional_t<compact_vertices(F), compact_vertex<F.gouraud, F.depth_test, F.clipping>, transformed_vertex>;
template <features F>
inline constexpr std::uint32_t vertex_bytes = sizeof(transformed_vertex_of<F>);
// The clip planes a transformed vertex of set F is outside of (bits).
template <features F, class V>
constexpr std::uint8_t outside_bits(const V& v) {
  if constexpr (compact_vertices(F) && !F.clipping) {
    return v.x == outside_x ? static_cast<std::uint8_t>((1u << clip_planes) - 1u) : std::uint8_t{0};
  } else {
    return v.outside;
  }
}

// A polygon's corners, wherever they are (polygon_record::corners).
struct polygon_corners {
  const screen_vertex* own;          // corner k: own[k]
  const transformed_vertex* shared;  // or, with index, shared[index[k]]
  const std::uint32_t* index;
  const screen_vertex& operator[](std::uint32_t k) const { return index != nullptr ? shared[index[k]] : own[k]; }
};
inline polygon_corners corners_of(const polygon_record& pr, const screen_vertex* sv, const transformed_vertex* tv) {
  if (pr.corners != nullptr) return {nullptr, tv + pr.first_vertex, pr.corners};
  return {sv + pr.first_vertex, nullptr, nullptr};
}

// Each emitted polygon, in emission order: 12 bytes, all a frame keeps of a
// face whose corners are its object's transformed vertices (the record is
// derived from the mesh when the polygon is set up: record_of, render.hpp);
// a polygon with corners of its own (clipped, a Gouraud back face, a screen
// polygon) names its record in frame_memory::polygons.
struct polygon_ref {
  static constexpr std::uint8_t own = 1;        // index: into frame_memory::polygons
  static constexpr std::uint8_t back_face = 2;  // drawn after the front faces (the record's back_face)
  static constexpr std::uint8_t drawn = 4;      // set by the raster stage when a pixel was covered
  std::uint32_t index;        // own: the record; else the face in its object's mesh
  std::uint16_t object;       // the object (not own)
  std::uint8_t flags;
  std::uint8_t unused;
  std::int16_t row_min, row_max;  // the record's rows, clamped to [-1, height]: enough to bin it
};
static_assert(sizeof(polygon_ref) == 12, "a polygon in three words");

// A polygon_ref of a set without wide indices (a scene of fewer than 65,535
// polygons and 256 objects, features::wide_indices, the sets a
// microcontroller draws): 4 bytes, the same members narrower and no rows.
// Its rows are derived from its corners each time binning or the active
// list needs them (ref_rows, render.hpp): a third of polygon_ref's bytes, for
// a few loads a polygon twice a frame.
struct narrow_ref {
  std::uint16_t index;
  std::uint8_t object;
  std::uint8_t flags;             // polygon_ref's
};
static_assert(sizeof(narrow_ref) == 4, "a polygon in one word");
template <features F>
using polygon_ref_of = std::conditional_t<F.wide_indices, polygon_ref, narrow_ref>;

struct object_frame;  // per object, per frame: its pose and its vertices (vertex.hpp)

// A polygon in the active list: crossing the band being drawn, its set-up
// kept in pool slot `slot` of frame_memory::setups (and, where its set keeps
// records, its record in frame_memory::slot_records[slot]), or `unkept`:
// set up as it is drawn, at each band (a polygon within one band, or one
// that found no free slot). Index: 32 bits, or 16 in a set without wide
// indices (narrow_active: fewer than 0xffff polygons, so every slot index
// is below unkept; bands are at most max_image_px).
template <class Index>
struct active_entry {
  using index = Index;
  static constexpr Index unkept = static_cast<Index>(~Index{0});
  Index polygon;    // index into frame_memory::refs
  Index slot;       // index into frame_memory::setups, or unkept
  Index last_band;  // the band of its last row: retired before the band below
};
// d = s member by member (GCC -Os on a Cortex-M0+ copies a 6-byte entry,
// 2-byte aligned, with a memcpy call)
template <class Index>
inline void copy_entry(active_entry<Index>& d, const active_entry<Index>& s) {
  d.polygon = s.polygon;
  d.slot = s.slot;
  d.last_band = s.last_band;
}
using active_polygon = active_entry<std::uint32_t>;
using narrow_active = active_entry<std::uint16_t>;
static_assert(sizeof(active_polygon) == 12 && sizeof(narrow_active) == 6);
template <features F>
using active_polygon_of = std::conditional_t<F.wide_indices, active_polygon, narrow_active>;

// Whether set f keeps each active polygon's record beside its set-up, for
// kernels that read it at every band (a flat face's intensity, lit when the
// record is derived; Phong's material, back face and object; whatever
// corners a clipped or screen polygon has). A set of compact vertices
// without flat shading keeps none: its triangle kernels read only the
// set-up, and the rare polygon walked from its corners derives its record
// again (record_of: a few loads, no lighting), 48 bytes less a pool slot.
constexpr bool keeps_records(const features& f) { return !compact_vertices(f) || f.flat; }

struct frame_memory {
  void* vertices;                      // every object's vertices, object after object:
                                       // transformed_vertex_of<F> for the set F that draws (vertices_of)
  std::uint32_t vertex_capacity;
  screen_vertex* screen_vertices;
  std::uint32_t screen_vertex_capacity;
  polygon_record* polygons;            // the records of the polygons with corners of their own
  std::uint32_t polygon_capacity;
  polygon_ref* refs;                   // every emitted polygon
  std::uint32_t ref_capacity;
  object_frame* objects;               // per object
  std::uint32_t object_capacity;
  void* setups;                        // the pool: set-ups kept from band to band, and last the scratch
                                       // slot where the others are set up as they are drawn;
                                       // polygon_setup_of<F> for the feature set F that draws (setup.hpp)
  std::uint32_t setup_capacity;        // pool slots (at least 1, the scratch slot); free_slots holds one fewer
  void* active;                        // the active list, in draw order (active_capacity entries):
                                       // active_polygon_of<F> for the set F that draws (active_of)
  polygon_record* slot_records;        // per pool slot, the record of the polygon set up there
                                       // (null: memory for sets that keep none, keeps_records)
  void* free_slots;                    // kept slots free again (a stack): active_polygon_of<F>::index (free_slots_of)
  std::uint32_t* bin_entries;          // polygon indices grouped by the band of their first row (the edge table),
                                       // or null and bin_entries16 below
  std::uint32_t bin_entry_capacity;    // at least the polygon count
  std::uint32_t* bin_starts;           // band_count + 1 offsets into bin_entries
  std::uint32_t band_capacity;
  // bytes a pool slot holds, setup_bytes<F> of the set it was sized for; 0:
  // sizeof(polygon_setup), every set's (build_frame draws nothing with a
  // set whose set-ups do not fit)
  std::uint32_t setup_bytes = 0;
  // bytes a vertex slot holds, vertex_bytes<F> of the set it was sized for;
  // 0: sizeof(transformed_vertex), every set's
  std::uint32_t vertex_bytes = 0;
  // the bins as 16-bit indices, where bin_entry_capacity is at most 2^16
  // (frame_work for a scene of at most that many polygons: half the memory)
  std::uint16_t* bin_entries16 = nullptr;
  // the refs of a set without wide indices (refs_of; frame_work_of keeps
  // only these, host memory both)
  narrow_ref* narrow_refs = nullptr;
  // the active list's entries: the most polygons drawn in one pass over a
  // band (a band crossed by more is drawn in passes)
  std::uint32_t active_capacity = 0;
};

// The refs as set F keeps them.
template <features F>
inline polygon_ref_of<F>* refs_of(const frame_memory& m) {
  if constexpr (F.wide_indices) return m.refs;
  else return m.narrow_refs;
}

// The active list and the free slots as set F keeps them (memory sized for
// wide entries serves narrow ones too: they are smaller).
template <features F>
inline active_polygon_of<F>* active_of(const frame_memory& m) {
  return static_cast<active_polygon_of<F>*>(m.active);
}
template <features F>
inline typename active_polygon_of<F>::index* free_slots_of(const frame_memory& m) {
  return static_cast<typename active_polygon_of<F>::index*>(m.free_slots);
}

// Entry k of the bins, in whichever width the memory keeps them.
inline std::uint32_t bin_entry(const frame_memory& m, std::uint32_t k) {
  return m.bin_entries16 != nullptr ? m.bin_entries16[k] : m.bin_entries[k];
}
inline void set_bin_entry(frame_memory& m, std::uint32_t k, std::uint32_t polygon) {
  if (m.bin_entries16 != nullptr) m.bin_entries16[k] = static_cast<std::uint16_t>(polygon);  // polygon < capacity <= 2^16
  else m.bin_entries[k] = polygon;
}

template <features F>
inline transformed_vertex_of<F>* vertices_of(const frame_memory& m) {
  return static_cast<transformed_vertex_of<F>*>(m.vertices);
}

struct frame_stats {
  std::uint32_t polygons = 0;          // faces and screen polygons in the scene
  std::uint32_t polygons_emitted = 0;  // after culling and clipping
  std::uint32_t polygons_drawn = 0;    // with at least one covered pixel
  std::uint64_t pixels_shaded = 0;     // written (passed the depth test)
  std::uint32_t clipped = 0;           // polygons that needed clipping
  std::uint32_t dropped = 0;           // polygons dropped for lack of frame memory, or of a shading
                                       // mode the feature set excludes (should be 0)
};

// The output of the vertex and binning stages for one frame, and the state
// of the active list as the bands are drawn.
struct frame_geometry {
  std::uint32_t polygon_count = 0;    // refs emitted
  std::uint32_t record_count = 0;     // records of polygons with corners of their own
  std::uint32_t screen_vertex_count = 0;
  std::uint32_t band_lines = 0;
  std::uint32_t band_count = 0;
  std::uint32_t back_faces = 0;  // polygons with polygon_ref::back_face set: drawn after the others
  std::uint32_t band_m = 0;      // band of a row: (row * band_m) >> band_shift (build_frame)
  std::uint32_t band_shift = 0;
  // the active list holds the polygons crossing band next_band - 1, set up and
  // stepped down to next_band's first row; render_band(next_band) continues
  // it, any other band (or after a band that needed more than the list holds) builds it anew
  std::uint32_t next_band = 0;
  std::uint32_t active_count = 0;
  std::uint32_t free_count = 0;  // kept slots on the free_slots stack
  std::uint32_t fresh_slots = 0; // kept slots [fresh_slots, scratch slot) not used since the list was built
  std::uint32_t kept_now = 0;    // slots held by polygons that cross into a later band (not a batch's, draw_active)
  std::uint32_t passes = 0;      // extra passes over a band (bands crossed by more polygons than the list holds)
  std::uint32_t most_active = 0; // the most polygons crossing one band drawn: the list that needs no extra pass
  std::uint32_t most_kept = 0;   // the most set-ups kept at once (polygons crossing into a later band)
};

}  // namespace scanshade::core
