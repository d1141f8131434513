// view_window in a build without SDL2: opening one says how to get it.
#include "scanshade/sim/view_window.hpp"

namespace scanshade::sim {

bool view_window_built() { return false; }

struct view_window::impl {};

view_window::view_window(const std::string&, int, int, int) {
  throw view_unavailable(
      "window: this build has no window support (SDL2 was not found): install libsdl2-dev "
      "(scripts/deps.sh does), reconfigure and rebuild");
}

view_window::~view_window() = default;
void view_window::show(const rgb_image&) {}
void view_window::set_title(const std::string&) {}
view_window::input view_window::poll(int) { return {}; }

}  // namespace scanshade::sim
