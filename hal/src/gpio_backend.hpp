// Internal: what the libgpiod backends (v1, v2, none) share.
#pragma once

#include <string>
#include <vector>

namespace scanshade::hal::detail {

struct chip_info {
  std::string path;   // /dev/gpiochipN
  std::string label;  // pinctrl-bcm2711, ...
  unsigned lines = 0;
};

// Backend hook: reads one chip's label and line count; 0 or an errno.
int probe_chip(const std::string& path, chip_info& out);

// Finds `spec` (path, gpiochipN or label). 0 and the chip, or an errno and
// `available` listing the chips seen ("gpiochip0 [pinctrl-bcm2711], ...").
int resolve_chip(const std::string& spec, chip_info& out, std::string& available);

}  // namespace scanshade::hal::detail
