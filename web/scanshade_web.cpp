// The web page's entry: the built-in scene of web/web-sphere.toml, made in
// code with the page's slider values (no TOML or OBJ loader in the browser),
// rendered by the same host facade and fixed-point core as scanshade-sim, and
// handed to JavaScript as RGBA pixels: RGB565 expanded exactly as the
// simulator's PNG files are (frame_image.cpp), so the canvases can be
// compared with them pixel for pixel.
#include <emscripten/emscripten.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "scanshade/sim/frame_image.hpp"
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/mesh_build.hpp"
#include "scanshade/sim/primitives.hpp"
#include "scanshade/sim/reference.hpp"
#include "scanshade/sim/scene_desc.hpp"

using namespace scanshade::sim;

namespace {

struct page_settings {
  double light_x = -1.0, light_y = -1.0;  // direction = (x, y, -1), as in the TOML
  double shininess = 32.0;
  int segments = 16;                      // rings = segments / 2
};

// web/web-sphere.toml with the sliders' values.
scene_desc web_scene(const page_settings& p, shading_mode mode) {
  scene_desc s;
  s.path = "web-sphere (built in)";
  s.output.width = 160;
  s.output.height = 160;
  s.output.background = {16, 16, 24};
  s.camera.eye = {0.0, 0.0, 4.0};
  s.camera.fov_y_deg = 40.0;
  s.ambient = {0.2, 0.2, 0.2};
  light_desc light;
  light.kind = light_kind::directional;
  light.direction = {p.light_x, p.light_y, -1.0};
  light.intensity = {1.0, 1.0, 1.0};
  s.lights.push_back(light);
  material_desc m;
  m.name = "plastic";
  m.color = {220.0, 120.0, 60.0};
  m.ka = 0.3;
  m.kd = 0.7;
  m.ks = 0.6;
  m.shininess = p.shininess;
  m.specular = specular_model::phong;
  s.materials.push_back(m);
  object_desc o;
  sphere_params sp;
  sp.segments = p.segments;
  sp.rings = p.segments / 2;
  o.mesh = build_mesh(make_sphere(sp), mesh_build_options{});
  o.material = 0;
  o.shading = mode;
  o.spin_deg_per_frame = {0.0, 2.0, 0.0};
  o.source = s.path;
  s.objects.push_back(std::move(o));
  return s;
}

struct canvas_state {
  scene_desc scene;
  std::unique_ptr<frame_renderer> renderer;
};

page_settings settings;
canvas_state canvases[3];
std::vector<std::uint8_t> rgba;
int rgba_width = 0, rgba_height = 0;

void to_rgba(const rgb_image& im) {
  rgba_width = im.width;
  rgba_height = im.height;
  rgba.resize(4 * static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height));
  for (std::size_t i = 0, n = rgba.size() / 4; i < n; ++i) {
    rgba[4 * i] = im.rgb[3 * i];
    rgba[4 * i + 1] = im.rgb[3 * i + 1];
    rgba[4 * i + 2] = im.rgb[3 * i + 2];
    rgba[4 * i + 3] = 255;
  }
}

}  // namespace

extern "C" {

// Rebuilds the three scenes (flat, Gouraud, Phong) for new slider values.
EMSCRIPTEN_KEEPALIVE void scanshade_configure(double light_x, double light_y, double shininess, int segments) {
  settings = {light_x, light_y, shininess, segments < 4 ? 4 : segments > 128 ? 128 : segments};  // rings >= 2
  for (int i = 0; i < 3; ++i) {
    canvases[i].renderer.reset();
    canvases[i].scene = web_scene(settings, static_cast<shading_mode>(i));
    canvases[i].renderer = std::make_unique<frame_renderer>(canvases[i].scene, render_options{});
  }
}

// Renders frame `frame` of canvas `mode` (0 flat, 1 Gouraud, 2 Phong) into
// the RGBA buffer, or its error map against the double-precision reference.
// Returns the milliseconds the core's render took (not the copy-out).
EMSCRIPTEN_KEEPALIVE double scanshade_render(int mode, double frame, int error_map) {
  canvas_state& c = canvases[mode < 0 ? 0 : mode > 2 ? 2 : mode];
  const auto n = static_cast<std::uint64_t>(frame);
  rgb_image im;
  im.width = c.renderer->width();
  im.height = c.renderer->height();
  im.rgb.assign(3 * static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height), 0);
  const double t0 = emscripten_get_now();
  c.renderer->render(n, [&](const band_view& b) { copy_band(b, im); });
  const double ms = emscripten_get_now() - t0;
  if (error_map) to_rgba(error_map_image(compare_with_reference(c.scene, numeric_config{}, n)));
  else to_rgba(im);
  return ms;
}

EMSCRIPTEN_KEEPALIVE const std::uint8_t* scanshade_pixels() { return rgba.data(); }
EMSCRIPTEN_KEEPALIVE int scanshade_width() { return rgba_width; }
EMSCRIPTEN_KEEPALIVE int scanshade_height() { return rgba_height; }

}  // extern "C"
