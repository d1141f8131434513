// scanshade-sim view: the scene's animation live in a window (view.cpp).
#pragma once

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace scanshade::sim {

struct view_args {
  std::string scene;
  int scale = 2;
  std::uint64_t first_frame = 0;
  bool paused = false;
  double fps = 30.0;
  std::string mode;  // start in this shading mode instead of the scene's
};

CLI::App* add_view_command(CLI::App& app, view_args& a);
// Runs until the window is closed or q / Escape is pressed. Throws
// input_error for a bad scene, view_unavailable without a display.
int run_view(const view_args& a);

}  // namespace scanshade::sim
