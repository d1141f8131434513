#include "replay.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "fw_exit.hpp"
#include "scanshade/hal/panel.hpp"
#include "scanshade/hal/spi_log.hpp"
#include "scanshade/sim/panel_sim.hpp"

namespace scanshade::fw {

// The simulated panel's protocol faults in one line: how many, and each
// kind with its count, in the order first seen.
std::string fault_summary(const sim::panel_sim& panel, const fw_config& cfg) {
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
int replay(const fw_config& cfg, const std::string& log_path, const std::string& out_png, bool json) {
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

}  // namespace scanshade::fw
