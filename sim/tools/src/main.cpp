// scanshade-sim: the desktop simulator's command line (see docs/tools.md).
#include <cstdint>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "scanshade/sim/scene_desc.hpp"
#include "scanshade/sim/tool.hpp"
#include "view.hpp"

using namespace scanshade::sim;

namespace {

CLI::App* add_report_command(CLI::App& app, report_args& a) {
  CLI::App* r = app.add_subcommand("report", "error against run time: every scene x shading mode x numeric configuration");
  r->add_option("scene", a.scenes, "scene files (TOML)")->required();
  r->add_flag("--json", a.json, "print {\"rows\": [...]} on standard output");
  r->add_option("--markdown", a.markdown, "the table as Markdown");
  r->add_option("--plot", a.plot, "error against time per frame as SVG");
  r->add_option("--timed-frames", a.timed_frames, "timed renders per row (median; at least 5)")->check(CLI::Range(5, 1000));
  r->add_option("--command", a.command, "the command the Markdown names as having produced it (default: this one)");
  return r;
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
  std::int64_t first_frame = 0;  // signed, so that -1 is refused rather than wrapped
  render->add_option("--frame", first_frame, "start at animation frame N (pose from N itself; 0 .. 2^40)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  render->add_option("--out-dir", ra.out_dir, "directory (created) for frame-NNNN.png, named by animation frame");
  render->add_option("--mode", ra.mode, "override every object's shading")->check(CLI::IsMember({"flat", "gouraud", "phong"}));
  render->add_option("--pixel-format", ra.pixel_format_name, "rgb565 (default) or rgb888")->check(CLI::IsMember({"rgb565", "rgb888"}));
  render->add_option("--band-lines", ra.band_lines, "render in bands of N scan lines")->check(CLI::Range(1, 4096));
  render->add_flag("--json", ra.json, "print one JSON object on standard output (times the frame)");
  render->add_option("--repeat", ra.repeat, "time the frame by N more renders (median; default 15 with --json, else none)")
      ->check(CLI::Range(5, 1000));
  render->add_option("--span-bits", ra.numeric.span_bits, "fraction bits of intensities along spans")->check(CLI::IsMember({8, 12, 16, 20}));
  render->add_option("--newton-steps", ra.numeric.newton_steps, "Newton steps of the per-pixel 1/sqrt (0, 1, 2; with 16 span bits)")->check(CLI::Range(0, 2));
  render->add_option("--specular-table", ra.numeric.specular_table, "entries of the specular power table")->check(CLI::Range(2u, 65536u));
  render->add_option("--phong-tolerance", ra.numeric.phong_tolerance,
                     "fast Phong: the largest error against per-pixel Phong in LSB (0: exact Phong; default: the scene's [render] phong_tolerance)")
      ->check(CLI::Range(0.0, 255.0));
  render->add_flag("--reference", ra.reference, "also render the double-precision reference and compare (rgb888 intensities)");
  render->add_option("--error-map", ra.error_map, "heat map of the per-pixel error against the reference (PNG)");
  report_args rpa;
  CLI::App* report = add_report_command(app, rpa);
  view_args va;
  CLI::App* view = add_view_command(app, va);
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
    if (*render) {
      ra.first_frame = static_cast<std::uint64_t>(first_frame);
      (void)run_render(ra, std::cout);
      return 0;
    }
    if (*view) return run_view(va);
    if (*report) {
      std::string command_line = "scanshade-sim";
      for (int i = 1; i < argc; ++i) command_line += " " + shell_quote(argv[i]);
      return run_report(rpa, command_line, std::cout);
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
