// The bus layer (after drm_mipi_dbi): DCS commands with their parameters, and
// pixel writes converted to RGB565 big-endian and chunked to the link's
// transfer limit. Counts what it sends so the firmware can report SPI bytes
// and the time they take at the configured clocks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "scanshade/hal/link.hpp"
#include "scanshade/hal/spi_log.hpp"

namespace scanshade::hal {

struct bus_clocks {
  std::uint32_t command_hz = 10'000'000;
  std::uint32_t pixel_hz = 32'000'000;
};

struct bus_counters {
  std::uint64_t command_bytes = 0;  // bytes sent at the command clock (commands + parameters)
  std::uint64_t pixel_bytes = 0;    // bytes sent at the pixel clock
  std::uint64_t transfers = 0;
  std::uint64_t bytes() const { return command_bytes + pixel_bytes; }
  // Wire time at the given clocks (8 bits per byte, no gaps between transfers).
  double seconds(const bus_clocks& clocks) const {
    return static_cast<double>(command_bytes) * 8.0 / clocks.command_hz +
           static_cast<double>(pixel_bytes) * 8.0 / clocks.pixel_hz;
  }
};

// How the 16-bit pixels of a view are stored: as host-order values, or
// already as the wire's bytes (big-endian, the core's rgb565_be).
enum class pixel_order : std::uint8_t { host, wire };

// A view of RGB565 pixels the caller owns; stride in pixels.
struct pixel_view {
  const std::uint16_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;
  pixel_order order = pixel_order::host;
  const std::uint16_t* row(int y) const { return data + static_cast<std::ptrdiff_t>(y) * stride; }
};

class dbi_bus {
 public:
  // `scratch` (caller-owned, at least 2 bytes) holds big-endian pixels on
  // their way out; transfers are min(scratch, link.max_transfer()) long.
  dbi_bus(dbi_link& link, std::span<std::uint8_t> scratch, bus_clocks clocks = {});
  // Bytes of wire-order pixels sent from the caller's memory without a copy.
  std::uint64_t zero_copy_bytes() const { return zero_copy_bytes_; }

  status command(std::uint8_t cmd, std::span<const std::uint8_t> params = {});
  // Sends the pixels row by row as data (after RAMWR), big-endian. Host-order
  // pixels are swapped into scratch; wire-order rows that lie back to back
  // (full-width rows, or one row) go to the link from the caller's memory as
  // they are, and others are copied row by row (no per-pixel work). The
  // transfers are the same either way.
  status write_pixels(const pixel_view& pixels);

  void set_log(spi_log* log) { log_ = log; }
  dbi_link& link() { return link_; }
  const bus_counters& counters() const { return counters_; }
  const bus_clocks& clocks() const { return clocks_; }

 private:
  status send(dc_level level, std::span<const std::uint8_t> bytes, clock_class clock);

  dbi_link& link_;
  std::span<std::uint8_t> scratch_;
  bus_clocks clocks_;
  bus_counters counters_;
  spi_log* log_ = nullptr;
  std::uint64_t zero_copy_bytes_ = 0;
};

}  // namespace scanshade::hal
