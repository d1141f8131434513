// Output lines (D/C, RESET, backlight, CS) on one GPIO chip through libgpiod.
// The v1 (1.6, Debian 12 / Pi OS bookworm) or v2 backend is chosen at
// configure time; without libgpiod every open() reports `unsupported`.
#pragma once

#include <memory>
#include <span>
#include <string>

#include "scanshade/hal/status.hpp"

namespace scanshade::hal {

struct line_request {
  const char* role;   // "dc", "reset", ... for messages
  unsigned offset;    // line offset on the chip
  bool initial;       // logical value at request
  bool active_low;
};

// True when this build has a libgpiod backend.
bool gpio_available();
// "v1", "v2" or "none".
const char* gpio_backend_name();

class gpio_outputs {
 public:
  gpio_outputs();
  ~gpio_outputs();
  gpio_outputs(const gpio_outputs&) = delete;
  gpio_outputs& operator=(const gpio_outputs&) = delete;

  // `chip`: a path (/dev/gpiochip0), a name (gpiochip0) or a label
  // (pinctrl-bcm2711, pinctrl-rp1). Requests every line as an output.
  status open(const std::string& chip, std::span<const line_request> lines, const char* consumer);
  // Sets line `index` (into the open() list) to a logical value.
  status set(std::size_t index, bool value);
  void release();
  bool is_open() const;

  struct backend;

 private:
  std::unique_ptr<backend> impl_;
};

}  // namespace scanshade::hal
