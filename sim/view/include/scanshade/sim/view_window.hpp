// A desktop window that shows 8-bit RGB frames scaled up by an integer
// factor (nearest neighbour, so every panel pixel is a scale x scale block),
// and reports the keys pressed in it. SDL2 underneath when the build found
// it; without SDL2 opening one fails with a message that says so.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "scanshade/sim/frame_image.hpp"

namespace scanshade::sim {

// No display, no video driver, or a build without SDL2: what to do is in the message.
struct view_unavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// True when this build has a window backend (SDL2).
bool view_window_built();

class view_window {
 public:
  // Opens a window of width*scale x height*scale pixels. Throws view_unavailable.
  view_window(const std::string& title, int width, int height, int scale);
  ~view_window();
  view_window(const view_window&) = delete;
  view_window& operator=(const view_window&) = delete;

  // Shows the image (the window takes the image's size times the scale).
  void show(const rgb_image& image);
  void set_title(const std::string& title);

  // What happened since the last call. Keys are named as SDL names them in
  // lower case ("m", "space", "left", "escape", "=", ...).
  struct input {
    std::vector<std::string> keys;
    bool quit = false;     // the window was closed
    bool exposed = false;  // the window system lost the picture: show it again
  };
  // Waits up to timeout_ms for the first event (0: does not wait).
  input poll(int timeout_ms);

  struct impl;

 private:
  impl* impl_ = nullptr;
};

}  // namespace scanshade::sim
