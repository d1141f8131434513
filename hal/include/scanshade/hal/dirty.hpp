// Dirty mode: keep the previous frame and send only what changed, as spans
// (the changed columns of each row) or whole rows, merging neighbours where
// moving the window would cost more bytes than sending the gap.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "scanshade/hal/dbi_bus.hpp"
#include "scanshade/hal/panel.hpp"

namespace scanshade::hal {

enum class dirty_mode : std::uint8_t { off, rows, spans };
bool parse_dirty_mode(std::string_view name, dirty_mode& out);

// Bytes a window move costs: CASET + 4, RASET + 4, RAMWR, with the D/C
// changes: 5 transfers. `transfer_overhead` is a transfer's fixed cost
// (ioctl, CS) in byte times.
constexpr int window_cost_bytes(int transfer_overhead) { return 11 + 5 * transfer_overhead; }

class dirty_tracker {
 public:
  dirty_tracker(int width, int height, dirty_mode mode, int window_cost);

  // Plans the rectangles to send for a band of `band.height` rows starting
  // at y0, and records the band as the panel's new content. The first frame
  // (and mode off) sends the whole band.
  const std::vector<rect>& plan(int y0, const pixel_view& band);
  // Forget the panel's content (after init): the next frame is sent whole.
  void invalidate() { valid_ = false; }
  // Called after the last band of a frame.
  void end_frame() { valid_ = true; }

 private:
  int width_, height_;
  dirty_mode mode_;
  int window_cost_;
  bool valid_ = false;
  std::vector<std::uint16_t> previous_;
  std::vector<rect> rects_;
};

// A frame arrives as bands; each band is planned and flushed as
// CASET/RASET/RAMWR per rectangle.
class band_flusher {
 public:
  band_flusher(panel_device& panel, dirty_mode mode, int transfer_overhead = 8)
      : panel_(panel),
        tracker_(panel.width(), panel.height(), mode, window_cost_bytes(transfer_overhead)) {}

  // `band` holds band.height full-width rows starting at row y0.
  status band(int y0, const pixel_view& band);
  void end_frame() { tracker_.end_frame(); }
  void invalidate() { tracker_.invalidate(); }
  std::uint64_t rectangles() const { return rectangles_; }

 private:
  panel_device& panel_;
  dirty_tracker tracker_;
  std::uint64_t rectangles_ = 0;
};

}  // namespace scanshade::hal
