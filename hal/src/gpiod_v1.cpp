// libgpiod 1.6 (Debian 12, Raspberry Pi OS bookworm).
#include <gpiod.h>

#include <cerrno>
#include <vector>

#include "gpio_backend.hpp"
#include "scanshade/hal/errors.hpp"
#include "scanshade/hal/gpio.hpp"

namespace scanshade::hal {

int detail::probe_chip(const std::string& path, chip_info& out) {
  gpiod_chip* chip = gpiod_chip_open(path.c_str());
  if (!chip) return errno ? errno : ENOENT;
  out.path = path;
  out.label = gpiod_chip_label(chip);
  out.lines = gpiod_chip_num_lines(chip);
  gpiod_chip_close(chip);
  return 0;
}

struct gpio_outputs::backend {
  gpiod_chip* chip = nullptr;
  std::vector<gpiod_line*> lines;
  ~backend() {
    for (gpiod_line* l : lines) gpiod_line_release(l);
    if (chip) gpiod_chip_close(chip);
  }
};

bool gpio_available() { return true; }
const char* gpio_backend_name() { return "v1"; }

gpio_outputs::gpio_outputs() = default;
gpio_outputs::~gpio_outputs() = default;
bool gpio_outputs::is_open() const { return impl_ != nullptr; }
void gpio_outputs::release() { impl_.reset(); }

status gpio_outputs::open(const std::string& chip_spec, std::span<const line_request> lines,
                          const char* consumer) {
  release();
  detail::chip_info info;
  std::string available;
  if (int err = detail::resolve_chip(chip_spec, info, available))
    return status::failure(errc_from_errno(err), err, gpio_chip_message(chip_spec, err, available));
  auto b = std::make_unique<backend>();
  b->chip = gpiod_chip_open(info.path.c_str());
  if (!b->chip) {
    const int err = errno;
    return status::failure(errc_from_errno(err), err, gpio_chip_message(chip_spec, err, available));
  }
  for (const line_request& r : lines) {
    if (r.offset >= info.lines)
      return status::failure(errc::not_found, EINVAL,
                             gpio_line_message(chip_spec, r.offset, r.role, EINVAL, "", info.lines));
    gpiod_line* line = gpiod_chip_get_line(b->chip, r.offset);
    const int flags = r.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
    if (!line || gpiod_line_request_output_flags(line, consumer, flags, r.initial ? 1 : 0) < 0) {
      const int err = errno;
      std::string holder;
      if (line && gpiod_line_update(line) == 0 && gpiod_line_consumer(line))
        holder = gpiod_line_consumer(line);
      return status::failure(errc_from_errno(err), err,
                             gpio_line_message(chip_spec, r.offset, r.role, err, holder, info.lines));
    }
    b->lines.push_back(line);
  }
  impl_ = std::move(b);
  return {};
}

status gpio_outputs::set(std::size_t index, bool value) {
  if (!impl_ || index >= impl_->lines.size())
    return status::failure(errc::invalid_argument, EINVAL, "GPIO line not requested");
  if (gpiod_line_set_value(impl_->lines[index], value ? 1 : 0) < 0) {
    const int err = errno;
    return status::failure(errc_from_errno(err), err, "setting a GPIO line failed");
  }
  return {};
}

}  // namespace scanshade::hal
