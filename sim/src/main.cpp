// scanshade-sim: the desktop simulator's command line (see docs/tools.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scanshade/sim/frame_image.hpp"
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/png_io.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace fs = std::filesystem;
using namespace scanshade::sim;

namespace {

struct usage_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') { o += '\\'; o += c; }
    else if (static_cast<unsigned char>(c) < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); o += b; }
    else o += c;
  }
  return o;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct render_args {
  std::string scene;
  std::string out;
  std::string out_dir;
  std::uint64_t frames = 1;
  std::uint64_t first_frame = 0;
  std::string mode;
  std::string pixel_format_name = "rgb565";
  int band_lines = 0;
  bool json = false;
};

int run_render(const render_args& a) {
  scene_desc scene = load_scene(a.scene);
  if (!a.mode.empty()) {
    override_shading(scene, a.mode == "flat" ? shading_mode::flat : a.mode == "phong" ? shading_mode::phong : shading_mode::gouraud);
  }
  if (a.frames > 1 && a.out_dir.empty()) throw usage_error("--frames " + std::to_string(a.frames) + " needs --out-dir DIR");
  if (!a.out_dir.empty() && !fs::is_directory(a.out_dir)) throw usage_error("--out-dir " + a.out_dir + ": not a directory");
  render_options opt;
  opt.format = a.pixel_format_name == "rgb888" ? pixel_format::rgb888 : pixel_format::rgb565;
  opt.band_lines = a.band_lines;
  frame_renderer renderer(scene, opt);

  const bool progress = isatty(fileno(stderr)) && a.frames > 1;
  std::vector<double> ms;
  frame_stats first_stats{};
  rgb_image image;
  image.width = renderer.width();
  image.height = renderer.height();
  image.rgb.assign(3 * static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height), 0);
  const auto sink = [&](const band_view& b) { copy_band(b, image); };
  auto timed_render = [&](std::uint64_t frame, bool keep) {
    const auto t0 = std::chrono::steady_clock::now();
    const frame_stats st = renderer.render(frame, keep ? std::function<void(const band_view&)>(sink) : nullptr);
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    return st;
  };
  for (std::uint64_t i = 0; i < a.frames; ++i) {
    const std::uint64_t frame = a.first_frame + i;
    const frame_stats st = timed_render(frame, true);
    if (i == 0) first_stats = st;
    if (!a.out_dir.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "frame-%04llu.png", static_cast<unsigned long long>(i));
      write_png_rgb8((fs::path(a.out_dir) / name).string(), image.width, image.height, image.rgb.data());
    }
    if (i == 0 && !a.out.empty()) write_png_rgb8(a.out, image.width, image.height, image.rgb.data());
    if (progress) std::fprintf(stderr, "\rframe %llu/%llu", static_cast<unsigned long long>(i + 1), static_cast<unsigned long long>(a.frames));
  }
  if (progress) std::fprintf(stderr, "\n");
  if (a.frames == 1) {
    // time the frame again without the copy-out: the median of 15 renders (the first was a warm-up)
    ms.clear();
    for (int i = 0; i < 15; ++i) timed_render(a.first_frame, false);
  }
  if (a.json) {
    std::ostringstream o;
    o << "{\"scene\": \"" << json_escape(a.scene) << "\", \"width\": " << image.width << ", \"height\": " << image.height
      << ", \"frames\": " << a.frames << ", \"polygons\": " << first_stats.polygons
      << ", \"polygons_drawn\": " << first_stats.polygons_drawn << ", \"pixels_shaded\": " << first_stats.pixels_shaded
      << ", \"ms_per_frame\": " << median(ms) << "}";
    std::cout << o.str() << std::endl;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"scanshade-sim: render scenes with the fixed-point core on the desktop"};
  app.require_subcommand(1);
  render_args ra;
  CLI::App* render = app.add_subcommand("render", "render a scene with the fixed-point core");
  render->add_option("scene", ra.scene, "scene file (TOML)")->required();
  render->add_option("--out", ra.out, "the (first) frame as PNG");
  render->add_option("--frames", ra.frames, "number of animation frames")->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1000000}));
  render->add_option("--frame", ra.first_frame, "start at animation frame N (pose from N itself)");
  render->add_option("--out-dir", ra.out_dir, "directory for frame-0000.png ...");
  render->add_option("--mode", ra.mode, "override every object's shading")->check(CLI::IsMember({"flat", "gouraud", "phong"}));
  render->add_option("--pixel-format", ra.pixel_format_name, "rgb565 (default) or rgb888")->check(CLI::IsMember({"rgb565", "rgb888"}));
  render->add_option("--band-lines", ra.band_lines, "render in bands of N scan lines")->check(CLI::Range(1, 4096));
  render->add_flag("--json", ra.json, "print one JSON object on standard output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "error: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    if (*render) return run_render(ra);
  } catch (const input_error& e) {
    std::cerr << "error: " << e.message() << "\n";
    return 2;
  } catch (const usage_error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
