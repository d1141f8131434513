// A simulated SPI panel behind the same link interface as spidev: it decodes
// the byte stream with the D/C level as the controller does (SWRESET,
// SLPOUT/SLPIN, COLMOD, MADCTL, CASET, RASET, RAMWR with auto-increment and
// wrap, INVON/INVOFF, DISPON/DISPOFF), keeps a GRAM of the controller's real
// size, checks the datasheet waits on a virtual clock and counts bytes to
// model the SPI time at the configured clocks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scanshade/hal/dbi_bus.hpp"
#include "scanshade/hal/link.hpp"
#include "scanshade/hal/panel.hpp"

namespace scanshade::sim {

// What the module is, physically (the truth the driver configuration should match).
struct panel_sim_config {
  int ram_width = 240, ram_height = 320;
  // The glass in physical GRAM coordinates: hidden columns/rows on each side.
  int margin_left = 0, margin_top = 0, margin_right = 0, margin_bottom = 80;
  // The glass is mirrored against GRAM on this axis (rotation 0 sets MX/MY to match).
  bool mount_mx = false, mount_my = false;
  bool glass_bgr = false;       // colour filters in BGR order: needs MADCTL BGR
  bool glass_inverted = false;  // IPS glass that needs INVON for true colours
  hal::bus_clocks clocks{};
  std::size_t max_transfer = 4096;  // like spidev's bufsiz: longer transfers fail
  bool reset_line = true;
};

// The module a driver configuration describes.
panel_sim_config sim_config_for(const hal::panel_config& cfg, hal::bus_clocks clocks);

class panel_sim final : public hal::dbi_link {
 public:
  explicit panel_sim(const panel_sim_config& cfg);

  hal::status transfer(hal::dc_level level, std::span<const std::uint8_t> bytes,
                       hal::clock_class clock) override;
  std::size_t max_transfer() const override { return cfg_.max_transfer; }
  bool has_reset_line() const override { return cfg_.reset_line; }
  hal::status set_reset(bool asserted) override;
  hal::status set_backlight(bool on) override;
  void delay_us(std::uint32_t us) override { now_ns_ += std::uint64_t{us} * 1000u; }

  // Controller state.
  bool sleeping() const { return sleeping_; }
  bool display_on() const { return display_on_; }
  bool backlight() const { return backlight_; }
  bool inversion_on() const { return invert_; }
  std::uint8_t madctl() const { return madctl_; }
  std::uint16_t gram(int x, int y) const {  // physical coordinates, as received
    return gram_[static_cast<std::size_t>(y) * cfg_.ram_width + x];
  }
  int glass_width() const { return cfg_.ram_width - cfg_.margin_left - cfg_.margin_right; }
  int glass_height() const { return cfg_.ram_height - cfg_.margin_top - cfg_.margin_bottom; }

  // What the glass shows in its own orientation, RGB565 after the colour
  // order and inversion; black while the display is off, asleep or unlit.
  std::vector<std::uint16_t> glass_rgb565() const;
  // The glass as seen by a viewer who turned the panel by `rotation`
  // degrees clockwise: the host's picture when the driver is right.
  std::vector<std::uint16_t> view_rgb565(int rotation, int& width, int& height) const;
  // view_rgb565 as a PNG (8 bits per channel). Throws std::runtime_error.
  void write_png(const std::string& path, int rotation) const;

  // Protocol and timing faults seen so far (empty when the stream is clean):
  // the first 100 of them, and how many there were in all.
  const std::vector<std::string>& violations() const { return violations_; }
  std::uint64_t fault_count() const { return fault_count_; }
  // Each distinct fault message (the first 100 kinds) with how often it came, in the order first seen.
  const std::vector<std::pair<std::string, std::uint64_t>>& fault_kinds() const { return fault_kinds_; }

  std::uint64_t command_bytes() const { return command_bytes_; }
  std::uint64_t pixel_bytes() const { return pixel_bytes_; }
  std::uint64_t bytes() const { return command_bytes_ + pixel_bytes_; }
  std::uint64_t transfers() const { return transfers_; }
  // Wire time of everything received, at the configured clocks.
  double spi_seconds() const { return static_cast<double>(spi_ns_) * 1e-9; }
  // The virtual clock: wire time plus every delay the host asked for.
  double elapsed_seconds() const { return static_cast<double>(now_ns_) * 1e-9; }
  void clear_counters();

 private:
  void power_on_reset();
  void begin_command(std::uint8_t cmd);
  void parameter(std::uint8_t byte);
  void pixel_byte(std::uint8_t byte);
  void fault(std::string what);
  std::size_t gram_index_of(int col, int row, bool& ok) const;

  panel_sim_config cfg_;
  std::vector<std::uint16_t> gram_;
  std::vector<std::string> violations_;
  std::uint64_t fault_count_ = 0;
  std::vector<std::pair<std::string, std::uint64_t>> fault_kinds_;

  // Controller registers.
  bool sleeping_ = true, display_on_ = false, invert_ = false, backlight_ = false;
  std::uint8_t madctl_ = 0, colmod_ = 0x66;
  int xs_ = 0, xe_ = 0, ys_ = 0, ye_ = 0;

  // Decoder state.
  int cmd_ = -1;
  std::uint8_t params_[4] = {};
  int nparams_ = 0;
  int col_ = 0, row_ = 0;
  int half_ = -1;  // first byte of a pixel, or -1
  bool colmod_fault_reported_ = false;

  // Time (ns) and the waits the datasheet asks for.
  std::uint64_t now_ns_ = 0, spi_ns_ = 0;
  std::uint64_t reset_low_at_ = 0;
  bool in_reset_ = false;
  std::uint64_t next_command_at_ = 0, slpout_allowed_at_ = 0, slpin_allowed_at_ = 0;

  std::uint64_t command_bytes_ = 0, pixel_bytes_ = 0, transfers_ = 0;
};

}  // namespace scanshade::sim
