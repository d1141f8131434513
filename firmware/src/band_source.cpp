#include "band_source.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fw_exit.hpp"
#include "scanshade/hal/test_pattern.hpp"
#if SCANSHADE_FW_HAVE_RENDER
#include "scanshade/core/frame_driver.hpp"
#include "scanshade/sim/feature_sets.hpp"
#include "scanshade/sim/frame_memory.hpp"
#include "scanshade/sim/quantise.hpp"
#include "scanshade/sim/scene_desc.hpp"
#endif

namespace scanshade::fw {

#if SCANSHADE_FW_HAVE_RENDER
namespace {

// The panel decides the picture size. Where its shape differs from the
// scene's [output], the scene's whole view stays in the picture: on a panel
// narrower than the scene the camera widens vertically so the horizontal
// extent is kept (a 320x120 scene on 240x240 shows all of its width and more
// above and below); on a wider one the vertical extent is kept and more is
// seen at the sides. A view that would need more than the 170 degrees a scene
// may have is clamped there, with a warning (the sides are then cut).
void fit_to_panel(sim::scene_desc& scene, int width, int height) {
  const double scene_aspect = static_cast<double>(scene.output.width) / scene.output.height;
  const double panel_aspect = static_cast<double>(width) / height;
  if (panel_aspect < scene_aspect) {
    const double widen = scene_aspect / panel_aspect;
    sim::camera_desc& cam = scene.camera;
    if (cam.projection == sim::projection_kind::orthographic) {
      cam.height_world *= widen;
    } else {
      constexpr double max_fov_deg = 170.0, deg = 3.14159265358979323846 / 180.0;
      const double fov = 2.0 * std::atan(std::tan(cam.fov_y_deg * deg / 2.0) * widen) / deg;
      if (fov > max_fov_deg)
        std::fprintf(stderr, "warning: %s: a %dx%d scene needs a %.1f degree view on the %dx%d panel; shown at %.0f degrees, "
                     "its sides cut off\n", scene.path.c_str(), scene.output.width, scene.output.height, fov, width,
                     height, max_fov_deg);
      cam.fov_y_deg = std::min(fov, max_fov_deg);
    }
  }
  scene.output.width = width;
  scene.output.height = height;
}

constexpr core::pixel_format wire = core::pixel_format::rgb565_be;

}  // namespace

// The quantised scene and the frame memory the core's capacity function asks
// for, with the instantiation the scene's features pick.
struct band_source::scene_state {
  explicit scene_state(const sim::scene_desc& d, std::uint32_t band_lines)
      : q(d), frame(core::limits_of(q.scene(), band_lines), wire, 2) {
    kind = sim::feature_sets::pick(q.needed_features(wire));
    using namespace sim::feature_sets;
    switch (kind) {
      case sim::feature_sets::kind::gouraud_dir_no_depth: run = &scene_state::draw<with(gouraud_directional_no_depth, wire)>; break;
      case sim::feature_sets::kind::phong_dir_no_depth: run = &scene_state::draw<with(phong_directional_no_depth, wire)>; break;
      case sim::feature_sets::kind::gouraud_dir: run = &scene_state::draw<with(gouraud_directional, wire)>; break;
      case sim::feature_sets::kind::phong_dir: run = &scene_state::draw<with(phong_directional, wire)>; break;
      case sim::feature_sets::kind::generic: run = &scene_state::draw<with(core::features{}, wire)>; break;
    }
  }
  template <core::features F>
  void draw(std::uint64_t frame_index, const sink_fn& sink) {
    core::frame_stats st{};
    core::render_frame<F>(q.scene(), frame_index, this->frame.memory(), this->frame.bands(), [&](const core::band_view& b) {
      return sink(b.y0, hal::pixel_view{static_cast<const std::uint16_t*>(b.pixels), b.width, b.lines, b.stride,
                                        hal::pixel_order::wire});
    }, st);
  }

  sim::quantised_scene q;
  sim::host_frame_memory frame;
  sim::feature_sets::kind kind = sim::feature_sets::kind::generic;
  void (scene_state::*run)(std::uint64_t, const sink_fn&) = nullptr;
};
#else
struct band_source::scene_state {};
#endif

band_source::band_source(const fw_config& cfg, int width, int height)
    : width_(width), height_(height), lines_(cfg.band_lines) {
  if (cfg.scene == "pattern") {
    for (auto& p : pattern_) p.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(std::min(lines_, height)));
    return;
  }
#if SCANSHADE_FW_HAVE_RENDER
  try {
    sim::scene_desc scene = sim::load_scene(cfg.scene);
    fit_to_panel(scene, width, height);
    scene_ = std::make_unique<scene_state>(scene, static_cast<std::uint32_t>(lines_));
  } catch (const sim::input_error& e) {
    throw exit_with{exit_bad_input, e.message()};
  }
#else
  throw exit_with{exit_bad_input, cfg.scene +
                                      ": this build has no renderer (scanshade_quantise); use "
                                      "scene = \"pattern\""};
#endif
}

band_source::~band_source() = default;

void band_source::render(std::uint64_t frame, const sink_fn& sink) {
#if SCANSHADE_FW_HAVE_RENDER
  if (scene_) {
    (scene_.get()->*(scene_->run))(frame, sink);
    return;
  }
#endif
  int b = 0;
  for (int y = 0; y < height_; y += lines_, ++b) {
    const int n = std::min(lines_, height_ - y);
    std::uint16_t* px = pattern_[b & 1].data();
    hal::test_pattern_band(px, y, n, width_, height_, frame);
    if (!sink(y, hal::pixel_view{px, width_, n, width_})) return;
  }
}

const char* band_source::instantiation() const {
#if SCANSHADE_FW_HAVE_RENDER
  if (scene_) return sim::feature_sets::name(scene_->kind);
#endif
  return "pattern";
}

}  // namespace scanshade::fw
