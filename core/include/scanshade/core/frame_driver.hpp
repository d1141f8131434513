// The frame driver: one frame from a scene to finished bands, in memory the
// caller owns. A scene's limits (scene_limits) give the size of every work
// buffer through one constexpr function (capacity); frame_work holds buffers
// of those sizes as byte arrays, so a microcontroller build declares one
// `static` (zero-initialised .bss, no static constructor) and a host build
// sizes vectors with the same function. render_frame runs the vertex stage
// and bins once (build_frame), then each band (a polygon is set up when the
// band of its first row comes up and retired after its last: the set-up
// memory follows the polygons crossing a band), and hands each band to a
// flush functor as a band_view. No heap, no exceptions, no hosted headers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "scanshade/core/band.hpp"
#include "scanshade/core/features.hpp"
#include "scanshade/core/frame.hpp"
#include "scanshade/core/pixel.hpp"
#include "scanshade/core/render.hpp"
#include "scanshade/core/scene.hpp"
#include "scanshade/core/setup.hpp"

namespace scanshade::core {

// What a scene asks of frame memory. A structural type, so a baked scene's
// limits can be a template argument.
struct scene_limits {
  std::uint32_t mesh_vertices;     // the vertices of every object's mesh, summed (a frame keeps them all)
  std::uint32_t faces;             // mesh faces over all objects (as stored: a large face is cut into pieces)
  std::uint32_t face_vertices;     // the sum of their vertex counts
  std::uint32_t screen_polygons;
  std::uint32_t screen_vertices;   // the sum of the screen polygons' vertex counts
  std::uint32_t width, height;     // pixels
  std::uint32_t band_lines;        // rows per band; 0 or more than height: the whole frame
  // polygons the active list holds (those crossing one band); 0: every
  // polygon, so that no band needs a second pass. A band crossed by more
  // polygons is drawn in passes of a full list each: the same pixels, more
  // set-up work.
  std::uint32_t active_polygons = 0;
  // of those, the set-ups kept from band to band (a polygon that crosses
  // into a later band keeps one while there is a free slot; any other is set
  // up as it is drawn, at each band, in one scratch slot: the same pixels);
  // 0: one per active polygon
  std::uint32_t kept_setups = 0;
  // whether a face may cross a clip plane (false where the bake proved none
  // does, features::clipping): without, a face emits only its own vertices
  bool may_clip = true;
  // the vertex counts of two-sided objects' faces: a Gouraud back face,
  // lit with flipped normals, has corners of its own (with may_clip, room
  // for every face's corners is counted anyway)
  std::uint32_t two_sided_face_vertices = 0;
  std::uint32_t objects = 0;          // the scene's objects (a pose each per frame)
  std::uint32_t two_sided_faces = 0;  // the faces of two-sided objects (a Gouraud back face has a record)
  constexpr bool operator==(const scene_limits&) const = default;
};

// The size of each work buffer, in elements.
struct frame_capacity {
  std::uint32_t vertices;         // transformed_vertex
  std::uint32_t screen_vertices;  // screen_vertex
  std::uint32_t polygons;         // polygon_record: the polygons with corners of their own
  std::uint32_t refs;             // polygon_ref: every polygon
  std::uint32_t objects;          // object_frame
  std::uint32_t setups;           // polygon_setup (the kept ones and the scratch slot) and free slots
  std::uint32_t active;           // active_polygon: the active list
  std::uint32_t bin_entries;      // each polygon once, under its first band (16 bits each in a frame_work of at most 2^16)
  std::uint32_t bands;            // bin_starts holds bands + 1
  std::uint32_t band_lines;       // rows of a band buffer
  std::uint32_t band_pixels;      // width * band_lines: depth values, and colour pixels per buffer
};

constexpr std::uint32_t band_lines_for(std::uint32_t band_lines, std::uint32_t height) {
  return band_lines == 0 || band_lines > height ? height : band_lines;
}

// Enough that no stage drops a polygon: every object's vertices are
// transformed once into the frame; a face inside every clip plane names them
// as its corners (but a Gouraud back face, which copies its own), a clipped
// one copies at most 6 more than its own (one per plane), and a polygon that
// needs clipping is only emitted where max_polygon_vertices more still fit
// (with no face that may clip, only two-sided objects' faces and the screen
// polygons have corners of their own, and a record; every other polygon is
// 12 bytes, a polygon_ref, or 4, a narrow_ref); each
// polygon is binned once, under the band of its first row; the active list
// holds active_polygons (every polygon when 0), the pool kept_setups of them
// (all when 0) and the scratch slot.
constexpr frame_capacity capacity(const scene_limits& l) {
  frame_capacity c{};
  c.band_lines = band_lines_for(l.band_lines, l.height);
  c.bands = c.band_lines == 0 ? 1 : (l.height + c.band_lines - 1) / c.band_lines;
  c.vertices = l.mesh_vertices > 0 ? l.mesh_vertices : 1;
  const std::uint32_t own = l.screen_vertices + (l.may_clip ? l.face_vertices + l.faces * clip_planes + max_polygon_vertices
                                                            : l.two_sided_face_vertices);
  c.screen_vertices = own > 0 ? own : 1;
  const std::uint32_t polygons = l.faces + l.screen_polygons;
  c.refs = polygons > 0 ? polygons : 1;
  const std::uint32_t records = l.screen_polygons + (l.may_clip ? l.faces : l.two_sided_faces);
  c.polygons = records > 0 ? records : 1;
  c.objects = l.objects > 0 ? l.objects : 1;
  c.active = l.active_polygons == 0 || l.active_polygons > c.refs ? c.refs : l.active_polygons;
  c.setups = (l.kept_setups == 0 || l.kept_setups > c.active ? c.active : l.kept_setups) + 1;
  c.bin_entries = c.refs;
  c.band_pixels = l.width * c.band_lines;
  return c;
}

// Whether memory of capacity c can keep narrow refs (a set without wide
// indices): every polygon and object index fits a narrow_ref's.
// (fewer than 0xffff: the active list's 16-bit slot indices, narrow_active,
// stay below its unkept mark)
constexpr bool narrow_refs_fit(const frame_capacity& c) { return c.refs < 0xffffu && c.objects <= 256; }

// The limits of a scene as it is (a baked scene can take them at compile time).
constexpr scene_limits limits_of(const scene& sc, std::uint32_t band_lines) {
  scene_limits l{};
  for (std::uint32_t oi = 0; oi < sc.object_count; ++oi) {
    const mesh& me = sc.meshes[sc.objects[oi].mesh];
    l.mesh_vertices += me.vertex_count;
    l.faces += me.face_count;
    for (std::uint32_t fi = 0; fi < me.face_count; ++fi) {
      l.face_vertices += me.faces[fi].count;
      if (sc.objects[oi].two_sided) l.two_sided_face_vertices += me.faces[fi].count;
    }
    if (sc.objects[oi].two_sided) l.two_sided_faces += me.face_count;
  }
  l.objects = sc.object_count;
  l.screen_polygons = sc.polygon_count;
  for (std::uint32_t pi = 0; pi < sc.polygon_count; ++pi) l.screen_vertices += sc.polygons[pi].count;
  l.width = sc.out.width > 0 ? static_cast<std::uint32_t>(sc.out.width) : 0;
  l.height = sc.out.height > 0 ? static_cast<std::uint32_t>(sc.out.height) : 0;
  l.band_lines = band_lines;
  return l;
}

// Does memory sized for `have` serve a scene of limits `need`?
constexpr bool fits(const scene_limits& have, const scene_limits& need) {
  const frame_capacity h = capacity(have), n = capacity(need);
  return h.vertices >= n.vertices && h.screen_vertices >= n.screen_vertices && h.polygons >= n.polygons &&
         h.refs >= n.refs && h.objects >= n.objects &&
         h.setups >= 1 && h.active >= 1 && h.bin_entries >= n.bin_entries && h.bands >= n.bands && h.band_lines >= n.band_lines &&
         have.width >= need.width;
}

// Work memory of the sizes capacity(L) gives, as bytes: a `static
// frame_work<...>` is zero-initialised data with no constructor to run
// (arrays of the element types would not be: vec3_q30's member initialisers
// give screen_vertex and transformed_vertex non-trivial constructors). The
// elements are implicit-lifetime types, which the byte arrays create.
// SetupBytes, VertexBytes, Depth, Records, WideRefs: setup_bytes<F>,
// vertex_bytes<F>, F.depth_test, keeps_records(F) and F.wide_indices of the
// feature set that draws (the pool's slots, the transformed vertices,
// whether the band has depth values, whether the pool keeps records, the
// refs' width); the defaults serve every set with wide indices, and
// frame_work_of<L, F> is the memory of exactly set F.
template <scene_limits L, pixel_format Fmt = pixel_format::rgb565_be, std::uint32_t ColorBuffers = 1,
          std::uint32_t SetupBytes = sizeof(polygon_setup), std::uint32_t VertexBytes = sizeof(transformed_vertex),
          bool Depth = true, bool Records = true, bool WideRefs = true>
struct frame_work {
  static_assert(ColorBuffers == 1 || ColorBuffers == 2, "one colour buffer, or two that alternate");
  static constexpr frame_capacity cap = capacity(L);
  static constexpr std::uint32_t color_bytes = cap.band_pixels * pixel_bytes(Fmt);

  alignas(transformed_vertex) unsigned char vertices[VertexBytes * cap.vertices];
  alignas(screen_vertex) unsigned char screen_vertices[sizeof(screen_vertex) * cap.screen_vertices];
  alignas(polygon_record) unsigned char polygons[sizeof(polygon_record) * cap.polygons];
  static_assert(WideRefs || narrow_refs_fit(cap),
                "narrow refs (features::wide_indices false) hold fewer than 65,535 polygons and at most 256 objects");
  alignas(polygon_ref) unsigned char refs[(WideRefs ? sizeof(polygon_ref) : sizeof(narrow_ref)) * cap.refs];
  alignas(object_frame) unsigned char objects[sizeof(object_frame) * cap.objects];
  alignas(polygon_setup) unsigned char setups[SetupBytes * cap.setups];
  using active_entry_type = std::conditional_t<WideRefs, active_polygon, narrow_active>;
  active_entry_type active[cap.active];
  alignas(polygon_record) unsigned char slot_records[sizeof(polygon_record) * (Records ? cap.setups : 1)];
  typename active_entry_type::index free_slots[cap.setups];
  // (16-bit bins where every polygon index fits: frame_memory::bin_entries16)
  static constexpr bool narrow_bins = cap.bin_entries <= (std::uint32_t{1} << 16);
  std::conditional_t<narrow_bins, std::uint16_t, std::uint32_t> bin_entries[cap.bin_entries];
  std::uint32_t bin_starts[cap.bands + 1];
  std::uint16_t depth[Depth ? cap.band_pixels : 1];  // (a set without the depth test reads none)
  alignas(4) unsigned char color[ColorBuffers][color_bytes];

  frame_memory memory() {
    std::uint32_t* bins32 = nullptr;
    if constexpr (!narrow_bins) bins32 = bin_entries;
    frame_memory m{vertices, cap.vertices,
            reinterpret_cast<screen_vertex*>(screen_vertices), cap.screen_vertices,
            reinterpret_cast<polygon_record*>(polygons), cap.polygons,
            WideRefs ? reinterpret_cast<polygon_ref*>(refs) : nullptr, cap.refs,
            reinterpret_cast<object_frame*>(objects), cap.objects,
            setups, cap.setups, active,
            Records ? reinterpret_cast<polygon_record*>(slot_records) : nullptr, free_slots,
            bins32, cap.bin_entries, bin_starts, cap.bands, SetupBytes, VertexBytes};
    if constexpr (narrow_bins) m.bin_entries16 = bin_entries;
    if constexpr (!WideRefs) m.narrow_refs = reinterpret_cast<narrow_ref*>(refs);
    m.active_capacity = cap.active;
    return m;
  }
  band_buffer bands() { return {{color[0], color[ColorBuffers - 1]}, ColorBuffers, depth, cap.band_lines, L.width}; }
};
template <scene_limits L, features F, std::uint32_t ColorBuffers = 1>
using frame_work_of =
    frame_work<L, F.format, ColorBuffers, setup_bytes<F>, vertex_bytes<F>, F.depth_test, keeps_records(F), F.wide_indices>;

// Renders animation frame `frame`: build_frame (vertex stage, bins),
// then each band top to bottom into `buffer`, calling flush(const
// band_view&) after each; flush returns false to end the frame there (the
// bands below are then not drawn). `memory` and `buffer` must be sized for
// the scene (capacity(limits_of(sc, buffer.lines))); the stages never write
// past them and count in `stats.dropped` what did not fit. Returns the
// frame's geometry (the polygons the vertex stage emitted, the passes of
// bands the pool could not hold at once).
template <features F, class Flush>
frame_geometry render_frame(const scene& sc, std::uint64_t frame, frame_memory& memory, const band_buffer& buffer,
                            Flush&& flush, frame_stats& stats) {
  frame_geometry geo = build_frame<F>(sc, frame, memory, buffer.lines, stats);
  const std::int32_t height = sc.out.height;
  const auto band_lines = static_cast<std::int32_t>(geo.band_lines);
  for (std::uint32_t b = 0; b < geo.band_count; ++b) {
    const std::int32_t y0 = static_cast<std::int32_t>(b) * band_lines;
    const std::int32_t lines = height - y0 < band_lines ? height - y0 : band_lines;
    void* color = buffer.color[buffer.count == 2 ? (b & 1u) : 0u];
    const auto stride = static_cast<std::int32_t>(buffer.stride);
    const band_target t{color, buffer.depth, sc.out.width, stride, y0, lines};
    render_band<F>(sc, memory, geo, b, t, stats);
    if (!flush(band_view{y0, lines, sc.out.width, stride, F.format, color})) break;
  }
  return geo;
}

}  // namespace scanshade::core
