#include "frame_loop.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "band_pipeline.hpp"
#include "band_source.hpp"
#include "display_window.hpp"
#include "fw_exit.hpp"
#include "report.hpp"
#include "scanshade/hal/dirty.hpp"
#include "scanshade/hal/gpio.hpp"
#include "scanshade/hal/spi_log.hpp"
#include "scanshade/hal/spidev.hpp"
#include "scanshade/sim/panel_sim.hpp"

namespace fs = std::filesystem;

namespace scanshade::fw {

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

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

}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int run(const fw_config& cfg, const run_options& opt) {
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
  std::optional<display_window> window;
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

  const bool overlap = cfg.overlap == overlap_mode::on ||
                       (cfg.overlap == overlap_mode::automatic &&
                        std::thread::hardware_concurrency() >= 2);
  std::optional<band_pipeline> pipeline;
  if (overlap)
    pipeline.emplace([&flusher](int y0, const hal::pixel_view& band, bool end_of_frame) {
      const hal::status s = flusher.band(y0, band);
      if (end_of_frame) flusher.end_frame();
      return s;
    });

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
    source.render(n, [&](int y0, const hal::pixel_view& band) {
      if (!failure.ok() || g_stop) return false;  // stop after the band in flight
      const auto tw = clock_type::now();
      const bool last = y0 + band.height >= panel.height();
      if (pipeline) {
        if (!pipeline->submit(y0, band, last)) failure = pipeline->drain();
      } else {
        failure = flusher.band(y0, band);
        if (last) flusher.end_frame();
      }
      waited += ms_since(tw);
      return failure.ok() && !g_stop;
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
    run_summary s;
    s.frames = frames;
    s.wall_ms = wall_ms;
    s.render_ms = render_ms;
    s.frame_bytes = bus.counters().bytes() - init_bytes;
    s.frame_spi_ms = (bus.counters().seconds(clocks) - init_seconds) * 1000.0;
    s.simulated = cfg.simulate;
    s.controller = std::string(hal::describe(cfg.panel.model).name);
    s.width = panel.width();
    s.height = panel.height();
    s.rotation = cfg.panel.rotation;
    s.band_lines = cfg.band_lines;
    s.dirty = cfg.dirty == hal::dirty_mode::off ? "off" : cfg.dirty == hal::dirty_mode::rows ? "rows" : "spans";
    s.overlap = overlap;
    s.init_bytes = init_bytes;
    s.rectangles = flusher.rectangles();
    s.rss_kb_first_frame = rss_first;
    s.rss_kb_end = rss_kb();
    s.protocol_faults = simulated ? simulated->fault_count() : 0;
    std::fputs(json_report(s).c_str(), stdout);
  }
  return 0;
}

}  // namespace scanshade::fw
