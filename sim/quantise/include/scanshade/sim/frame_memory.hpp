// The core's frame memory on a host: vectors of the sizes core::capacity
// gives for a scene's limits, and the band buffer (one or two colour buffers
// that alternate). The one sizing of the host tools (frame_renderer), the
// firmware (band_source) and the tests; a board declares a static
// core::frame_work of the same sizes instead.
#pragma once

#include <cstdint>
#include <vector>

#include "scanshade/core/band.hpp"
#include "scanshade/core/frame.hpp"
#include "scanshade/core/frame_driver.hpp"
#include "scanshade/core/setup.hpp"

namespace scanshade::sim {

class host_frame_memory {
 public:
  host_frame_memory(const core::scene_limits& limits, core::pixel_format format, std::uint32_t color_buffers = 1)
      : cap_(core::capacity(limits)),
        vertices_(cap_.vertices),
        screen_vertices_(cap_.screen_vertices),
        polygons_(cap_.polygons),
        refs_(cap_.refs),
        narrow_refs_(core::narrow_refs_fit(cap_) ? cap_.refs : 0),
        objects_(cap_.objects),
        setups_(cap_.setups),
        active_(cap_.active),
        slot_records_(cap_.setups),
        free_slots_(cap_.setups),
        bin_entries_(cap_.bin_entries),
        bin_starts_(cap_.bands + 1),
        depth_(cap_.band_pixels) {
    const std::uint32_t count = color_buffers == 2 ? 2 : 1;
    for (std::uint32_t i = 0; i < count; ++i) color_[i].resize((std::size_t{cap_.band_pixels} * core::pixel_bytes(format) + 1) / 2);
    mem_ = {vertices_.data(), cap_.vertices, screen_vertices_.data(), cap_.screen_vertices, polygons_.data(), cap_.polygons,
            refs_.data(), cap_.refs, objects_.data(), cap_.objects, setups_.data(), cap_.setups, active_.data(), slot_records_.data(), free_slots_.data(), bin_entries_.data(), cap_.bin_entries,
            bin_starts_.data(), cap_.bands};
    mem_.active_capacity = cap_.active;
    // (for a set without wide indices, where the scene has at most 2^16 polygons and 256 objects)
    if (core::narrow_refs_fit(cap_)) mem_.narrow_refs = narrow_refs_.data();
    buffer_ = {{color_[0].data(), color_[count - 1].data()}, count, depth_.data(), cap_.band_lines, limits.width};
  }
  host_frame_memory(const host_frame_memory&) = delete;
  host_frame_memory& operator=(const host_frame_memory&) = delete;

  const core::frame_capacity& capacity() const { return cap_; }
  core::frame_memory& memory() { return mem_; }
  const core::frame_memory& memory() const { return mem_; }
  const core::band_buffer& bands() const { return buffer_; }

 private:
  core::frame_capacity cap_;
  std::vector<core::transformed_vertex> vertices_;
  std::vector<core::screen_vertex> screen_vertices_;
  std::vector<core::polygon_record> polygons_;
  std::vector<core::polygon_ref> refs_;
  std::vector<core::narrow_ref> narrow_refs_;
  std::vector<core::object_frame> objects_;
  std::vector<core::polygon_setup> setups_;
  std::vector<core::active_polygon> active_;
  std::vector<core::polygon_record> slot_records_;
  std::vector<std::uint32_t> free_slots_, bin_entries_, bin_starts_;  // (wide entries: narrow ones fit in them)
  std::vector<std::uint16_t> depth_, color_[2];
  core::frame_memory mem_{};
  core::band_buffer buffer_{};
};

}  // namespace scanshade::sim
