#include "scanshade/hal/spidev.hpp"

#include <fcntl.h>
#include <linux/spi/spidev.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>
#include <fstream>
#include <vector>

#include "scanshade/hal/errors.hpp"

namespace scanshade::hal {

std::size_t spidev_bufsiz() {
  std::ifstream f("/sys/module/spidev/parameters/bufsiz");
  std::size_t n = 0;
  if (f >> n && n > 0) return n;
  return 4096;
}

spidev_link::~spidev_link() { close(); }

void spidev_link::close() {
  lines_.release();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  dc_index_ = reset_index_ = backlight_index_ = cs_index_ = -1;
}

status spidev_link::open(const spidev_config& spi, const pins_config& pins) {
  close();
  spi_ = spi;
  if (spi_.command_hz == 0) spi_.command_hz = spi_.pixel_hz;
  fd_ = ::open(spi.device.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0) {
    const int err = errno;
    return status::failure(errc_from_errno(err), err, spidev_open_message(spi.device, err));
  }
  auto fail = [&](const char* what) {
    const int err = errno;
    close();
    return status::failure(errc_from_errno(err), err, spidev_ioctl_message(spi.device, what, err));
  };
  std::uint8_t mode = spi.mode, bits = 8;
  std::uint32_t speed = spi.pixel_hz;
  if (ioctl(fd_, SPI_IOC_WR_MODE, &mode) < 0) return fail("SPI_IOC_WR_MODE");
  if (ioctl(fd_, SPI_IOC_WR_BITS_PER_WORD, &bits) < 0) return fail("SPI_IOC_WR_BITS_PER_WORD");
  if (ioctl(fd_, SPI_IOC_WR_MAX_SPEED_HZ, &speed) < 0) return fail("SPI_IOC_WR_MAX_SPEED_HZ");
  bufsiz_ = spidev_bufsiz();

  std::vector<line_request> req;
  auto add = [&](int offset, const char* role, bool initial, bool active_low) {
    if (offset < 0) return -1;
    req.push_back({role, static_cast<unsigned>(offset), initial, active_low});
    return static_cast<int>(req.size() - 1);
  };
  dc_index_ = add(pins.dc, "dc", false, false);
  reset_index_ = add(pins.reset, "reset", false, true);  // logical 1 = held in reset
  backlight_index_ = add(pins.backlight, "backlight", false, pins.backlight_active_low);
  cs_index_ = add(pins.cs, "cs", false, true);
  if (dc_index_ < 0) {
    close();
    return status::failure(errc::invalid_argument, EINVAL,
                           "gpio.dc is required: 4-wire SPI panels need the D/C line");
  }
  if (status s = lines_.open(pins.chip, req, "scanshade-fw"); !s) {
    close();
    return s;
  }
  dc_state_ = 0;
  return {};
}

status spidev_link::transfer(dc_level level, std::span<const std::uint8_t> bytes,
                             clock_class clock) {
  if (fd_ < 0) return status::failure(errc::io_error, EBADF, "SPI device not open");
  const int want = level == dc_level::data ? 1 : 0;
  if (want != dc_state_) {
    if (status s = lines_.set(static_cast<std::size_t>(dc_index_), want != 0); !s) return s;
    dc_state_ = want;
  }
  if (cs_index_ >= 0)
    if (status s = lines_.set(static_cast<std::size_t>(cs_index_), true); !s) return s;
  spi_ioc_transfer tr{};
  tr.tx_buf = reinterpret_cast<std::uintptr_t>(bytes.data());
  tr.len = static_cast<std::uint32_t>(bytes.size());
  tr.speed_hz = clock == clock_class::command ? spi_.command_hz : spi_.pixel_hz;
  tr.bits_per_word = 8;
  int rc;
  do {
    rc = ioctl(fd_, SPI_IOC_MESSAGE(1), &tr);
  } while (rc < 0 && errno == EINTR);
  const int err = errno;
  if (cs_index_ >= 0) (void)lines_.set(static_cast<std::size_t>(cs_index_), false);
  if (rc < 0)
    return status::failure(errc_from_errno(err), err,
                           spidev_ioctl_message(spi_.device, "SPI_IOC_MESSAGE", err));
  return {};
}

status spidev_link::set_reset(bool asserted) {
  if (reset_index_ < 0) return {};
  return lines_.set(static_cast<std::size_t>(reset_index_), asserted);
}

status spidev_link::set_backlight(bool on) {
  if (backlight_index_ < 0) return {};
  return lines_.set(static_cast<std::size_t>(backlight_index_), on);
}

void spidev_link::delay_us(std::uint32_t us) {
  timespec t{static_cast<time_t>(us / 1'000'000), static_cast<long>(us % 1'000'000) * 1000};
  while (nanosleep(&t, &t) < 0 && errno == EINTR) {
  }
}

}  // namespace scanshade::hal
