// libgpiod 2.x (Debian 13 and newer distributions).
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
  gpiod_chip_info* ci = gpiod_chip_get_info(chip);
  int err = 0;
  if (ci) {
    out.path = path;
    out.label = gpiod_chip_info_get_label(ci);
    out.lines = static_cast<unsigned>(gpiod_chip_info_get_num_lines(ci));
    gpiod_chip_info_free(ci);
  } else {
    err = errno ? errno : EIO;
  }
  gpiod_chip_close(chip);
  return err;
}

struct gpio_outputs::backend {
  gpiod_chip* chip = nullptr;
  struct held {
    gpiod_line_request* request;
    unsigned offset;
  };
  std::vector<held> lines;
  ~backend() {
    for (held& h : lines) gpiod_line_request_release(h.request);
    if (chip) gpiod_chip_close(chip);
  }
};

bool gpio_available() { return true; }
const char* gpio_backend_name() { return "v2"; }

gpio_outputs::gpio_outputs() = default;
gpio_outputs::~gpio_outputs() = default;
bool gpio_outputs::is_open() const { return impl_ != nullptr; }
void gpio_outputs::release() { impl_.reset(); }

namespace {
// One request per line, so a busy line can be named.
gpiod_line_request* request_one(gpiod_chip* chip, const line_request& r, const char* consumer) {
  gpiod_line_settings* s = gpiod_line_settings_new();
  gpiod_line_config* lc = gpiod_line_config_new();
  gpiod_request_config* rc = gpiod_request_config_new();
  gpiod_line_request* req = nullptr;
  if (s && lc && rc) {
    gpiod_line_settings_set_direction(s, GPIOD_LINE_DIRECTION_OUTPUT);
    gpiod_line_settings_set_active_low(s, r.active_low);
    gpiod_line_settings_set_output_value(
        s, r.initial ? GPIOD_LINE_VALUE_ACTIVE : GPIOD_LINE_VALUE_INACTIVE);
    const unsigned int offset = r.offset;
    if (gpiod_line_config_add_line_settings(lc, &offset, 1, s) == 0) {
      gpiod_request_config_set_consumer(rc, consumer);
      req = gpiod_chip_request_lines(chip, rc, lc);
    }
  }
  const int err = errno;
  gpiod_request_config_free(rc);
  gpiod_line_config_free(lc);
  gpiod_line_settings_free(s);
  errno = err;
  return req;
}
}  // namespace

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
    gpiod_line_request* req = request_one(b->chip, r, consumer);
    if (!req) {
      const int err = errno;
      std::string holder;
      if (gpiod_line_info* li = gpiod_chip_get_line_info(b->chip, r.offset)) {
        if (const char* c = gpiod_line_info_get_consumer(li)) holder = c;
        gpiod_line_info_free(li);
      }
      return status::failure(errc_from_errno(err), err,
                             gpio_line_message(chip_spec, r.offset, r.role, err, holder, info.lines));
    }
    b->lines.push_back({req, r.offset});
  }
  impl_ = std::move(b);
  return {};
}

status gpio_outputs::set(std::size_t index, bool value) {
  if (!impl_ || index >= impl_->lines.size())
    return status::failure(errc::invalid_argument, EINVAL, "GPIO line not requested");
  const auto& h = impl_->lines[index];
  if (gpiod_line_request_set_value(h.request, h.offset,
                                   value ? GPIOD_LINE_VALUE_ACTIVE : GPIOD_LINE_VALUE_INACTIVE) < 0) {
    const int err = errno;
    return status::failure(errc_from_errno(err), err, "setting a GPIO line failed");
  }
  return {};
}

}  // namespace scanshade::hal
