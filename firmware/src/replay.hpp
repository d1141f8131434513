// scanshade-fw --replay: a recorded --spi-log decoded on the simulated panel.
#pragma once

#include <string>

#include "fw_config.hpp"

namespace scanshade::sim {
class panel_sim;
}

namespace scanshade::fw {

// Decodes the log at `log_path` on the simulated panel configured like
// `cfg`'s, writes the glass to `out_png` (if given), prints the counts as
// JSON with `json`. Throws exit_with (2) on a bad log or protocol faults.
int replay(const fw_config& cfg, const std::string& log_path, const std::string& out_png, bool json);

// The simulated panel's protocol faults in one line: how many, and each
// kind with its count, in the order first seen.
std::string fault_summary(const sim::panel_sim& panel, const fw_config& cfg);

}  // namespace scanshade::fw
