// scanshade-sim: the desktop simulator's command line (see docs/tools.md).
#include <algorithm>
#include <chrono>
#include <cmath>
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
#include "scanshade/sim/measure.hpp"
#include "scanshade/sim/png_io.hpp"
#include "scanshade/sim/reference.hpp"
#include "scanshade/sim/report.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace fs = std::filesystem;
using namespace scanshade::sim;

namespace {

struct usage_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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
  bool reference = false;   // --reference
  std::string error_map;    // --error-map FILE.png
  numeric_config numeric{}; // --span-bits, --newton-steps, --specular-table
};

// ---- --reference and --error-map (issue 3) ---------------------------------

// The core's rgb888 intensities of the first frame against the double-precision
// references (whatever --pixel-format says: the comparison is made before any
// packing to RGB565), and the error map when asked for.
std::optional<reference_comparison> run_reference(const scene_desc& scene, const render_args& a) {
  if (!a.reference && a.error_map.empty()) return std::nullopt;
  reference_comparison c = compare_with_reference(scene, a.numeric, a.first_frame, a.band_lines);
  if (!a.error_map.empty()) {
    const rgb_image map = error_map_image(c);
    write_png_rgb8(a.error_map, map.width, map.height, map.rgb.data());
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

void print_reference_summary(const reference_comparison& c) {
  std::printf("reference: max_abs_err %.4f LSB, rmse %.4f LSB, psnr %.2f dB, coverage_mismatch %llu; "
              "model (vs per-pixel Phong): max_abs_err %.4f, rmse %.4f\n",
              c.same_model.max_abs_err, c.same_model.rmse, c.same_model.psnr_db,
              static_cast<unsigned long long>(c.same_model.coverage_mismatch), c.model.max_abs_err, c.model.rmse);
}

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
  opt.numeric = a.numeric;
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
  const std::optional<reference_comparison> ref = run_reference(scene, a);
  if (ref && a.reference && !a.json) print_reference_summary(*ref);
  if (a.json) {
    std::ostringstream o;
    o << "{\"scene\": \"" << json_escape(a.scene) << "\", \"width\": " << image.width << ", \"height\": " << image.height
      << ", \"frames\": " << a.frames << ", \"polygons\": " << first_stats.polygons
      << ", \"polygons_drawn\": " << first_stats.polygons_drawn << ", \"pixels_shaded\": " << first_stats.pixels_shaded
      << ", \"ms_per_frame\": " << median(ms);
    if (ref && a.reference) o << reference_json(*ref);
    o << "}";
    std::cout << o.str() << std::endl;
  }
  return 0;
}

// ---- report (issue 3) ----------------------------------------------------

struct report_args {
  std::vector<std::string> scenes;
  bool json = false;
  std::string markdown;
  std::string plot;
  int timed_frames = 31;
  std::string command;  // what produced the report, for the Markdown (default: this command line)
};

CLI::App* add_report_command(CLI::App& app, report_args& a) {
  CLI::App* r = app.add_subcommand("report", "error against run time: every scene x shading mode x numeric configuration");
  r->add_option("scene", a.scenes, "scene files (TOML)")->required();
  r->add_flag("--json", a.json, "print {\"rows\": [...]} on standard output");
  r->add_option("--markdown", a.markdown, "the table as Markdown");
  r->add_option("--plot", a.plot, "error against time per frame as SVG");
  r->add_option("--timed-frames", a.timed_frames, "timed renders per row (median; at least 5)")->check(CLI::Range(5, 1000));
  r->add_option("--command", a.command, "the command to name in the Markdown as having produced it");
  return r;
}

int run_report(const report_args& a, const std::string& command_line) {
  std::vector<scene_desc> scenes;
  for (const std::string& path : a.scenes) scenes.push_back(load_scene(path));  // all inputs checked before any work
  const bool progress = isatty(fileno(stderr)) != 0;
  const std::vector<report_config> configs = report_configs();
  const std::pair<const char*, shading_mode> modes[] = {
      {"flat", shading_mode::flat}, {"gouraud", shading_mode::gouraud}, {"phong", shading_mode::phong}};
  const std::size_t total = scenes.size() * 3 * configs.size();
  std::vector<report_row> rows;
  for (std::size_t si = 0; si < scenes.size(); ++si)
    for (const auto& [name, mode] : modes) {
      scene_desc s = scenes[si];
      override_shading(s, mode);
      for (const report_config& c : configs) {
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
  if (a.json) std::cout << report_json(rows) << std::endl;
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
  render->add_option("--span-bits", ra.numeric.span_bits, "fraction bits of intensities along spans")->check(CLI::IsMember({8, 12, 16, 20}));
  render->add_option("--newton-steps", ra.numeric.newton_steps, "Newton steps of the per-pixel 1/sqrt (0, 1, 2; with 16 span bits)")->check(CLI::Range(0, 2));
  render->add_option("--specular-table", ra.numeric.specular_table, "entries of the specular power table")->check(CLI::Range(2u, 65536u));
  render->add_flag("--reference", ra.reference, "also render the double-precision reference and compare (rgb888 intensities)");
  render->add_option("--error-map", ra.error_map, "heat map of the per-pixel error against the reference (PNG)");
  report_args rpa;
  CLI::App* report = add_report_command(app, rpa);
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
    if (*report) {
      std::string command_line = "scanshade-sim";
      for (int i = 1; i < argc; ++i) command_line += std::string(" ") + argv[i];
      return run_report(rpa, command_line);
    }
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
