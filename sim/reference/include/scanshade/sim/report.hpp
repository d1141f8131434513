// The error-against-run-time report (`scanshade-sim report`): every scene in
// every shading mode and numeric configuration the core offers, timed in
// rgb565 (what the panel gets) and compared in rgb888 with the
// double-precision references (see reference.hpp for the error definitions).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/reference.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace scanshade::sim {

struct report_config {
  std::string name;          // "default", "span_bits=8", ..., "default@frame100000"
  numeric_config numeric{};
  std::uint64_t frame = 0;
  bool phong_only = false;   // a configuration of Phong alone (fast Phong): not run for flat and Gouraud
};

// default (span 16, 2 Newton steps, 1024-entry table); span_bits 8/12/20;
// Newton 0/1; specular_table 64/256; the default at frame 100000; and fast
// Phong at tolerances 1, 2, 4 and 8 LSB (Phong only).
std::vector<report_config> report_configs();

struct report_row {
  std::string scene, mode, config;
  double ms_per_frame = 0.0;  // median of the timed rgb565 renders
  int timed_frames = 0;
  std::string instantiation;  // core instantiation used
  error_stats same_model;     // vs the same-model reference
  error_stats model;          // vs the ideal (per-pixel Phong)
};

// One row: `scene` already has the mode applied. `timed` renders (>= 5) after
// one warm-up.
report_row measure_row(const scene_desc& scene, const std::string& scene_name, const std::string& mode,
                       const report_config& config, int timed = 31);

std::string report_json(const std::vector<report_row>& rows);
// `command`: what produced the report; `machine`: the machine class.
std::string report_markdown(const std::vector<report_row>& rows, const std::string& command, const std::string& machine,
                            const std::string& plot_file);
// max_abs_err against ms_per_frame, log scales, a labelled mark per row, the
// Pareto front (no other row both faster and more accurate) drawn.
std::string report_svg(const std::vector<report_row>& rows);

// A description of this machine: CPU model, core count, OS, architecture.
std::string machine_class();

// Writes the whole file or nothing (temporary file + rename).
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace scanshade::sim
