// scanshade-fw: renders a scene in bands and flushes each band to an SPI
// panel (or the simulated one), frame after frame, until told to stop.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <map>
#include <optional>
#include <set>
#include <thread>
#include <unistd.h>

#include "display_window.hpp"
#include "fw_config.hpp"
#include "scanshade/hal/dirty.hpp"
#include "scanshade/hal/gpio.hpp"
#include "scanshade/hal/spi_log.hpp"
#include "scanshade/hal/spidev.hpp"
#include "scanshade/hal/test_pattern.hpp"
#include "scanshade/sim/panel_sim.hpp"
#if SCANSHADE_FW_HAVE_RENDER
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/scene_desc.hpp"
#endif

namespace fs = std::filesystem;
using namespace scanshade;

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

constexpr int exit_bad_input = 2;
constexpr int exit_device = 3;

struct exit_with {
  int code;
  std::string message;
};

long rss_kb() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

using clock_type = std::chrono::steady_clock;
double ms_since(clock_type::time_point t) {
  return std::chrono::duration<double, std::milli>(clock_type::now() - t).count();
}

#if SCANSHADE_FW_HAVE_RENDER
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
#endif

// The picture source: a scene through the renderer, or the bring-up pattern.
// Calls sink(y0, lines, pixels) per band, top to bottom.
class band_source {
 public:
  using sink_fn = std::function<void(int, int, const std::uint16_t*)>;
  band_source(const fw::fw_config& cfg, int width, int height)
      : width_(width), height_(height), lines_(cfg.band_lines) {
    if (cfg.scene == "pattern") {
      band_.resize(static_cast<std::size_t>(width) * std::min(lines_, height));
      return;
    }
#if SCANSHADE_FW_HAVE_RENDER
    try {
      sim::scene_desc scene = sim::load_scene(cfg.scene);
      fit_to_panel(scene, width, height);
      sim::render_options o;
      o.band_lines = lines_;
      renderer_ = std::make_unique<sim::frame_renderer>(scene, o);
    } catch (const sim::input_error& e) {
      throw exit_with{exit_bad_input, e.message()};
    }
#else
    throw exit_with{exit_bad_input, cfg.scene +
                                        ": this build has no renderer (scanshade_render); use "
                                        "scene = \"pattern\""};
#endif
  }
  void render(std::uint64_t frame, const sink_fn& sink) {
#if SCANSHADE_FW_HAVE_RENDER
    if (renderer_) {
      renderer_->render(frame, [&](const sim::band_view& b) {
        sink(b.y0, b.lines, static_cast<const std::uint16_t*>(b.pixels));
      });
      return;
    }
#endif
    for (int y = 0; y < height_; y += lines_) {
      const int n = std::min(lines_, height_ - y);
      hal::test_pattern_band(band_.data(), y, n, width_, height_, frame);
      sink(y, n, band_.data());
    }
  }

 private:
  int width_, height_, lines_;
  std::vector<std::uint16_t> band_;
#if SCANSHADE_FW_HAVE_RENDER
  std::unique_ptr<sim::frame_renderer> renderer_;
#endif
};

// Rendering on one core while the other sends: two band buffers handed
// between the renderer and a transfer thread.
class band_pipeline {
 public:
  band_pipeline(hal::band_flusher& flusher, int width, int band_lines)
      : flusher_(flusher), width_(width) {
    for (auto& s : slots_) s.pixels.resize(static_cast<std::size_t>(width) * band_lines);
    worker_ = std::thread([this] { run(); });
  }
  ~band_pipeline() {
    {
      std::lock_guard lock(m_);
      quit_ = true;
    }
    cv_.notify_all();
    worker_.join();
  }
  // Copies the band into a free slot (waits for one); false after a transfer error.
  bool push(int y0, int lines, const std::uint16_t* px, bool end_of_frame) {
    std::unique_lock lock(m_);
    cv_.wait(lock, [&] { return !failed_.ok() || count_ < 2; });
    if (!failed_.ok()) return false;
    slot& s = slots_[(head_ + count_) % 2];
    lock.unlock();
    std::copy(px, px + static_cast<std::ptrdiff_t>(lines) * width_, s.pixels.begin());
    s.y0 = y0;
    s.lines = lines;
    s.end_of_frame = end_of_frame;
    lock.lock();
    ++count_;
    cv_.notify_all();
    return true;
  }
  hal::status drain() {  // waits until every band is sent
    std::unique_lock lock(m_);
    cv_.wait(lock, [&] { return count_ == 0 && !busy_; });
    return failed_;
  }

 private:
  struct slot {
    std::vector<std::uint16_t> pixels;
    int y0 = 0, lines = 0;
    bool end_of_frame = false;
  };
  void run() {
    std::unique_lock lock(m_);
    for (;;) {
      cv_.wait(lock, [&] { return quit_ || count_ > 0; });
      if (count_ == 0) return;
      slot& s = slots_[head_];
      busy_ = true;
      lock.unlock();
      hal::status st = flusher_.band(s.y0, {s.pixels.data(), width_, s.lines, width_});
      if (s.end_of_frame) flusher_.end_frame();
      lock.lock();
      busy_ = false;
      if (!st.ok() && failed_.ok()) failed_ = st;
      head_ = (head_ + 1) % 2;
      --count_;
      cv_.notify_all();
    }
  }
  hal::band_flusher& flusher_;
  int width_;
  slot slots_[2];
  int head_ = 0, count_ = 0;
  bool busy_ = false, quit_ = false;
  hal::status failed_;
  std::mutex m_;
  std::condition_variable cv_;
  std::thread worker_;
};

struct run_options {
  bool json = false;
  bool window = false;  // --display window: the simulated panel's glass in a window
  std::string out_dir, spi_log;
};

// The simulated panel's protocol faults in one line: how many, and each
// kind with its count, in the order first seen.
std::string fault_summary(const sim::panel_sim& panel, const fw::fw_config& cfg) {
  const auto& kinds = panel.fault_kinds();
  std::uint64_t listed = 0;
  std::string text = std::to_string(panel.fault_count()) + " protocol fault" + (panel.fault_count() == 1 ? "" : "s") +
                     " on the simulated " + std::string(hal::describe(cfg.panel.model).name) + " " +
                     std::to_string(cfg.panel.width) + "x" + std::to_string(cfg.panel.height) + ": ";
  constexpr std::size_t shown_kinds = 3;
  for (std::size_t i = 0; i < kinds.size() && i < shown_kinds; ++i) {
    text += (i ? "; " : "") + kinds[i].first + " (x" + std::to_string(kinds[i].second) + ")";
    listed += kinds[i].second;
  }
  if (panel.fault_count() > listed) text += "; and " + std::to_string(panel.fault_count() - listed) + " of other kinds";
  return text + " (was the log recorded with another panel? --config/--preset/--display must match it)";
}

// --replay: a recorded --spi-log (from the board, or any run) decoded on the
// simulated panel configured like the real one, written as the PNG the glass
// would show. The log holds no timing, so the replay waits the longest
// datasheet delay (120 ms) before every command; faults are reported.
int replay(const fw::fw_config& cfg, const std::string& log_path, const std::string& out_png, bool json) {
  std::ifstream f(log_path, std::ios::binary);
  if (!f) throw exit_with{exit_bad_input, log_path + ": cannot be read"};
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(f), {}};
  std::vector<hal::spi_record> records;
  if (!hal::parse_spi_log(bytes, records))
    throw exit_with{exit_bad_input, log_path + ": not an SPI log (truncated or malformed record)"};
  const hal::bus_clocks clocks{cfg.spi.command_hz ? cfg.spi.command_hz : cfg.spi.pixel_hz, cfg.spi.pixel_hz};
  sim::panel_sim_config sc = sim::sim_config_for(cfg.panel, clocks);
  sc.max_transfer = static_cast<std::size_t>(-1);
  sim::panel_sim panel(sc);
  (void)panel.set_backlight(true);
  // The picture is taken before the stream turns the display off or puts it
  // to sleep (a clean shutdown ends so), else at the end.
  bool taken = false;
  auto take = [&] {
    if (taken || out_png.empty()) return;
    taken = true;
    try {
      panel.write_png(out_png, cfg.panel.rotation);
    } catch (const std::exception& e) {
      throw exit_with{exit_bad_input, e.what()};
    }
  };
  for (const hal::spi_record& r : records) {
    if (r.level == hal::dc_level::command) {
      if (!r.bytes.empty() && (r.bytes[0] == hal::dcs::dispoff || r.bytes[0] == hal::dcs::slpin)) take();
      panel.delay_us(120000);
    }
    (void)panel.transfer(r.level, r.bytes,
                         r.level == hal::dc_level::command ? hal::clock_class::command : hal::clock_class::pixel);
  }
  take();
  if (json)
    std::printf("{\"records\": %zu, \"bytes\": %llu, \"protocol_faults\": %llu}\n", records.size(),
                static_cast<unsigned long long>(panel.bytes()), static_cast<unsigned long long>(panel.fault_count()));
  if (panel.fault_count() > 0) throw exit_with{exit_bad_input, log_path + ": " + fault_summary(panel, cfg)};
  return 0;
}

int run(const fw::fw_config& cfg, const run_options& opt) {
  const hal::bus_clocks clocks{cfg.spi.command_hz ? cfg.spi.command_hz : cfg.spi.pixel_hz,
                               cfg.spi.pixel_hz};
  // The scene first: a bad scene file is bad input whatever the hardware does.
  const hal::panel_geometry geom = hal::compute_geometry(cfg.panel);
  band_source source(cfg, geom.width, geom.height);
  std::unique_ptr<hal::spidev_link> spidev;
  std::unique_ptr<sim::panel_sim> simulated;
  hal::dbi_link* link = nullptr;
  if (cfg.simulate) {
    sim::panel_sim_config sc = sim::sim_config_for(cfg.panel, clocks);
    sc.max_transfer = 4096;
    simulated = std::make_unique<sim::panel_sim>(sc);
    link = simulated.get();
  } else {
    if (!hal::gpio_available())
      throw exit_with{exit_device,
                      "this scanshade-fw was built without libgpiod, so it cannot drive the D/C "
                      "line: install libgpiod-dev, reconfigure and rebuild (or use --display sim)"};
    spidev = std::make_unique<hal::spidev_link>();
    if (hal::status s = spidev->open(cfg.spi, cfg.pins); !s) throw exit_with{exit_device, s.message()};
    link = spidev.get();
  }
  if (!opt.out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(opt.out_dir, ec);
    if (ec) throw exit_with{exit_bad_input, "cannot create " + opt.out_dir + ": " + ec.message()};
  }

  std::vector<std::uint8_t> scratch(std::max<std::size_t>(link->max_transfer(), 2));
  hal::dbi_bus bus(*link, scratch, clocks);
  hal::spi_log log;
  if (!opt.spi_log.empty()) {
    if (hal::status s = log.open(opt.spi_log); !s) throw exit_with{exit_bad_input, s.message()};
    bus.set_log(&log);
  }
  hal::panel_device panel(bus, cfg.panel);
  auto device_error = [&](const hal::status& s) {
    return exit_with{exit_device, s.message()};
  };
  if (hal::status s = panel.init(); !s) throw device_error(s);
  hal::band_flusher flusher(panel, cfg.dirty, cfg.transfer_overhead);
  std::optional<fw::display_window> window;
  if (opt.window) {
    try {
      window.emplace(*simulated, cfg.panel.rotation,
                     std::string(hal::describe(cfg.panel.model).name) + " " + std::to_string(panel.width()) + "x" +
                         std::to_string(panel.height()));
    } catch (const sim::view_unavailable& e) {
      throw exit_with{exit_bad_input, e.what()};
    }
  }
  double spi_seconds_before = bus.counters().seconds(clocks);

  const bool overlap = cfg.overlap == fw::overlap_mode::on ||
                       (cfg.overlap == fw::overlap_mode::automatic &&
                        std::thread::hardware_concurrency() >= 2);
  std::optional<band_pipeline> pipeline;
  if (overlap) pipeline.emplace(flusher, panel.width(), std::min(cfg.band_lines, panel.height()));

  const bool progress = isatty(STDERR_FILENO) && !opt.json;
  const auto start = clock_type::now();
  double render_ms = 0;
  std::uint64_t frames = 0;
  long rss_first = 0;
  const std::uint64_t init_bytes = bus.counters().bytes();
  const double init_seconds = bus.counters().seconds(clocks);
  hal::status failure;
  for (std::uint64_t n = cfg.first_frame; cfg.frames == 0 || n < cfg.first_frame + cfg.frames; ++n) {
    if (g_stop) break;
    const auto t0 = clock_type::now();
    double waited = 0;
    source.render(n, [&](int y0, int lines, const std::uint16_t* px) {
      if (!failure.ok() || g_stop) return;  // stop after the band in flight
      const auto tw = clock_type::now();
      const bool last = y0 + lines >= panel.height();
      if (pipeline) {
        if (!pipeline->push(y0, lines, px, last)) failure = pipeline->drain();
      } else {
        failure = flusher.band(y0, {px, panel.width(), lines, panel.width()});
        if (last) flusher.end_frame();
      }
      waited += ms_since(tw);
    });
    if (pipeline && failure.ok()) failure = pipeline->drain();
    const double frame_render_ms = ms_since(t0) - waited;
    render_ms += frame_render_ms;
    if (!failure.ok()) break;
    if (g_stop) {
      flusher.invalidate();
      break;
    }
    if (frames == 0)
      if (hal::status s = link->set_backlight(true); !s) failure = s;  // lit once there is a picture
    ++frames;
    if (frames == 1) rss_first = rss_kb();
    if (window) {
      const double spi_seconds = bus.counters().seconds(clocks);
      if (!window->show_frame(n, (spi_seconds - spi_seconds_before) * 1000.0, frame_render_ms)) g_stop = 1;
      spi_seconds_before = spi_seconds;
    }
    if (simulated && !opt.out_dir.empty()) {
      char name[32];
      // named by the animation frame, as scanshade-sim names them
      std::snprintf(name, sizeof name, "frame-%04llu.png", static_cast<unsigned long long>(n));
      try {
        simulated->write_png((fs::path(opt.out_dir) / name).string(), cfg.panel.rotation);
      } catch (const std::exception& e) {
        throw exit_with{exit_bad_input, e.what()};
      }
    }
    if (progress && frames % 30 == 0) std::fprintf(stderr, "\rframe %llu", static_cast<unsigned long long>(frames));
  }
  if (progress) std::fprintf(stderr, "\n");
  pipeline.reset();
  const double wall_ms = ms_since(start);
  if (window && failure.ok()) window->hold(g_stop);  // not counted in fps

  // Shutdown: dark first, then sleep, then let go of the lines.
  (void)link->set_backlight(false);
  const hal::status slept = panel.sleep();
  const hal::status logged = log.close();
  if (spidev) spidev->close();
  if (!failure.ok()) throw device_error(failure);
  if (!slept.ok()) throw device_error(slept);
  if (!logged.ok()) throw exit_with{exit_bad_input, logged.message()};
  if (simulated && !simulated->violations().empty())
    std::fprintf(stderr, "warning: simulated panel: %s (%llu protocol faults)\n",
                 simulated->violations().front().c_str(), static_cast<unsigned long long>(simulated->fault_count()));

  if (opt.json) {
    const double f = frames ? static_cast<double>(frames) : 1.0;
    const std::uint64_t frame_bytes = bus.counters().bytes() - init_bytes;
    std::printf(
        "{\"frames\": %llu, \"fps\": %.2f, \"render_ms_per_frame\": %.3f, "
        "\"spi_bytes_per_frame\": %.0f, \"spi_ms_per_frame\": %.3f, \"display\": \"%s\", "
        "\"controller\": \"%s\", \"width\": %d, \"height\": %d, \"rotation\": %d, "
        "\"band_lines\": %d, \"dirty\": \"%s\", \"overlap\": %s, \"spi_init_bytes\": %llu, "
        "\"rectangles_per_frame\": %.2f, \"rss_kb_first_frame\": %ld, \"rss_kb_end\": %ld, "
        "\"protocol_faults\": %llu}\n",
        static_cast<unsigned long long>(frames), wall_ms > 0 ? static_cast<double>(frames) * 1000.0 / wall_ms : 0.0,
        render_ms / f, static_cast<double>(frame_bytes) / f,
        (bus.counters().seconds(clocks) - init_seconds) * 1000.0 / f,
        cfg.simulate ? "sim" : "hardware", std::string(hal::describe(cfg.panel.model).name).c_str(),
        panel.width(), panel.height(), cfg.panel.rotation, cfg.band_lines,
        cfg.dirty == hal::dirty_mode::off ? "off" : cfg.dirty == hal::dirty_mode::rows ? "rows" : "spans",
        overlap ? "true" : "false", static_cast<unsigned long long>(init_bytes),
        static_cast<double>(flusher.rectangles()) / f, rss_first, rss_kb(),
        static_cast<unsigned long long>(simulated ? simulated->fault_count() : 0));
  }
  return 0;
}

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

int main(int argc, char** argv) {
  CLI::App app{"scanshade-fw: render a scene to an SPI panel (or the simulated one)"};
  std::string config_path, preset, display, spi, scene, dirty, overlap;
  std::optional<long long> frames, first_frame;
  std::optional<int> band_lines, rotation;
  std::optional<std::uint32_t> speed;
  run_options opt;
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
  std::string replay_log, replay_out;
  app.add_option("--replay", replay_log, "decode a recorded --spi-log on the simulated panel (no device is opened)");
  app.add_option("--out", replay_out, "with --replay: the picture the glass would show, as PNG");
  app.add_flag("--json", opt.json, "print a JSON summary at exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "error: %s\n", e.what());
    return exit_bad_input;
  }
  try {
    if (!preset.empty() && !config_path.empty())
      throw exit_with{exit_bad_input, "give --config or --preset, not both"};
    if (!preset.empty()) config_path = find_preset(preset);
    fw::fw_config cfg = config_path.empty() ? fw::default_config() : fw::load_config(config_path);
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
    if (overlap == "on") cfg.overlap = fw::overlap_mode::on;
    if (overlap == "off") cfg.overlap = fw::overlap_mode::off;
    fw::validate_config(cfg);
    if (!replay_log.empty()) {
      if (replay_out.empty() && !opt.json)
        throw exit_with{exit_bad_input, "--replay needs --out FILE.png for the picture the glass would show (or --json for the counts alone)"};
      return replay(cfg, replay_log, replay_out, opt.json);
    }
    if (!replay_out.empty()) throw exit_with{exit_bad_input, "--out goes with --replay (frames: --display sim --out-dir DIR)"};
    if (!opt.out_dir.empty() && !cfg.simulate)
      throw exit_with{exit_bad_input, "--out-dir needs --display sim"};

    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    return run(cfg, opt);
  } catch (const fw::config_error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return exit_bad_input;
  } catch (const exit_with& e) {
    std::fprintf(stderr, "error: %s\n", e.message.c_str());
    return e.code;
  }
}
