// scanshade-bench: Google Benchmark timings of whole frames (vertex stage,
// binning, spans, packing) on the example scenes, per shading mode.
// Usage: scanshade-bench [--benchmark_filter=...] ; run from the source tree
// or set SCANSHADE_SCENES to the scenes folder.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace {

std::string scene_path(const char* name) {
  const char* dir = std::getenv("SCANSHADE_SCENES");
  return std::string(dir ? dir : SCANSHADE_SCENES_DIR) + "/" + name;
}

void render_frames(benchmark::State& state, const char* scene, scanshade::sim::shading_mode mode,
                   scanshade::sim::pixel_format format, int band_lines, double phong_tolerance = -1.0) {
  scanshade::sim::scene_desc desc = scanshade::sim::load_scene(scene_path(scene));
  scanshade::sim::override_shading(desc, mode);
  scanshade::sim::render_options opt;
  opt.format = format;
  opt.band_lines = band_lines;
  opt.numeric.phong_tolerance = phong_tolerance;
  scanshade::sim::frame_renderer r(desc, opt);
  std::uint64_t frame = 0;
  std::uint64_t pixels = 0;
  for (auto _ : state) {
    const auto st = r.render(frame++, nullptr);
    pixels += st.pixels_shaded;
    benchmark::ClobberMemory();
  }
  state.counters["pixels_per_frame"] = static_cast<double>(pixels) / static_cast<double>(state.iterations());
  state.SetLabel(r.instantiation());
}

using scanshade::sim::pixel_format;
using scanshade::sim::shading_mode;

}  // namespace

BENCHMARK_CAPTURE(render_frames, bench_sphere_flat, "bench-sphere.toml", shading_mode::flat, pixel_format::rgb565, 0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(render_frames, bench_sphere_gouraud, "bench-sphere.toml", shading_mode::gouraud, pixel_format::rgb565, 0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(render_frames, bench_sphere_phong, "bench-sphere.toml", shading_mode::phong, pixel_format::rgb565, 0)->Unit(benchmark::kMicrosecond);
// fast Phong (span_phong_fast.hpp) at 1 and 2 LSB against per-pixel Phong
BENCHMARK_CAPTURE(render_frames, bench_sphere_phong_fast1, "bench-sphere.toml", shading_mode::phong, pixel_format::rgb565, 0, 1.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(render_frames, bench_sphere_phong_fast2, "bench-sphere.toml", shading_mode::phong, pixel_format::rgb565, 0, 2.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(render_frames, bench_sphere_gouraud_band24, "bench-sphere.toml", shading_mode::gouraud, pixel_format::rgb565, 24)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(render_frames, bench_sphere_gouraud_band16, "bench-sphere.toml", shading_mode::gouraud, pixel_format::rgb565, 16)->Unit(benchmark::kMicrosecond);
// the same sphere as quads (triangulate = false), against bench_sphere_gouraud
BENCHMARK_CAPTURE(render_frames, bench_sphere_quads_gouraud, "../tests/data/bench-sphere-quads.toml", shading_mode::gouraud, pixel_format::rgb565, 0)->Unit(benchmark::kMicrosecond);
// the sphere with four times the triangles (64 x 32 segments, 3,968 triangles), against bench_sphere_gouraud
BENCHMARK_CAPTURE(render_frames, bench_sphere64_gouraud, "../tests/data/bench-sphere-64.toml", shading_mode::gouraud, pixel_format::rgb565, 0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(render_frames, torus_phong, "torus.toml", shading_mode::phong, pixel_format::rgb565, 0)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
