#include "display_window.hpp"

#include <cstdio>

#include "scanshade/core/pixel.hpp"

namespace scanshade::fw {

namespace {

sim::rgb_image glass_image(const sim::panel_sim& panel, int rotation) {
  sim::rgb_image im;
  const std::vector<std::uint16_t> v = panel.view_rgb565(rotation, im.width, im.height);
  im.rgb.resize(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i) core::unpack_rgb565(v[i], im.rgb.data() + 3 * i);
  return im;
}

}  // namespace

display_window::display_window(const sim::panel_sim& panel, int rotation, std::string label)
    : panel_(panel), rotation_(rotation), label_(std::move(label)), glass_(glass_image(panel, rotation)),
      window_("scanshade-fw window | " + label_, glass_.width, glass_.height, 1) {
  window_.show(glass_);
}

bool display_window::handle(const sim::view_window::input& in) {
  if (in.quit) return false;
  for (const std::string& k : in.keys)
    if (k == "q" || k == "escape") return false;
  if (in.exposed) window_.show(glass_);
  return true;
}

bool display_window::show_frame(std::uint64_t frame, double spi_ms, double render_ms) {
  glass_ = glass_image(panel_, rotation_);
  window_.show(glass_);
  char t[256];
  std::snprintf(t, sizeof t, "scanshade-fw window | %s | frame %llu | SPI %.3f ms/frame | render %.3f ms", label_.c_str(),
                static_cast<unsigned long long>(frame), spi_ms, render_ms);
  title_ = t;
  window_.set_title(title_);
  return handle(window_.poll(0));
}

void display_window::hold(const volatile std::sig_atomic_t& stop) {
  window_.set_title(title_ + " | done: close the window");
  while (!stop && handle(window_.poll(100))) {
  }
}

}  // namespace scanshade::fw
