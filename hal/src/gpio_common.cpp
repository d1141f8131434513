#include <algorithm>
#include <cerrno>
#include <filesystem>

#include "gpio_backend.hpp"

namespace scanshade::hal::detail {

int resolve_chip(const std::string& spec, chip_info& out, std::string& available) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (spec.find('/') != std::string::npos || fs::exists("/dev/" + spec, ec)) {
    const std::string path = spec.find('/') != std::string::npos ? spec : "/dev/" + spec;
    const int err = probe_chip(path, out);
    if (err != ENOENT) return err;
  }
  // By label: the Pi 5 renumbered the chips, labels stay.
  std::vector<std::string> paths;
  for (const auto& e : fs::directory_iterator("/dev", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("gpiochip", 0) == 0) paths.push_back(e.path().string());
  }
  std::sort(paths.begin(), paths.end());
  int first_err = 0;
  for (const std::string& p : paths) {
    chip_info c;
    const int err = probe_chip(p, c);
    if (err) {
      if (!first_err) first_err = err;
      continue;
    }
    if (!available.empty()) available += ", ";
    available += fs::path(p).filename().string() + " [" + c.label + "]";
    if (c.label == spec) {
      out = c;
      return 0;
    }
  }
  // Chips we could not open for permission reasons explain more than "missing".
  return first_err == EACCES || first_err == EPERM ? first_err : ENOENT;
}

}  // namespace scanshade::hal::detail
