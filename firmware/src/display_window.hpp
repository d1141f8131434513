// scanshade-fw --display window: what the simulated panel's glass shows
// (after the DBI decode, with the module's margins, mounting, colour order
// and inversion, seen in the configured rotation) in a desktop window at the
// panel's size, with the SPI time of each frame in the title.
#pragma once

#include <csignal>
#include <cstdint>
#include <string>

#include "scanshade/sim/panel_sim.hpp"
#include "scanshade/sim/view_window.hpp"

namespace scanshade::fw {

class display_window {
 public:
  // Throws sim::view_unavailable (no display, or no SDL2 in this build).
  display_window(const sim::panel_sim& panel, int rotation, std::string label);

  // Shows the glass after frame `frame`; false once the window was closed
  // (or q / Escape pressed in it).
  bool show_frame(std::uint64_t frame, double spi_ms, double render_ms);
  // After the last frame: keeps the picture up until the window is closed
  // or `stop` is set (by a signal).
  void hold(const volatile std::sig_atomic_t& stop);

 private:
  bool handle(const sim::view_window::input& in);
  const sim::panel_sim& panel_;
  int rotation_;
  std::string label_;
  sim::rgb_image glass_;
  sim::view_window window_;
  std::string title_;
};

}  // namespace scanshade::fw
