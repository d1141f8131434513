// The host-side facade over the fixed-point core: owns the quantised scene and
// the per-frame work memory, renders a frame in bands and hands each band to a
// sink (a PNG writer, the panel driver's flush, the simulated panel).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "scanshade/core/band.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace scanshade::sim {

// The core's formats; the facade renders rgb565 (host order) and rgb888.
using pixel_format = core::pixel_format;

// The numeric configuration of the core (what the error-against-run-time
// report varies). Defaults are the shipped configuration.
struct numeric_config {
  int span_bits = 16;                 // fraction bits of intensities along spans: 8, 12, 16 or 20
  int newton_steps = 2;               // Newton steps of the per-pixel 1/sqrt: 0, 1 or 2
  std::uint32_t specular_table = 1024;  // entries of the specular power table
  double phong_tolerance = -1.0;        // fast Phong tolerance in LSB (0: exact Phong); < 0: the scene's [render] setting
  bool operator==(const numeric_config&) const = default;
};

struct render_options {
  pixel_format format = pixel_format::rgb565;
  int band_lines = 0;  // 0: the whole frame in one band
  numeric_config numeric{};
  bool specialise = true;  // use an instantiation with only the features the scene needs, when one is built in
};

// One band of finished pixels (core/band.hpp): for rgb565 uint16_t values
// in host order (R in bits 15..11), for rgb888 3 bytes per pixel, R first;
// rows `stride` pixels apart. The memory is valid only during the call.
using band_view = core::band_view;

struct frame_stats {
  std::uint32_t polygons = 0;        // polygons in the scene
  std::uint32_t polygons_drawn = 0;  // after culling and clipping, with at least one pixel
  std::uint64_t pixels_shaded = 0;   // pixels that passed the depth test and were written
  // in the render's bands: the most polygons crossing one band, and the most
  // of them that kept a set-up at once (crossing into a later band): the
  // active list and the kept set-ups a board needs for this frame
  // (core::scene_limits::active_polygons, kept_setups; docs/mcu.md)
  std::uint32_t most_active = 0;
  std::uint32_t most_kept = 0;
};

}  // namespace scanshade::sim
namespace scanshade::core {
struct scene;
struct polygon_record;
struct screen_vertex;
struct transformed_vertex;
}  // namespace scanshade::core
namespace scanshade::sim {

// What the vertex stage produced for the last rendered frame: the snapped
// polygons the references and tests read (valid until the next render).
struct frame_geometry_view {
  const core::scene* scene = nullptr;
  const core::polygon_record* polygons = nullptr;
  std::uint32_t polygon_count = 0;
  const core::screen_vertex* vertices = nullptr;
  // a record's corners: core::corners_of(record, vertices, transformed)
  const core::transformed_vertex* transformed = nullptr;
};

class frame_renderer {
 public:
  frame_renderer(const scene_desc& scene, render_options options);
  ~frame_renderer();
  frame_renderer(const frame_renderer&) = delete;
  frame_renderer& operator=(const frame_renderer&) = delete;

  int width() const;
  int height() const;

  // Renders animation frame `frame` (its pose computed from the number alone)
  // and calls `sink` once per band, top to bottom.
  frame_stats render(std::uint64_t frame, const std::function<void(const band_view&)>& sink);

  frame_geometry_view last_geometry() const;
  // Name of the core instantiation in use ("generic" or a specialised one).
  const char* instantiation() const;

  struct impl;

 private:
  std::unique_ptr<impl> impl_;
};

}  // namespace scanshade::sim
