// Test helper: a link that records what a driver sends as readable events
// ("C2A" command, "P00 01 00 EF" parameters or pixels, "D120000" delay in us,
// "R1"/"R0" reset, "B1"/"B0" backlight).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "scanshade/hal/link.hpp"

namespace scanshade::test {

class recording_link final : public hal::dbi_link {
 public:
  explicit recording_link(std::size_t max = 4096, bool reset = true) : max_(max), reset_(reset) {}
  hal::status transfer(hal::dc_level level, std::span<const std::uint8_t> bytes,
                       hal::clock_class clock) override {
    std::string e = level == hal::dc_level::command ? "C" : "P";
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      char b[4];
      std::snprintf(b, sizeof b, i ? " %02X" : "%02X", bytes[i]);
      e += b;
    }
    events.push_back(e);
    clocks.push_back(clock);
    sizes.push_back(bytes.size());
    return {};
  }
  std::size_t max_transfer() const override { return max_; }
  bool has_reset_line() const override { return reset_; }
  hal::status set_reset(bool a) override {
    events.push_back(a ? "R1" : "R0");
    clocks.push_back(hal::clock_class::command);
    sizes.push_back(0);
    return {};
  }
  hal::status set_backlight(bool on) override {
    events.push_back(on ? "B1" : "B0");
    clocks.push_back(hal::clock_class::command);
    sizes.push_back(0);
    return {};
  }
  void delay_us(std::uint32_t us) override {
    events.push_back("D" + std::to_string(us));
    clocks.push_back(hal::clock_class::command);
    sizes.push_back(0);
  }
  std::vector<std::string> events;
  std::vector<hal::clock_class> clocks;
  std::vector<std::size_t> sizes;

 private:
  std::size_t max_;
  bool reset_;
};

}  // namespace scanshade::test
