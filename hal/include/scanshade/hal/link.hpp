// The wire under a DBI bus: SPI transfers with the D/C line held at one level,
// plus the RESET and backlight lines. spidev + libgpiod implement it on Linux,
// the simulated panel implements it for tests and `--display sim`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "scanshade/hal/status.hpp"

namespace scanshade::hal {

enum class dc_level : std::uint8_t { command = 0, data = 1 };

// Which clock a transfer runs at: commands may go slower than pixels.
enum class clock_class : std::uint8_t { command, pixel };

class dbi_link {
 public:
  virtual ~dbi_link() = default;

  // One SPI transfer (one CS frame) with D/C at `level`. The caller keeps
  // bytes.size() <= max_transfer().
  virtual status transfer(dc_level level, std::span<const std::uint8_t> bytes,
                          clock_class clock) = 0;
  // The longest transfer the link accepts (spidev: its `bufsiz`).
  virtual std::size_t max_transfer() const = 0;

  virtual bool has_reset_line() const { return false; }
  // asserted = RESET low (active).
  virtual status set_reset(bool /*asserted*/) { return {}; }
  virtual status set_backlight(bool /*on*/) { return {}; }
  virtual void delay_us(std::uint32_t us) = 0;
};

}  // namespace scanshade::hal
