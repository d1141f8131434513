// errno -> one line a person can act on. Kept apart from the device code so
// the mapping is unit-tested without hardware.
#pragma once

#include <string>
#include <string_view>

namespace scanshade::hal {

// open() of /dev/spidevB.C failed with `err`.
std::string spidev_open_message(std::string_view device, int err);
// An ioctl (`what`: "SPI_IOC_WR_MODE", ...) on an open spidev failed.
std::string spidev_ioctl_message(std::string_view device, std::string_view what, int err);
// A GPIO chip could not be found or opened. `available` lists the chips seen.
std::string gpio_chip_message(std::string_view chip, int err, std::string_view available);
// A line could not be requested. `consumer` is who holds it (may be empty).
std::string gpio_line_message(std::string_view chip, unsigned offset, std::string_view role,
                              int err, std::string_view consumer, unsigned chip_lines);

}  // namespace scanshade::hal
