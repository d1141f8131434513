// scanshade-fw: renders a scene in bands and flushes each band to an SPI
// panel (or the simulated one), frame after frame, until told to stop. The
// parts: cli (the command line), frame_loop (the panel and the frames),
// band_source (the scene through the core's frame driver, or the pattern),
// band_pipeline (draw one band while the last is sent), replay (--replay)
// and report (--json).
#include <cstdio>

#include "cli.hpp"
#include "frame_loop.hpp"
#include "fw_exit.hpp"
#include "replay.hpp"

using namespace scanshade;

int main(int argc, char** argv) {
  try {
    int exit_code = 0;
    const std::optional<fw::command> cmd = fw::parse_command_line(argc, argv, exit_code);
    if (!cmd) return exit_code;
    if (!cmd->replay_log.empty()) return fw::replay(cmd->cfg, cmd->replay_log, cmd->replay_out, cmd->opt.json);
    fw::install_stop_handlers();
    return fw::run(cmd->cfg, cmd->opt);
  } catch (const fw::config_error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return fw::exit_bad_input;
  } catch (const fw::exit_with& e) {
    std::fprintf(stderr, "error: %s\n", e.message.c_str());
    return e.code;
  }
}
