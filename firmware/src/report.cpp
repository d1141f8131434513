#include "report.hpp"

#include <cstdio>

namespace scanshade::fw {

std::string json_report(const run_summary& s) {
  const double f = s.frames ? static_cast<double>(s.frames) : 1.0;
  char text[1024];
  std::snprintf(
      text, sizeof text,
      "{\"frames\": %llu, \"fps\": %.2f, \"render_ms_per_frame\": %.3f, "
      "\"spi_bytes_per_frame\": %.0f, \"spi_ms_per_frame\": %.3f, \"display\": \"%s\", "
      "\"controller\": \"%s\", \"width\": %d, \"height\": %d, \"rotation\": %d, "
      "\"band_lines\": %d, \"dirty\": \"%s\", \"overlap\": %s, \"spi_init_bytes\": %llu, "
      "\"rectangles_per_frame\": %.2f, \"rss_kb_first_frame\": %ld, \"rss_kb_end\": %ld, "
      "\"protocol_faults\": %llu}\n",
      static_cast<unsigned long long>(s.frames), s.wall_ms > 0 ? static_cast<double>(s.frames) * 1000.0 / s.wall_ms : 0.0,
      s.render_ms / f, static_cast<double>(s.frame_bytes) / f, s.frame_spi_ms / f, s.simulated ? "sim" : "hardware",
      s.controller.c_str(), s.width, s.height, s.rotation, s.band_lines, s.dirty.c_str(), s.overlap ? "true" : "false",
      static_cast<unsigned long long>(s.init_bytes), static_cast<double>(s.rectangles) / f, s.rss_kb_first_frame,
      s.rss_kb_end, static_cast<unsigned long long>(s.protocol_faults));
  return text;
}

}  // namespace scanshade::fw
