// The scanshade-sim commands (docs/tools.md) behind the command line: main.cpp
// parses the options into these arguments, and the tests call the commands
// directly to see what they did.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "scanshade/sim/frame_renderer.hpp"

namespace scanshade::sim {

// A combination of options that cannot be used (exit 2).
struct usage_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct render_args {
  std::string scene;
  std::string out;
  std::string out_dir;
  std::uint64_t frames = 1;
  std::uint64_t first_frame = 0;
  std::string mode;
  std::string pixel_format_name = "rgb565";
  int band_lines = 0;
  bool json = false;
  int repeat = 0;            // --repeat N: timed renders of the one frame (0: 15 with --json, else none)
  bool reference = false;    // --reference
  std::string error_map;     // --error-map FILE.png
  numeric_config numeric{};  // --span-bits, --newton-steps, --specular-table
};

// What `render` did, for the tests.
struct render_outcome {
  std::uint64_t renders = 0;  // calls of the fixed-point renderer (frames and timing)
  std::vector<std::string> written;  // the PNG files written, in order
};

// `scanshade-sim render`: writes the PNGs, prints the JSON (or the reference
// summary, or the time with --repeat) to `out`. Throws input_error or
// usage_error (exit 2) before anything is written.
render_outcome run_render(const render_args& a, std::ostream& out);

struct report_args {
  std::vector<std::string> scenes;
  bool json = false;
  std::string markdown;
  std::string plot;
  int timed_frames = 31;
  std::string command;  // what produced the report, for the Markdown (default: this command line)
};

// `scanshade-sim report`; `command_line` is named in the Markdown unless
// --command says otherwise.
int run_report(const report_args& a, const std::string& command_line, std::ostream& out);

// One word of a command line as a POSIX shell reads it back: unchanged when
// it has no character the shell treats specially, else single-quoted.
std::string shell_quote(const std::string& word);

}  // namespace scanshade::sim
