#include "scanshade/sim/frame_renderer.hpp"

#include <stdexcept>
#include <string>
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
  std::vector<core::polygon_setup> setups;
  std::vector<std::uint32_t> bin_entries, bin_starts;
  std::vector<std::uint16_t> color565, depth;
  std::vector<std::uint8_t> color888;
  core::frame_memory mem{};
  int band_lines = 0;

  core::frame_geometry geo{};
  const char* name = "generic";
  frame_stats (impl::*run_fn)(std::uint64_t, const std::function<void(const band_view&)>&) = nullptr;

  impl(const scene_desc& d, render_options o) : q(d, quantise_options{o.numeric.specular_table, o.numeric.phong_tolerance}), options(o) {
    const core::scene& s = q.scene();
    band_lines = o.band_lines <= 0 || o.band_lines > s.out.height ? s.out.height : o.band_lines;
    const std::uint32_t bands = frame_capacity::bands(s.out.height, band_lines);
    const frame_capacity cap = q.capacity();
    vertices.resize(cap.vertices);
    screen_vertices.resize(cap.screen_vertices);
    polygons.resize(cap.polygons);
    setups.resize(polygons.size());
    bin_entries.resize(cap.bin_entries(bands));
    bin_starts.resize(bands + 1);
    const auto pixels = static_cast<std::size_t>(s.out.width) * static_cast<std::size_t>(band_lines);
    depth.resize(pixels);
    if (o.format == pixel_format::rgb565) color565.resize(pixels);
    else color888.resize(3 * pixels);
    mem = {vertices.data(), static_cast<std::uint32_t>(vertices.size()),
           screen_vertices.data(), static_cast<std::uint32_t>(screen_vertices.size()),
           polygons.data(), static_cast<std::uint32_t>(polygons.size()), setups.data(),
           bin_entries.data(), static_cast<std::uint32_t>(bin_entries.size()),
           bin_starts.data(), bands};
  }

  template <core::features F>
  frame_stats run(std::uint64_t frame, const std::function<void(const band_view&)>& sink) {
    const core::scene& s = q.scene();
    core::frame_stats st{};
    geo = core::build_frame<F>(s, frame, mem, static_cast<std::uint32_t>(band_lines), st);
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

namespace {

// Features with a numeric configuration and format applied.
constexpr core::features with(core::features f, core::pixel_format fmt, int span_bits, int newton) {
  f.format = fmt;
  if (fmt == core::pixel_format::rgb888) f.dither = false;
  f.span_bits = span_bits;
  f.renormalise_newton = newton;
  return f;
}

// Built-in specialised feature sets: a scene whose needs fit one of these
// runs code with everything else compiled out.
constexpr core::features gouraud_directional = [] {
  core::features f;
  f.flat = f.phong = false;
  f.blinn = false;
  f.point = false;
  f.local_viewer = false;
  f.dither = false;
  f.screen_polygons = false;
  f.fast_phong = false;
  return f;
}();
constexpr core::features phong_directional = [] {
  core::features f;
  f.flat = f.gouraud = false;
  f.point = false;
  f.local_viewer = false;
  f.dither = false;
  f.screen_polygons = false;
  return f;
}();

constexpr bool covers(const core::features& have, const core::features& need) {
  auto ok = [](bool h, bool n) { return h || !n; };
  return ok(have.flat, need.flat) && ok(have.gouraud, need.gouraud) && ok(have.phong, need.phong) &&
         ok(have.specular, need.specular) && ok(have.blinn, need.blinn) && ok(have.phong_specular, need.phong_specular) &&
         ok(have.directional, need.directional) && ok(have.point, need.point) && ok(have.local_viewer, need.local_viewer) &&
         ok(have.color, need.color) && ok(have.depth_test, need.depth_test) && ok(have.dither, need.dither) &&
         ok(have.screen_polygons, need.screen_polygons) && ok(have.clipping, need.clipping) &&
         ok(have.two_sided, need.two_sided) && ok(have.non_uniform_scale, need.non_uniform_scale) &&
         have.polygon_vertices >= need.polygon_vertices && ok(have.fast_phong, need.fast_phong) && have.format == need.format;
}

using run_ptr = frame_stats (frame_renderer::impl::*)(std::uint64_t, const std::function<void(const band_view&)>&);

// The instantiation for set F, which must cover the scene's needs: the core
// compiles no code for what F excludes and drops such polygons (counting
// them in frame_stats::dropped), so pairing them would lose pixels silently.
template <core::features F>
run_ptr instantiation(const core::features& need, const char* label, const char*& name) {
  if (!covers(F, need))
    throw std::logic_error(std::string("internal error: feature set ") + label + " does not cover the scene's features");
  name = label;
  return &frame_renderer::impl::run<F>;
}

template <core::pixel_format Fmt, int SpanBits, int Newton>
run_ptr pick(const core::features& need, bool specialise, const char*& name) {
  constexpr core::features g = with(core::features{}, Fmt, SpanBits, Newton);
  constexpr core::features gd = with(gouraud_directional, Fmt, SpanBits, Newton);
  constexpr core::features pd = with(phong_directional, Fmt, SpanBits, Newton);
  if (specialise && covers(gd, need)) return instantiation<gd>(need, "gouraud-directional", name);
  if (specialise && covers(pd, need)) return instantiation<pd>(need, "phong-directional", name);
  return instantiation<g>(need, "generic", name);
}

template <core::pixel_format Fmt>
run_ptr pick_numeric(const numeric_config& n, const core::features& need, bool specialise, const char*& name) {
  if (n.newton_steps == 2) {
    switch (n.span_bits) {
      case 8: return pick<Fmt, 8, 2>(need, specialise, name);
      case 12: return pick<Fmt, 12, 2>(need, specialise, name);
      case 16: return pick<Fmt, 16, 2>(need, specialise, name);
      case 20: return pick<Fmt, 20, 2>(need, specialise, name);
      default: break;
    }
  } else if (n.span_bits == 16) {
    if (n.newton_steps == 0) return pick<Fmt, 16, 0>(need, specialise, name);
    if (n.newton_steps == 1) return pick<Fmt, 16, 1>(need, specialise, name);
  }
  throw std::invalid_argument("numeric configuration not built in: span_bits 8/12/16/20 with 2 Newton steps, "
                              "or span_bits 16 with 0/1/2 Newton steps");
}

}  // namespace

frame_renderer::frame_renderer(const scene_desc& scene, render_options options)
    : impl_(std::make_unique<impl>(scene, options)) {
  const core::pixel_format fmt = options.format == pixel_format::rgb565 ? core::pixel_format::rgb565 : core::pixel_format::rgb888;
  const core::features need = impl_->q.needed_features(fmt);
  impl_->run_fn = fmt == core::pixel_format::rgb565
                      ? pick_numeric<core::pixel_format::rgb565>(options.numeric, need, options.specialise, impl_->name)
                      : pick_numeric<core::pixel_format::rgb888>(options.numeric, need, options.specialise, impl_->name);
}
frame_renderer::~frame_renderer() = default;
int frame_renderer::width() const { return impl_->q.scene().out.width; }
int frame_renderer::height() const { return impl_->q.scene().out.height; }

frame_stats frame_renderer::render(std::uint64_t frame, const std::function<void(const band_view&)>& sink) {
  return (impl_.get()->*(impl_->run_fn))(frame, sink);
}

frame_geometry_view frame_renderer::last_geometry() const {
  return {&impl_->q.scene(), impl_->polygons.data(), impl_->geo.polygon_count, impl_->screen_vertices.data()};
}

const char* frame_renderer::instantiation() const { return impl_->name; }

}  // namespace scanshade::sim
