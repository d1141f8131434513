#include "scanshade/sim/frame_renderer.hpp"

#include <vector>

#include "scanshade/core/render.hpp"
#include "scanshade/sim/quantise.hpp"

namespace scanshade::sim {

struct frame_renderer::impl {
  quantised_scene q;
  render_options options;
  std::vector<core::transformed_vertex> vertices;
  std::vector<core::screen_vertex> screen_vertices;
  std::vector<core::polygon_record> polygons;
  std::vector<std::uint32_t> bin_entries, bin_starts;
  std::vector<std::uint16_t> color565, depth;
  std::vector<std::uint8_t> color888;
  core::frame_memory mem{};
  int band_lines = 0;

  impl(const scene_desc& d, render_options o) : q(d), options(o) {
    const core::scene& s = q.scene();
    band_lines = o.band_lines <= 0 || o.band_lines > s.out.height ? s.out.height : o.band_lines;
    const auto bands = static_cast<std::uint32_t>((s.out.height + band_lines - 1) / band_lines);
    vertices.resize(std::max<std::uint32_t>(1, q.max_mesh_vertices()));
    screen_vertices.resize(q.total_face_vertices());
    polygons.resize(std::max<std::uint32_t>(1, q.total_polygons()));
    bin_entries.resize(static_cast<std::size_t>(polygons.size()) * bands);
    bin_starts.resize(bands + 1);
    const auto pixels = static_cast<std::size_t>(s.out.width) * static_cast<std::size_t>(band_lines);
    depth.resize(pixels);
    if (o.format == pixel_format::rgb565) color565.resize(pixels);
    else color888.resize(3 * pixels);
    mem = {vertices.data(), static_cast<std::uint32_t>(vertices.size()),
           screen_vertices.data(), static_cast<std::uint32_t>(screen_vertices.size()),
           polygons.data(), static_cast<std::uint32_t>(polygons.size()),
           bin_entries.data(), static_cast<std::uint32_t>(bin_entries.size()),
           bin_starts.data(), bands};
  }

  template <core::features F>
  frame_stats run(std::uint64_t frame, const std::function<void(const band_view&)>& sink) {
    const core::scene& s = q.scene();
    core::frame_stats st{};
    const core::frame_geometry geo = core::build_frame<F>(s, frame, mem, static_cast<std::uint32_t>(band_lines), st);
    void* color = F.format == core::pixel_format::rgb565 ? static_cast<void*>(color565.data()) : static_cast<void*>(color888.data());
    for (std::uint32_t b = 0; b < geo.band_count; ++b) {
      const int y0 = static_cast<int>(b) * band_lines;
      const int lines = std::min(band_lines, s.out.height - y0);
      const core::band_target t{color, depth.data(), s.out.width, s.out.width, y0, lines};
      core::render_band<F>(s, mem, geo, b, t, st);
      if (sink) sink(band_view{y0, lines, s.out.width, options.format, color});
    }
    return {st.polygons, st.polygons_drawn, st.pixels_shaded};
  }
};

frame_renderer::frame_renderer(const scene_desc& scene, render_options options)
    : impl_(std::make_unique<impl>(scene, options)) {}
frame_renderer::~frame_renderer() = default;
int frame_renderer::width() const { return impl_->q.scene().out.width; }
int frame_renderer::height() const { return impl_->q.scene().out.height; }

frame_stats frame_renderer::render(std::uint64_t frame, const std::function<void(const band_view&)>& sink) {
  if (impl_->options.format == pixel_format::rgb565) return impl_->run<core::generic_rgb565>(frame, sink);
  return impl_->run<core::generic_rgb888>(frame, sink);
}

}  // namespace scanshade::sim
