#include "cli.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <set>

#include "fw_exit.hpp"
#include "scanshade/hal/panel.hpp"

namespace fs = std::filesystem;

namespace scanshade::fw {

namespace {

std::string find_preset(const std::string& name) {
  const char* const dirs[] = {SCANSHADE_FW_PRESET_DIR, SCANSHADE_FW_SOURCE_PRESET_DIR};
  for (const char* dir : dirs) {
    const fs::path p = fs::path(dir) / (name + ".toml");
    if (fs::exists(p)) return p.string();
  }
  std::set<std::string> known;
  for (const char* dir : dirs) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == ".toml") known.insert(it->path().stem().string());
  }
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  throw exit_with{exit_bad_input, "no preset \"" + name + "\" in " SCANSHADE_FW_PRESET_DIR +
                                      (known.empty() ? std::string(" (none installed)") : " (presets: " + list + ")")};
}

}  // namespace

std::optional<command> parse_command_line(int argc, char** argv, int& exit_code) {
  CLI::App app{"scanshade-fw: render a scene to an SPI panel (or the simulated one)"};
  std::string config_path, preset, display, spi, scene, dirty, overlap;
  std::optional<long long> frames, first_frame;
  std::optional<int> band_lines, rotation;
  std::optional<std::uint32_t> speed;
  command cmd;
  run_options& opt = cmd.opt;
  app.add_option("--config", config_path, "configuration file (TOML)");
  app.add_option("--preset", preset, "a module preset by name (see firmware/presets)");
  app.add_option("--display", display, "st7789|ili9341|st7735|sim|window (sim, with the glass in a window)")
      ->check(CLI::IsMember({"st7789", "ili9341", "st7735", "sim", "window"}));
  app.add_option("--spi", spi, "SPI device, /dev/spidevB.C");
  app.add_option("--speed", speed, "SPI pixel clock in Hz");
  app.add_option("--scene", scene, "scene file, or \"pattern\" for the bring-up picture");
  app.add_option("--frames", frames, "frames to show (0: until stopped)")->check(CLI::Range(0LL, 1LL << 40));
  app.add_option("--frame", first_frame, "first animation frame")->check(CLI::Range(0LL, 1LL << 40));
  app.add_option("--rotation", rotation, "0|90|180|270")->check(CLI::IsMember({0, 90, 180, 270}));
  app.add_option("--band-lines", band_lines, "scan lines per band")->check(CLI::Range(1, 320));
  app.add_option("--dirty", dirty, "off|rows|spans")->check(CLI::IsMember({"off", "rows", "spans"}));
  app.add_option("--overlap", overlap, "auto|on|off: render while the previous band is sent")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--out-dir", opt.out_dir, "with --display sim: write DIR/frame-NNNN.png");
  app.add_option("--spi-log", opt.spi_log, "record every SPI transfer to FILE");
  std::string& replay_log = cmd.replay_log;
  std::string& replay_out = cmd.replay_out;
  app.add_option("--replay", replay_log, "decode a recorded --spi-log on the simulated panel (no device is opened)");
  app.add_option("--out", replay_out, "with --replay: the picture the glass would show, as PNG");
  app.add_flag("--json", opt.json, "print a JSON summary at exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {
      exit_code = app.exit(e);
      return std::nullopt;
    }
    std::fprintf(stderr, "error: %s\n", e.what());
    exit_code = exit_bad_input;
    return std::nullopt;
  }

  if (!preset.empty() && !config_path.empty())
    throw exit_with{exit_bad_input, "give --config or --preset, not both"};
  if (!preset.empty()) config_path = find_preset(preset);
  cmd.cfg = config_path.empty() ? default_config() : load_config(config_path);
  fw_config& cfg = cmd.cfg;
  opt.window = display == "window";
  if (display == "sim" || display == "window") cfg.simulate = true;
  else if (!display.empty()) {
    hal::controller c{};
    hal::parse_controller(display, c);
    if (c != cfg.panel.model) {
      // Another controller than the file's: its most common module.
      cfg.panel = c == hal::controller::ili9341
                      ? hal::panel_config{c, 240, 320, 0, 0, 90, hal::colour_order::bgr, false}
                  : c == hal::controller::st7735
                      ? hal::panel_config{c, 128, 160, 2, 1, 0, hal::colour_order::bgr, false}
                      : hal::panel_config{c, 240, 240, 0, 0, 0, hal::colour_order::rgb, true};
      cfg.spi.pixel_hz = hal::describe(c).max_write_hz;
    }
    cfg.simulate = false;
  }
  if (!spi.empty()) cfg.spi.device = spi;
  if (speed) cfg.spi.pixel_hz = *speed;
  if (!scene.empty()) {
    cfg.scene = scene;
    cfg.scene_line = 0;  // the flag's scene: the scene loader names it
  }
  if (frames) cfg.frames = static_cast<std::uint64_t>(*frames);
  if (first_frame) cfg.first_frame = static_cast<std::uint64_t>(*first_frame);
  if (rotation) cfg.panel.rotation = *rotation;
  if (band_lines) cfg.band_lines = *band_lines;
  if (!dirty.empty()) hal::parse_dirty_mode(dirty, cfg.dirty);
  if (overlap == "on") cfg.overlap = overlap_mode::on;
  if (overlap == "off") cfg.overlap = overlap_mode::off;
  validate_config(cfg);
  if (!replay_log.empty()) {
    if (replay_out.empty() && !opt.json)
      throw exit_with{exit_bad_input, "--replay needs --out FILE.png for the picture the glass would show (or --json for the counts alone)"};
    return cmd;
  }
  if (!replay_out.empty()) throw exit_with{exit_bad_input, "--out goes with --replay (frames: --display sim --out-dir DIR)"};
  if (!opt.out_dir.empty() && !cfg.simulate)
    throw exit_with{exit_bad_input, "--out-dir needs --display sim"};

  return cmd;
}

}  // namespace scanshade::fw
