// view_window on SDL2: a window surface filled by a nearest-neighbour integer
// upscale, so a screenshot of the window is exactly the frame, scaled.
#include "scanshade/sim/view_window.hpp"

#include <SDL.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>

namespace scanshade::sim {

bool view_window_built() { return true; }

struct view_window::impl {
  SDL_Window* window = nullptr;
  int scale = 1;
  int width = 0, height = 0;  // of the window, in pixels
};

namespace {

std::string no_display_message(const char* what) {
  return std::string("window: ") + what + ": " + SDL_GetError() +
         " (is the display running? or use Xvfb: xvfb-run -a followed by the command)";
}

}  // namespace

view_window::view_window(const std::string& title, int width, int height, int scale) : impl_(new impl) {
  impl_->scale = std::max(1, scale);
  // SDL falls back to an invisible "offscreen" driver when there is no
  // display; a viewer must not, so the driver follows the environment unless
  // SDL_VIDEODRIVER names one.
  if (!std::getenv("SDL_VIDEODRIVER")) {
    const bool x11 = std::getenv("DISPLAY") && *std::getenv("DISPLAY");
    const bool wayland = std::getenv("WAYLAND_DISPLAY") && *std::getenv("WAYLAND_DISPLAY");
    if (!x11 && !wayland) {
      delete impl_;
      throw view_unavailable(
          "window: no display: neither DISPLAY nor WAYLAND_DISPLAY is set (run it on a desktop, or under "
          "Xvfb: xvfb-run -a followed by the command)");
    }
    SDL_SetHint(SDL_HINT_VIDEODRIVER, x11 ? "x11" : "wayland");
  }
  if (SDL_Init(SDL_INIT_VIDEO) != 0) {
    const std::string m = no_display_message("cannot start video");
    delete impl_;
    throw view_unavailable(m);
  }
  impl_->width = width * impl_->scale;
  impl_->height = height * impl_->scale;
  impl_->window = SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED,
                                   impl_->width, impl_->height, SDL_WINDOW_SHOWN);
  if (!impl_->window) {
    const std::string m = no_display_message("cannot open a window");
    SDL_Quit();
    delete impl_;
    throw view_unavailable(m);
  }
}

view_window::~view_window() {
  if (impl_->window) SDL_DestroyWindow(impl_->window);
  SDL_Quit();
  delete impl_;
}

void view_window::set_title(const std::string& title) { SDL_SetWindowTitle(impl_->window, title.c_str()); }

void view_window::show(const rgb_image& image) {
  const int s = impl_->scale;
  const int w = image.width * s, h = image.height * s;
  if (w != impl_->width || h != impl_->height) {
    SDL_SetWindowSize(impl_->window, w, h);
    impl_->width = w;
    impl_->height = h;
  }
  SDL_Surface* surface = SDL_GetWindowSurface(impl_->window);
  if (!surface) throw view_unavailable(no_display_message("no window surface"));
  // The scaled frame as RGB24, blitted (converted exactly) to the window's format.
  SDL_Surface* staging = SDL_CreateRGBSurfaceWithFormat(0, w, h, 24, SDL_PIXELFORMAT_RGB24);
  if (!staging) throw view_unavailable(no_display_message("no memory for the frame"));
  SDL_LockSurface(staging);
  auto* dst = static_cast<std::uint8_t*>(staging->pixels);
  for (int y = 0; y < h; ++y) {
    std::uint8_t* row = dst + static_cast<std::ptrdiff_t>(y) * staging->pitch;
    const std::uint8_t* src = image.rgb.data() + 3 * static_cast<std::size_t>(y / s) * static_cast<std::size_t>(image.width);
    for (int x = 0; x < w; ++x) std::memcpy(row + 3 * x, src + 3 * (x / s), 3);
  }
  SDL_UnlockSurface(staging);
  SDL_Rect full{0, 0, std::min(w, surface->w), std::min(h, surface->h)};
  SDL_BlitSurface(staging, &full, surface, &full);
  SDL_FreeSurface(staging);
  SDL_UpdateWindowSurface(impl_->window);
}

view_window::input view_window::poll(int timeout_ms) {
  input in;
  SDL_Event e;
  bool have = timeout_ms > 0 ? SDL_WaitEventTimeout(&e, timeout_ms) != 0 : SDL_PollEvent(&e) != 0;
  while (have) {
    if (e.type == SDL_QUIT) in.quit = true;
    if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_CLOSE) in.quit = true;
    if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_EXPOSED) in.exposed = true;
    if (e.type == SDL_KEYDOWN) {
      std::string name = SDL_GetKeyName(e.key.keysym.sym);
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (!name.empty()) in.keys.push_back(name);
    }
    have = SDL_PollEvent(&e) != 0;
  }
  return in;
}

}  // namespace scanshade::sim
