#include "scanshade/sim/frame_image.hpp"

#include <cstring>

#include "scanshade/core/pixel.hpp"

namespace scanshade::sim {

void copy_band(const band_view& band, rgb_image& image) {
  for (int row = 0; row < band.lines; ++row) {
    std::uint8_t* dst = image.rgb.data() + 3 * static_cast<std::size_t>((band.y0 + row) * image.width);
    if (band.format == pixel_format::rgb565) {
      const auto* src = static_cast<const std::uint16_t*>(band.pixels) + static_cast<std::size_t>(row * band.stride);
      for (int x = 0; x < band.width; ++x) core::unpack_rgb565(src[x], dst + 3 * x);
    } else {
      const auto* src = static_cast<const std::uint8_t*>(band.pixels) + 3 * static_cast<std::size_t>(row * band.stride);
      std::memcpy(dst, src, 3 * static_cast<std::size_t>(band.width));
    }
  }
}

rgb_image render_image(frame_renderer& renderer, std::uint64_t frame, frame_stats* stats) {
  rgb_image img;
  img.width = renderer.width();
  img.height = renderer.height();
  img.rgb.assign(3 * static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height), 0);
  const frame_stats st = renderer.render(frame, [&](const band_view& b) { copy_band(b, img); });
  if (stats) *stats = st;
  return img;
}

}  // namespace scanshade::sim
