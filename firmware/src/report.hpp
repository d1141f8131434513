// scanshade-fw --json: the run's one-line summary.
#pragma once

#include <cstdint>
#include <string>

namespace scanshade::fw {

struct run_summary {
  std::uint64_t frames = 0;
  double wall_ms = 0;             // the frame loop, window hold excluded
  double render_ms = 0;           // drawing, waits for the SPI excluded
  std::uint64_t frame_bytes = 0;  // SPI bytes after init
  double frame_spi_ms = 0;        // their wire time at the configured clocks
  bool simulated = false;
  std::string controller;
  int width = 0, height = 0, rotation = 0, band_lines = 0;
  std::string dirty;
  bool overlap = false;
  std::uint64_t init_bytes = 0;
  std::uint64_t rectangles = 0;
  long rss_kb_first_frame = 0, rss_kb_end = 0;
  std::uint64_t protocol_faults = 0;
};

// Per-frame figures are totals divided by the frame count (by 1 for none).
std::string json_report(const run_summary& s);

}  // namespace scanshade::fw
