// Built without libgpiod: only the simulated display works.
#include <cerrno>

#include "gpio_backend.hpp"
#include "scanshade/hal/errors.hpp"
#include "scanshade/hal/gpio.hpp"

namespace scanshade::hal {

int detail::probe_chip(const std::string&, chip_info&) { return ENOSYS; }

struct gpio_outputs::backend {};

bool gpio_available() { return false; }
const char* gpio_backend_name() { return "none"; }

gpio_outputs::gpio_outputs() = default;
gpio_outputs::~gpio_outputs() = default;
bool gpio_outputs::is_open() const { return false; }
void gpio_outputs::release() {}

status gpio_outputs::open(const std::string& chip, std::span<const line_request>, const char*) {
  return status::failure(errc::unsupported, ENOSYS, gpio_chip_message(chip, ENOSYS, ""));
}

status gpio_outputs::set(std::size_t, bool) {
  return status::failure(errc::unsupported, ENOSYS, "this build has no libgpiod");
}

}  // namespace scanshade::hal
