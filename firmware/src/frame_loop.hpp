// scanshade-fw's frame loop: the panel (spidev or the simulated one) brought
// up, frames drawn and sent band by band (through the band pipeline when
// overlapping), then the panel darkened and put to sleep.
#pragma once

#include <string>

#include "fw_config.hpp"

namespace scanshade::fw {

struct run_options {
  bool json = false;
  bool window = false;  // --display window: the simulated panel's glass in a window
  std::string out_dir, spi_log;
};

// SIGINT and SIGTERM end the loop after the band in flight.
void install_stop_handlers();

// Throws exit_with on bad input (2) and device trouble (3).
int run(const fw_config& cfg, const run_options& opt);

}  // namespace scanshade::fw
