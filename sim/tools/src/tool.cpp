// scanshade-sim's render and report commands (docs/tools.md).
#include "scanshade/sim/tool.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <sstream>
#include <system_error>
#include <unistd.h>

#include "scanshade/sim/frame_image.hpp"
#include "scanshade/sim/measure.hpp"
#include "scanshade/sim/png_io.hpp"
#include "scanshade/sim/reference.hpp"
#include "scanshade/sim/report.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace fs = std::filesystem;

namespace scanshade::sim {

namespace {

// Timed renders of the one frame for `ms_per_frame` when --json asks for it
// and --repeat does not say how many.
constexpr int default_timed_renders = 15;

// ---- --reference and --error-map (issue 3) ---------------------------------

// The core's rgb888 intensities of the first frame against the double-precision
// references (whatever --pixel-format says: the comparison is made before any
// packing to RGB565), and the error map when asked for.
std::optional<reference_comparison> run_reference(const scene_desc& scene, const render_args& a,
                                                  render_outcome& done) {
  if (!a.reference && a.error_map.empty()) return std::nullopt;
  reference_comparison c = compare_with_reference(scene, a.numeric, a.first_frame, a.band_lines);
  if (!a.error_map.empty()) {
    const rgb_image map = error_map_image(c);
    write_png_rgb8(a.error_map, map.width, map.height, map.rgb.data());
    done.written.push_back(a.error_map);
  }
  return c;
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream o;
  o << v;
  return o.str();
}

// The `reference` member of the render JSON (tools.md), with the model error
// against true per-pixel Phong as extra keys.
std::string reference_json(const reference_comparison& c) {
  std::ostringstream o;
  o << ", \"reference\": {\"max_abs_err\": " << json_number(c.same_model.max_abs_err)
    << ", \"rmse\": " << json_number(c.same_model.rmse) << ", \"psnr_db\": " << json_number(c.same_model.psnr_db)
    << ", \"coverage_mismatch\": " << c.same_model.coverage_mismatch
    << ", \"compared_pixels\": " << c.same_model.compared_pixels
    << ", \"model_max_abs_err\": " << json_number(c.model.max_abs_err) << ", \"model_rmse\": " << json_number(c.model.rmse)
    << ", \"compared_format\": \"rgb888\"}";
  return o.str();
}

void print_reference_summary(const reference_comparison& c, std::ostream& out) {
  char line[512];
  std::snprintf(line, sizeof line,
                "reference: max_abs_err %.4f LSB, rmse %.4f LSB, psnr %.2f dB, coverage_mismatch %llu; "
                "model (vs per-pixel Phong): max_abs_err %.4f, rmse %.4f\n",
                c.same_model.max_abs_err, c.same_model.rmse, c.same_model.psnr_db,
                static_cast<unsigned long long>(c.same_model.coverage_mismatch), c.model.max_abs_err, c.model.rmse);
  out << line;
}

// DIR and its parents, as scanshade-fw does; an existing file of that name is bad input.
void make_out_dir(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw usage_error("--out-dir " + dir + ": not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw usage_error("--out-dir " + dir + ": cannot be created: " + ec.message());
}

}  // namespace

render_outcome run_render(const render_args& a, std::ostream& out) {
  scene_desc scene = load_scene(a.scene);
  if (!a.mode.empty()) {
    override_shading(scene, a.mode == "flat" ? shading_mode::flat : a.mode == "phong" ? shading_mode::phong : shading_mode::gouraud);
  }
  if (a.frames > 1 && a.out_dir.empty() && !a.json)
    throw usage_error("--frames " + std::to_string(a.frames) + " needs --out-dir DIR (or --json, to time them)");
  if (a.repeat > 0 && a.frames > 1)
    throw usage_error("--repeat times one frame; with --frames " + std::to_string(a.frames) + " the frames themselves are timed");
  render_options opt;
  opt.format = a.pixel_format_name == "rgb888" ? pixel_format::rgb888 : pixel_format::rgb565;
  opt.band_lines = a.band_lines;
  opt.numeric = a.numeric;
  frame_renderer renderer(scene, opt);  // the fixed-point range checks (input_error)
  // Every check before the first file or folder is made.
  if (!a.out_dir.empty()) make_out_dir(a.out_dir);

  render_outcome done;
  const bool progress = isatty(fileno(stderr)) && a.frames > 1;
  std::vector<double> ms;
  frame_stats first_stats{};
  std::uint32_t most_active = 0, most_kept = 0;  // over the frames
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
    ++done.renders;
    return st;
  };
  const bool keep = !a.out.empty() || !a.out_dir.empty();
  for (std::uint64_t i = 0; i < a.frames; ++i) {
    const std::uint64_t frame = a.first_frame + i;
    const frame_stats st = timed_render(frame, keep);
    if (i == 0) first_stats = st;
    most_active = std::max(most_active, st.most_active);
    most_kept = std::max(most_kept, st.most_kept);
    if (!a.out_dir.empty()) {
      // named by the animation frame: --frame 40 --frames 2 writes frame-0040.png and frame-0041.png
      char name[64];
      std::snprintf(name, sizeof name, "frame-%04llu.png", static_cast<unsigned long long>(frame));
      const std::string path = (fs::path(a.out_dir) / name).string();
      write_png_rgb8(path, image.width, image.height, image.rgb.data());
      done.written.push_back(path);
    }
    if (i == 0 && !a.out.empty()) {
      write_png_rgb8(a.out, image.width, image.height, image.rgb.data());
      done.written.push_back(a.out);
    }
    if (progress) std::fprintf(stderr, "\rframe %llu/%llu", static_cast<unsigned long long>(i + 1), static_cast<unsigned long long>(a.frames));
  }
  if (progress) std::fprintf(stderr, "\n");
  // One frame is timed only when asked (--json or --repeat): the frame again
  // without the copy-out, the median of the renders (the first was a warm-up).
  const int timed = a.frames == 1 ? (a.repeat > 0 ? a.repeat : a.json ? default_timed_renders : 0) : 0;
  if (timed > 0) {
    ms.clear();
    for (int i = 0; i < timed; ++i) timed_render(a.first_frame, false);
  }
  const std::optional<reference_comparison> ref = run_reference(scene, a, done);
  if (ref && a.reference && !a.json) print_reference_summary(*ref, out);
  if (a.json) {
    std::ostringstream o;
    o << "{\"scene\": \"" << json_escape(a.scene) << "\", \"width\": " << image.width << ", \"height\": " << image.height
      << ", \"frames\": " << a.frames << ", \"polygons\": " << first_stats.polygons
      << ", \"polygons_drawn\": " << first_stats.polygons_drawn << ", \"pixels_shaded\": " << first_stats.pixels_shaded
      << ", \"most_active\": " << most_active << ", \"most_kept\": " << most_kept << ", \"ms_per_frame\": " << median(ms);
    if (ref && a.reference) o << reference_json(*ref);
    o << "}";
    out << o.str() << std::endl;
  } else if (timed > 0) {
    out << "ms_per_frame " << median(ms) << " (median of " << timed << " renders)" << std::endl;
  }
  return done;
}

// ---- report (issue 3) ----------------------------------------------------

int run_report(const report_args& a, const std::string& command_line, std::ostream& out) {
  std::vector<scene_desc> scenes;
  for (const std::string& path : a.scenes) scenes.push_back(load_scene(path));  // all inputs checked before any work
  const bool progress = isatty(fileno(stderr)) != 0;
  const std::vector<report_config> configs = report_configs();
  const std::pair<const char*, shading_mode> modes[] = {
      {"flat", shading_mode::flat}, {"gouraud", shading_mode::gouraud}, {"phong", shading_mode::phong}};
  std::size_t phong_only = 0;
  for (const report_config& c : configs) phong_only += c.phong_only ? 1 : 0;
  const std::size_t total = scenes.size() * (3 * configs.size() - 2 * phong_only);
  std::vector<report_row> rows;
  for (std::size_t si = 0; si < scenes.size(); ++si)
    for (const auto& [name, mode] : modes) {
      scene_desc s = scenes[si];
      override_shading(s, mode);
      for (const report_config& c : configs) {
        if (c.phong_only && mode != shading_mode::phong) continue;
        if (progress)
          std::fprintf(stderr, "\r\033[Kreport %zu/%zu: %s %s %s", rows.size() + 1, total, a.scenes[si].c_str(), name, c.name.c_str());
        rows.push_back(measure_row(s, a.scenes[si], name, c, a.timed_frames));
      }
    }
  if (progress) std::fprintf(stderr, "\r\033[K");
  if (!a.plot.empty()) write_file_atomic(a.plot, report_svg(rows));
  if (!a.markdown.empty()) {
    std::string plot_ref;
    if (!a.plot.empty()) {
      const fs::path md_dir = fs::absolute(a.markdown).parent_path();
      plot_ref = fs::relative(fs::absolute(a.plot), md_dir).string();
    }
    write_file_atomic(a.markdown, report_markdown(rows, a.command.empty() ? command_line : a.command, machine_class(), plot_ref));
  }
  if (a.json) out << report_json(rows) << std::endl;
  return 0;
}

std::string shell_quote(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                          "@%+=:,./_-") == std::string::npos;
  if (plain) return word;
  std::string q = "'";
  for (const char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace scanshade::sim
