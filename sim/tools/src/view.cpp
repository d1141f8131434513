// scanshade-sim view: the animation of a scene in a window, rendered frame by
// frame by the same fixed-point core (through frame_renderer) as `render`,
// with keys that change what the scene file says: shading mode, light
// direction, shininess, dither, pixel format, and the error map against the
// double-precision reference.
#include "view.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <numeric>
#include <string>

#include "scanshade/sim/frame_image.hpp"
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/reference.hpp"
#include "scanshade/sim/scene_desc.hpp"
#include "scanshade/sim/view_window.hpp"

namespace scanshade::sim {

namespace {

constexpr const char* key_help =
    "keys: m (or 0 scene, 1 flat, 2 gouraud, 3 phong) shading, space pause, . and , step a frame, "
    "arrows move the light, + and - shininess, e error map, d dither, p rgb565/rgb888, r reset, q quit";

constexpr double light_step_deg = 15.0;

// What the keys changed against the scene file.
struct view_state {
  int mode = -1;  // -1: each object's own shading, else a shading_mode
  int light_yaw = 0, light_pitch = 0;  // in light_step_deg
  int shininess_steps = 0;             // each multiplies by sqrt(2)
  bool dither = false;
  bool rgb888 = false;
  bool error_map = false;
};

glm::dvec3 turn(const glm::dvec3& v, double yaw_deg, double pitch_deg) {
  const double p = pitch_deg * M_PI / 180.0, y = yaw_deg * M_PI / 180.0;
  // about the world x axis, then about the world y axis
  const glm::dvec3 a{v.x, v.y * std::cos(p) - v.z * std::sin(p), v.y * std::sin(p) + v.z * std::cos(p)};
  return {a.x * std::cos(y) + a.z * std::sin(y), a.y, -a.x * std::sin(y) + a.z * std::cos(y)};
}

double shininess_factor(int steps) { return std::pow(2.0, steps / 2.0); }

scene_desc scene_for(const scene_desc& base, const view_state& st) {
  scene_desc s = base;
  if (st.mode >= 0) override_shading(s, static_cast<shading_mode>(st.mode));
  const double yaw = st.light_yaw * light_step_deg, pitch = st.light_pitch * light_step_deg;
  if (st.light_yaw != 0 || st.light_pitch != 0)
    for (light_desc& l : s.lights) {
      if (l.kind == light_kind::directional) l.direction = turn(l.direction, yaw, pitch);
      else l.position = turn(l.position, yaw, pitch);
    }
  if (st.shininess_steps != 0)
    for (material_desc& m : s.materials) m.shininess = std::clamp(m.shininess * shininess_factor(st.shininess_steps), 1.0, 10000.0);
  s.output.dither = st.dither;
  return s;
}

const char* mode_name(int mode) {
  switch (mode) {
    case static_cast<int>(shading_mode::flat): return "flat";
    case static_cast<int>(shading_mode::gouraud): return "gouraud";
    case static_cast<int>(shading_mode::phong): return "phong";
    default: return "scene";
  }
}

int mode_of(const std::string& name) {
  if (name == "flat") return static_cast<int>(shading_mode::flat);
  if (name == "gouraud") return static_cast<int>(shading_mode::gouraud);
  if (name == "phong") return static_cast<int>(shading_mode::phong);
  return -1;
}

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string title_of(const view_args& a, const view_state& st, std::uint64_t frame, double ms, bool paused) {
  char t[512];
  std::snprintf(t, sizeof t, "scanshade-sim view | %s | frame %llu | mode %s | %.3f ms/frame | %s%s | light %+d,%+d | shininess x%.2f%s%s",
                base_name(a.scene).c_str(), static_cast<unsigned long long>(frame), mode_name(st.mode), ms,
                st.rgb888 ? "rgb888" : "rgb565", st.rgb888 ? "" : st.dither ? " dither" : " no dither",
                static_cast<int>(st.light_yaw * light_step_deg), static_cast<int>(st.light_pitch * light_step_deg),
                shininess_factor(st.shininess_steps), paused ? " | paused" : "", st.error_map ? " | error map" : "");
  return t;
}

}  // namespace

CLI::App* add_view_command(CLI::App& app, view_args& a) {
  CLI::App* v = app.add_subcommand("view", std::string("show the scene's animation live in a window; ") + key_help);
  v->add_option("scene", a.scene, "scene file (TOML)")->required();
  v->add_option("--scale", a.scale, "window pixels per scene pixel (integer)")->check(CLI::Range(1, 16));
  v->add_option("--frame", a.first_frame, "start at animation frame N");
  v->add_flag("--paused", a.paused, "start paused (space plays)");
  v->add_option("--fps", a.fps, "animation frames per second while playing")->check(CLI::Range(1.0, 240.0));
  v->add_option("--mode", a.mode, "start with every object in this shading")->check(CLI::IsMember({"flat", "gouraud", "phong"}));
  return v;
}

int run_view(const view_args& a) {
  const scene_desc base = load_scene(a.scene);
  view_state st;
  st.dither = base.output.dither;
  st.mode = mode_of(a.mode);
  bool paused = a.paused;
  std::uint64_t frame = a.first_frame;

  view_window window("scanshade-sim view", base.output.width, base.output.height, a.scale);
  std::fprintf(stderr, "%s\n", key_help);

  using clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(1.0 / a.fps));
  auto next_tick = clock::now() + period;
  std::unique_ptr<frame_renderer> renderer;
  scene_desc current;
  std::deque<double> times;  // ms of the last renders, for the title
  rgb_image image;
  bool rebuild = true, redraw = true;
  for (;;) {
    if (rebuild) {
      current = scene_for(base, st);
      render_options opt;
      opt.format = st.rgb888 ? pixel_format::rgb888 : pixel_format::rgb565;
      renderer = std::make_unique<frame_renderer>(current, opt);
      times.clear();
      rebuild = false;
      redraw = true;
    }
    if (redraw) {
      image.width = renderer->width();
      image.height = renderer->height();
      image.rgb.assign(3 * static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height), 0);
      const auto t0 = clock::now();
      renderer->render(frame, [&](const band_view& b) { copy_band(b, image); });
      times.push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
      if (times.size() > 30) times.pop_front();
      if (st.error_map) window.show(error_map_image(compare_with_reference(current, numeric_config{}, frame)));
      else window.show(image);
      const double ms = std::accumulate(times.begin(), times.end(), 0.0) / static_cast<double>(times.size());
      window.set_title(title_of(a, st, frame, ms, paused));
      redraw = false;
    }
    const auto now = clock::now();
    int wait_ms = 250;
    if (!paused) wait_ms = next_tick > now ? static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(next_tick - now).count()) : 0;
    const view_window::input in = window.poll(wait_ms);
    if (in.quit) return 0;
    if (in.exposed) redraw = true;
    for (const std::string& k : in.keys) {
      view_state before = st;
      if (k == "q" || k == "escape") return 0;
      if (k == "m") st.mode = st.mode == static_cast<int>(shading_mode::phong) ? -1 : st.mode + 1;
      else if (k == "0") st.mode = -1;
      else if (k == "1") st.mode = static_cast<int>(shading_mode::flat);
      else if (k == "2") st.mode = static_cast<int>(shading_mode::gouraud);
      else if (k == "3") st.mode = static_cast<int>(shading_mode::phong);
      else if (k == "space") {
        paused = !paused;
        next_tick = clock::now() + period;
        redraw = true;
      } else if (k == "." || k == ",") {
        paused = true;
        if (k == ".") ++frame;
        else if (frame > 0) --frame;
        redraw = true;
      } else if (k == "left") --st.light_yaw;
      else if (k == "right") ++st.light_yaw;
      else if (k == "up") --st.light_pitch;
      else if (k == "down") ++st.light_pitch;
      else if (k == "=" || k == "+" || k == "keypad +") st.shininess_steps = std::min(st.shininess_steps + 1, 26);
      else if (k == "-" || k == "keypad -") st.shininess_steps = std::max(st.shininess_steps - 1, -26);
      else if (k == "e") {
        st.error_map = !st.error_map;
        redraw = true;
      } else if (k == "d") st.dither = !st.dither;
      else if (k == "p") st.rgb888 = !st.rgb888;
      else if (k == "r") st = view_state{-1, 0, 0, base.output.dither, false, st.error_map};
      if (before.mode != st.mode || before.light_yaw != st.light_yaw || before.light_pitch != st.light_pitch ||
          before.shininess_steps != st.shininess_steps || before.dither != st.dither || before.rgb888 != st.rgb888)
        rebuild = true;
    }
    if (!paused && clock::now() >= next_tick) {
      ++frame;
      next_tick += period;
      if (next_tick < clock::now()) next_tick = clock::now() + period;  // fell behind: do not race to catch up
      redraw = true;
    }
  }
}

}  // namespace scanshade::sim
