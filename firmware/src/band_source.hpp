// The picture source of scanshade-fw: a scene rendered by the core's frame
// driver (core/frame_driver.hpp) from the scene loader and the quantiser, in
// the panel's byte order (rgb565_be), or the bring-up test pattern. Bands are
// drawn into two buffers that alternate, so the band pipeline can send one
// while the next is drawn, with no copy in between.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "fw_config.hpp"
#include "scanshade/hal/dbi_bus.hpp"

namespace scanshade::fw {

class band_source {
 public:
  // One band: rows [y0, y0 + band.height); return false to end the frame.
  using sink_fn = std::function<bool(int y0, const hal::pixel_view& band)>;

  // Loads, fits to the panel and quantises the scene (exit_with 2 on bad input).
  band_source(const fw_config& cfg, int width, int height);
  ~band_source();
  band_source(const band_source&) = delete;
  band_source& operator=(const band_source&) = delete;

  // Draws animation frame `frame` band by band, top to bottom. A band's
  // pixels stay valid until the sink returns from the band after it (two
  // buffers), and the last band's until the next render.
  void render(std::uint64_t frame, const sink_fn& sink);
  // The core instantiation the scene runs on ("pattern" for the pattern).
  const char* instantiation() const;

  struct scene_state;

 private:
  int width_, height_, lines_;
  std::vector<std::uint16_t> pattern_[2];
  std::unique_ptr<scene_state> scene_;
};

}  // namespace scanshade::fw
