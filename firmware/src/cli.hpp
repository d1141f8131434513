// scanshade-fw's command line: the options over the configuration file (or
// preset), checked, and what to do with them.
#pragma once

#include <optional>
#include <string>

#include "frame_loop.hpp"
#include "fw_config.hpp"

namespace scanshade::fw {

struct command {
  fw_config cfg;
  run_options opt;
  std::string replay_log, replay_out;  // --replay LOG --out PNG
};

// Parses and checks argv. Returns nothing when the program should exit with
// `exit_code` (help printed, or a usage error reported); throws exit_with or
// config_error on bad input.
std::optional<command> parse_command_line(int argc, char** argv, int& exit_code);

}  // namespace scanshade::fw
