// scanshade-fw's configuration: the TOML file (or a preset), then flags.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "scanshade/hal/dirty.hpp"
#include "scanshade/hal/panel.hpp"
#include "scanshade/hal/spidev.hpp"

namespace scanshade::fw {

// Bad configuration: "FILE:LINE: what" (exit 2).
class config_error : public std::runtime_error {
 public:
  config_error(const std::string& file, int line, const std::string& what)
      : std::runtime_error(line > 0 ? file + ":" + std::to_string(line) + ": " + what
                                    : file + ": " + what) {}
};

enum class overlap_mode : std::uint8_t { automatic, on, off };

struct fw_config {
  std::string path;             // the config file ("" when none)
  bool simulate = false;        // display = "sim"
  hal::panel_config panel;
  hal::spidev_config spi;
  hal::pins_config pins;
  std::string scene = "pattern";  // a scene file, or "pattern" for the bring-up picture
  std::string scene_written;    // [render] scene as the file wrote it (before resolving beside the file)
  int scene_line = 0;           // its line in the file; 0 when the scene is not the file's (--scene)
  int band_lines = 24;
  hal::dirty_mode dirty = hal::dirty_mode::off;
  overlap_mode overlap = overlap_mode::automatic;
  std::uint64_t frames = 0;     // 0: until stopped
  std::uint64_t first_frame = 0;
  int transfer_overhead = 8;    // byte times a transfer costs beyond its bytes (dirty merging)
};

// Reads a config file over the defaults. Throws config_error.
fw_config load_config(const std::string& path);
// The defaults for a controller (sizes, speed), when no file is given.
fw_config default_config();
// Checks the combination (panel fits the controller, band height, ...).
// Throws config_error naming `cfg.path`.
void validate_config(const fw_config& cfg);

}  // namespace scanshade::fw
