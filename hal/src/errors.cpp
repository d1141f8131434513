#include "scanshade/hal/errors.hpp"

#include <cerrno>
#include <cstring>

#include "scanshade/hal/status.hpp"

namespace scanshade::hal {

errc errc_from_errno(int err) {
  switch (err) {
    case 0: return errc::ok;
    case ENOENT: case ENODEV: case ENXIO: return errc::not_found;
    case EACCES: case EPERM: return errc::permission_denied;
    case EBUSY: return errc::busy;
    case EINVAL: case ERANGE: return errc::invalid_argument;
    case ENOSYS: case ENOTSUP: case ENOTTY: return errc::unsupported;
    default: return errc::io_error;
  }
}

namespace {
std::string str(std::string_view s) { return std::string(s); }
}  // namespace

std::string spidev_open_message(std::string_view device, int err) {
  const std::string dev = str(device);
  switch (err) {
    case ENOENT:
    case ENODEV:
    case ENXIO:
      return dev + " does not exist: enable SPI (on a Raspberry Pi add dtparam=spi=on to "
                   "/boot/firmware/config.txt and reboot, or run raspi-config > Interface "
                   "Options > SPI) and check the bus and chip-select numbers in spidevB.C";
    case EACCES:
    case EPERM:
      return "permission denied opening " + dev +
             ": add the user to the spi group (sudo usermod -aG spi,gpio $USER, then log in "
             "again) or run the service as a user in that group";
    case EBUSY:
      return dev + " is busy: another program (or a kernel display driver such as fbtft) "
                   "holds it; stop it or remove its dtoverlay";
    default:
      return "cannot open " + dev + ": " + std::strerror(err);
  }
}

std::string spidev_ioctl_message(std::string_view device, std::string_view what, int err) {
  std::string m = str(what) + " on " + str(device) + " failed: " + std::strerror(err);
  if (err == EMSGSIZE)
    m += " (a transfer exceeded spidev's bufsiz; raise spidev.bufsiz= on the kernel command line)";
  else if (err == EINVAL)
    m += " (the SPI controller rejects this setting: check spi.mode and spi.speed_hz)";
  return m;
}

std::string gpio_chip_message(std::string_view chip, int err, std::string_view available) {
  const std::string avail =
      available.empty() ? std::string(" (no GPIO chips found under /dev)")
                        : " (available: " + str(available) + ")";
  switch (err) {
    case ENOENT:
    case ENODEV:
      return "no GPIO chip \"" + str(chip) + "\"" + avail +
             ": set gpio.chip to one of them, by path or label";
    case EACCES:
    case EPERM:
      return "permission denied opening GPIO chip \"" + str(chip) +
             "\": add the user to the gpio group (sudo usermod -aG gpio $USER, then log in again)";
    case ENOSYS:
      return "this build has no libgpiod: install libgpiod-dev, reconfigure and rebuild "
             "scanshade, or use --display sim";
    default:
      return "cannot open GPIO chip \"" + str(chip) + "\": " + std::strerror(err);
  }
}

std::string gpio_line_message(std::string_view chip, unsigned offset, std::string_view role,
                              int err, std::string_view consumer, unsigned chip_lines) {
  const std::string what = "GPIO line " + std::to_string(offset) + " (" + str(role) + ") on " +
                           str(chip);
  switch (err) {
    case EBUSY:
      return what + " is busy: held by consumer \"" +
             (consumer.empty() ? std::string("unknown") : str(consumer)) +
             "\"; stop that program (or remove the overlay that claims it) or wire " + str(role) +
             " to a free line";
    case EINVAL:
    case ENOENT:
    case ENODEV:
      return what + " does not exist: the chip has " + std::to_string(chip_lines) +
             " lines (0.." + std::to_string(chip_lines == 0 ? 0 : chip_lines - 1) +
             "); check gpio." + str(role) + " and gpio.chip";
    case EACCES:
    case EPERM:
      return "permission denied requesting " + what +
             ": add the user to the gpio group (sudo usermod -aG gpio $USER, then log in again)";
    default:
      return "cannot request " + what + ": " + std::strerror(err);
  }
}

}  // namespace scanshade::hal
