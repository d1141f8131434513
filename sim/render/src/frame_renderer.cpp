#include "scanshade/sim/frame_renderer.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "scanshade/core/frame_driver.hpp"
#include "scanshade/sim/feature_sets.hpp"
#include "scanshade/sim/frame_memory.hpp"
#include "scanshade/sim/quantise.hpp"

namespace scanshade::sim {

struct frame_renderer::impl {
  quantised_scene q;
  render_options options;
  host_frame_memory frame;

  core::frame_geometry geo{};
  const char* name = "generic";
  frame_stats (impl::*run_fn)(std::uint64_t, const std::function<void(const band_view&)>&) = nullptr;
  // the last frame's polygon records, derived when they are asked for
  // (last_geometry): the core keeps only a polygon_ref for most of them
  void (impl::*records_fn)() = nullptr;
  std::vector<core::polygon_record> records;

  // Memory of the sizes the core's capacity function gives for this scene.
  impl(const scene_desc& d, render_options o)
      : q(d, quantise_options{o.numeric.specular_table, o.numeric.phong_tolerance}),
        options(o),
        frame(core::limits_of(q.scene(), o.band_lines <= 0 ? 0u : static_cast<std::uint32_t>(o.band_lines)), o.format) {}

  template <core::features F>
  frame_stats run(std::uint64_t frame_index, const std::function<void(const band_view&)>& sink) {
    core::frame_stats st{};
    geo = core::render_frame<F>(q.scene(), frame_index, frame.memory(), frame.bands(), [&](const band_view& b) {
      if (sink) sink(b);
      return true;
    }, st);
    records_fn = &impl::derive_records<F>;
    return {st.polygons, st.polygons_drawn, st.pixels_shaded, geo.most_active, geo.most_kept};
  }
  template <core::features F>
  void derive_records() {
    static_assert(!core::compact_vertices(F), "last_geometry hands out full transformed vertices");
    records.clear();
    const core::frame_memory& m = frame.memory();
    for (std::uint32_t i = 0; i < geo.polygon_count; ++i) records.push_back(core::record_of<F>(q.scene(), m, i));
  }
};

namespace {

using feature_sets::covers;
using feature_sets::with;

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
  constexpr core::features gd = with(feature_sets::gouraud_directional, Fmt, SpanBits, Newton);
  constexpr core::features pd = with(feature_sets::phong_directional, Fmt, SpanBits, Newton);
  // without the depth test in the default numeric configuration only (the
  // others draw such a scene with it: the same pixels)
  if constexpr (SpanBits == 16 && Newton == 2) {
    constexpr core::features gn = with(feature_sets::gouraud_directional_no_depth, Fmt, SpanBits, Newton);
    constexpr core::features pn = with(feature_sets::phong_directional_no_depth, Fmt, SpanBits, Newton);
    if (specialise && covers(gn, need)) return instantiation<gn>(need, "gouraud-directional-no-depth", name);
    if (specialise && covers(pn, need)) return instantiation<pn>(need, "phong-directional-no-depth", name);
  }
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
  if (options.format == pixel_format::rgb565_be)
    throw std::invalid_argument("frame_renderer renders rgb565 (host order) or rgb888; rgb565_be through core::render_frame");
  const core::pixel_format fmt = options.format;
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
  const core::frame_memory& m = impl_->frame.memory();
  impl_->records.clear();
  if (impl_->records_fn != nullptr) (impl_.get()->*(impl_->records_fn))();
  // (the facade's sets keep full transformed vertices: they may clip)
  return {&impl_->q.scene(), impl_->records.data(), static_cast<std::uint32_t>(impl_->records.size()), m.screen_vertices,
          static_cast<const core::transformed_vertex*>(m.vertices)};
}

const char* frame_renderer::instantiation() const { return impl_->name; }

}  // namespace scanshade::sim
