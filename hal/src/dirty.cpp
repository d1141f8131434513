#include "scanshade/hal/dirty.hpp"

#include <algorithm>
#include <cstring>

namespace scanshade::hal {

bool parse_dirty_mode(std::string_view name, dirty_mode& out) {
  if (name == "off") out = dirty_mode::off;
  else if (name == "rows") out = dirty_mode::rows;
  else if (name == "spans") out = dirty_mode::spans;
  else return false;
  return true;
}

dirty_tracker::dirty_tracker(int width, int height, dirty_mode mode, int window_cost)
    : width_(width), height_(height), mode_(mode), window_cost_(window_cost),
      previous_(mode == dirty_mode::off ? 0 : static_cast<std::size_t>(width) * height) {
  rects_.reserve(static_cast<std::size_t>(height) + 1);
}

const std::vector<rect>& dirty_tracker::plan(int y0, const pixel_view& band) {
  rects_.clear();
  const int lines = band.height;
  if (mode_ == dirty_mode::off || !valid_) {
    rects_.push_back({0, y0, width_, lines});
  } else {
    bool open = false;
    rect cur{};
    int last_changed = 0;  // last row of `cur` that had a change
    for (int r = 0; r < lines; ++r) {
      const std::uint16_t* now = band.row(r);
      const std::uint16_t* was = previous_.data() + static_cast<std::ptrdiff_t>(y0 + r) * width_;
      int a = 0, b = width_ - 1;
      while (a < width_ && now[a] == was[a]) ++a;
      if (a == width_) continue;  // row unchanged
      while (now[b] == was[b]) --b;
      if (mode_ == dirty_mode::rows) {
        a = 0;
        b = width_ - 1;
      }
      const int y = y0 + r;
      if (open) {
        // Extending sends the unchanged pixels of the union; a new window costs window_cost_.
        const int ux0 = std::min(cur.x, a), ux1 = std::max(cur.x + cur.w - 1, b);
        const long extended = static_cast<long>(ux1 - ux0 + 1) * (y - cur.y + 1);
        const long separate = static_cast<long>(cur.w) * (last_changed - cur.y + 1) + (b - a + 1);
        if ((extended - separate) * 2 <= window_cost_) {
          cur.x = ux0;
          cur.w = ux1 - ux0 + 1;
          cur.h = y - cur.y + 1;
          last_changed = y;
          continue;
        }
        cur.h = last_changed - cur.y + 1;
        rects_.push_back(cur);
      }
      cur = {a, y, b - a + 1, 1};
      last_changed = y;
      open = true;
    }
    if (open) {
      cur.h = last_changed - cur.y + 1;
      rects_.push_back(cur);
    }
  }
  if (mode_ != dirty_mode::off)
    for (int r = 0; r < lines; ++r)
      std::memcpy(previous_.data() + static_cast<std::ptrdiff_t>(y0 + r) * width_, band.row(r),
                  static_cast<std::size_t>(width_) * sizeof(std::uint16_t));
  return rects_;
}

status band_flusher::band(int y0, const pixel_view& band) {
  for (const rect& r : tracker_.plan(y0, band)) {
    const pixel_view part{band.row(r.y - y0) + r.x, r.w, r.h, band.stride, band.order};
    if (status s = panel_.flush(r, part); !s) return s;
    ++rectangles_;
  }
  return {};
}

}  // namespace scanshade::hal
