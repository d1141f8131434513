// The Linux link: /dev/spidevB.C for the bytes, libgpiod lines for D/C,
// RESET, backlight and (on boards without a hardware CS) chip select.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "scanshade/hal/gpio.hpp"
#include "scanshade/hal/link.hpp"

namespace scanshade::hal {

struct spidev_config {
  std::string device = "/dev/spidev0.0";
  std::uint32_t pixel_hz = 32'000'000;
  std::uint32_t command_hz = 0;  // 0: same as pixel_hz
  std::uint8_t mode = 0;         // SPI mode 0..3 (CS-less ST7789 boards: 3)
};

inline constexpr int no_line = -1;

struct pins_config {
  std::string chip = "gpiochip0";
  int dc = 25;
  int reset = no_line;
  int backlight = no_line;
  int cs = no_line;  // software chip select, when the board has no hardware CS
  bool backlight_active_low = false;
};

// spidev's per-message limit, from /sys/module/spidev/parameters/bufsiz
// (4096 when unreadable).
std::size_t spidev_bufsiz();

class spidev_link final : public dbi_link {
 public:
  spidev_link() = default;
  ~spidev_link() override;
  spidev_link(const spidev_link&) = delete;
  spidev_link& operator=(const spidev_link&) = delete;

  status open(const spidev_config& spi, const pins_config& pins);
  void close();  // releases the lines and the device

  status transfer(dc_level level, std::span<const std::uint8_t> bytes, clock_class clock) override;
  std::size_t max_transfer() const override { return bufsiz_; }
  bool has_reset_line() const override { return reset_index_ >= 0; }
  status set_reset(bool asserted) override;
  status set_backlight(bool on) override;
  void delay_us(std::uint32_t us) override;

 private:
  int fd_ = -1;
  spidev_config spi_;
  std::size_t bufsiz_ = 4096;
  gpio_outputs lines_;
  int dc_index_ = -1, reset_index_ = -1, backlight_index_ = -1, cs_index_ = -1;
  int dc_state_ = -1;
};

}  // namespace scanshade::hal
