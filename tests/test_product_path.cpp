// The product path against the double-precision reference directly: what a
// panel receives (RGB565 with the depth test, in 16-line bands, the target's
// default span loop) checked pixel by pixel against the unrounded reference
// of the same shading model, not only against the core's general path.
//
// The core rounds each channel to 8 bits (within about 0.5 LSB of the
// reference: ReferenceVsCore.ScenesWithinBounds measures it) and then takes the nearest
// 5- or 6-bit code of that integer (pixel.hpp). So every packed channel must
// be the nearest code of some integer that close to the exact value: the
// nearest code of the exact value itself, except where that value lies within
// the core's 8-bit rounding of a boundary between two codes. A channel
// outside that set is a packing or kernel error the RGB888 comparison cannot
// see. (Span565 shows the scalar loop gives the same pixels as the eight
// lanes, so one of them checked here covers both.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "scanshade/core/pixel.hpp"
#include "scanshade/sim/frame_image.hpp"
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/reference.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace core = scanshade::core;
namespace sim = scanshade::sim;
namespace fs = std::filesystem;

namespace {

// The code the core stores for an 8-bit channel value t (0..255).
int code_of(int t, int channel) {
  return channel == 1 ? core::detail::quantise6.v[static_cast<std::size_t>(t)]
                      : core::detail::quantise5.v[static_cast<std::size_t>(t)];
}

// The code a PNG expansion came from (the expansion is one to one).
int code_from_expansion(std::uint8_t e8, int channel) { return channel == 1 ? e8 >> 2 : e8 >> 3; }

struct product_check {
  std::uint64_t compared = 0, outside = 0;
  double max_err = 0.0;  // |expanded code - reference| in 8-bit LSB, over the compared channels
};

product_check check(const sim::scene_desc& scene, std::uint64_t frame, double rounding) {
  sim::render_options opt;
  opt.format = core::pixel_format::rgb565;
  opt.band_lines = 16;
  sim::frame_renderer r(scene, opt);
  const sim::rgb_image im = sim::render_image(r, frame);
  const sim::reference_frame ref = sim::render_reference(scene, r.last_geometry(), frame);
  const std::vector<std::uint8_t> covered = sim::core_coverage(scene, opt, frame, im);
  product_check pc;
  for (std::size_t i = 0; i < covered.size(); ++i) {
    if (!covered[i] || !ref.covered[i]) continue;
    for (int ch = 0; ch < 3; ++ch) {
      const double v = ref.same_model[3 * i + static_cast<std::size_t>(ch)];
      const std::uint8_t e8 = im.rgb[3 * i + static_cast<std::size_t>(ch)];
      const int code = code_from_expansion(e8, ch);
      const int lo = std::max(0, static_cast<int>(std::ceil(v - rounding)));
      const int hi = std::min(255, static_cast<int>(std::floor(v + rounding)));
      bool ok = false;
      for (int t = lo; t <= hi && !ok; ++t) ok = code_of(t, ch) == code;
      ++pc.compared;
      pc.outside += ok ? 0 : 1;
      pc.max_err = std::max(pc.max_err, std::abs(static_cast<double>(e8) - v));
    }
  }
  return pc;
}

}  // namespace

TEST(ProductPath, Rgb565BandsAreTheNearestCodesOfTheReference) {
  const fs::path dir = fs::path(SCANSHADE_SOURCE_DIR) / "scenes";
  std::vector<fs::path> scenes;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".toml") scenes.push_back(e.path());
  std::sort(scenes.begin(), scenes.end());
  ASSERT_GE(scenes.size(), 5u);
  const std::pair<const char*, sim::shading_mode> modes[] = {
      {"flat", sim::shading_mode::flat}, {"gouraud", sim::shading_mode::gouraud}, {"phong", sim::shading_mode::phong}};
  // the core's 8-bit values are the exact ones rounded, plus the small error
  // of its Q16 intensities and stepping: docs/accuracy.md measures at most
  // 0.5024 LSB in the default configuration over every scene; 1/128 above
  // the rounding allows three times that excess
  constexpr double rounding = 0.5 + 1.0 / 128.0;
  for (const fs::path& path : scenes) {
    const sim::scene_desc loaded = sim::load_scene(path.string());
    for (const auto& [name, mode] : modes) {
      sim::scene_desc s = loaded;
      sim::override_shading(s, mode);
      s.output.dither = false;  // the dither moves codes on purpose (docs/scene-format.md)
      for (const std::uint64_t frame : {std::uint64_t{0}, std::uint64_t{100000}}) {
        SCOPED_TRACE(path.filename().string() + " " + name + " frame " + std::to_string(frame));
        const product_check pc = check(s, frame, rounding);
        EXPECT_GT(pc.compared, 0u);
        EXPECT_EQ(pc.outside, 0u) << "of " << pc.compared << " channels";
        std::printf("[ measured ] %s %s frame %llu: %llu channels, %llu not a nearest code, max |rgb565 - reference| %.4f LSB\n",
                    path.filename().string().c_str(), name, static_cast<unsigned long long>(frame),
                    static_cast<unsigned long long>(pc.compared), static_cast<unsigned long long>(pc.outside), pc.max_err);
      }
    }
  }
}
