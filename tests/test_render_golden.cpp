// Golden images: every scene in scenes/ rendered by the fixed-point core
// (sim::frame_renderer, rgb888) at a few animation frames, compared with the
// PNGs committed in tests/data/golden/ by measured error: the largest
// per-channel difference and the number of differing pixels. The core is
// deterministic integer code, so the bound is 0 differing pixels; the
// generic instantiation and a banded render must give the same image.
//
// An intended numeric change regenerates the goldens with
// scripts/update-goldens.sh (SCANSHADE_UPDATE_GOLDENS=1 makes this test
// write them instead of comparing); review the new images before committing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "scanshade/sim/frame_image.hpp"
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/png_io.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace {

namespace fs = std::filesystem;
using namespace scanshade;

const fs::path scenes_dir = fs::path(SCANSHADE_SOURCE_DIR) / "scenes";
const fs::path golden_dir = fs::path(SCANSHADE_TEST_DATA) / "golden";
constexpr std::uint64_t frames[] = {0, 45};

bool updating() {
  const char* e = std::getenv("SCANSHADE_UPDATE_GOLDENS");
  return e != nullptr && std::string(e) == "1";
}

std::vector<std::string> scene_names() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(scenes_dir))
    if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string golden_name(const std::string& scene, std::uint64_t frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "-f%04llu.png", static_cast<unsigned long long>(frame));
  return scene + buf;
}

sim::rgb_image render(const sim::scene_desc& d, std::uint64_t frame, bool specialise, int band_lines) {
  sim::render_options opt;
  opt.format = sim::pixel_format::rgb888;
  opt.specialise = specialise;
  opt.band_lines = band_lines;
  sim::frame_renderer r(d, opt);
  return sim::render_image(r, frame);
}

struct difference {
  int max_abs = 0;
  std::size_t pixels = 0;
  int first_x = -1, first_y = -1;
};

difference compare(const sim::rgb_image& a, const std::vector<std::uint8_t>& b) {
  difference d;
  for (std::size_t p = 0; p < static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height); ++p) {
    int m = 0;
    for (std::size_t c = 0; c < 3; ++c) m = std::max(m, std::abs(a.rgb[3 * p + c] - b[3 * p + c]));
    if (m > 0) {
      if (d.pixels == 0) {
        d.first_x = static_cast<int>(p % static_cast<std::size_t>(a.width));
        d.first_y = static_cast<int>(p / static_cast<std::size_t>(a.width));
      }
      ++d.pixels;
      d.max_abs = std::max(d.max_abs, m);
    }
  }
  return d;
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, MatchesTheCommittedImage) {
  const std::string name = GetParam();
  const sim::scene_desc d = sim::load_scene((scenes_dir / (name + ".toml")).string());
  for (std::uint64_t frame : frames) {
    const fs::path golden = golden_dir / golden_name(name, frame);
    const sim::rgb_image img = render(d, frame, true, 0);
    if (updating()) {
      fs::create_directories(golden_dir);
      sim::write_png_rgb8(golden.string(), img.width, img.height, img.rgb.data());
      std::printf("wrote %s\n", golden.string().c_str());
      continue;
    }
    ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run scripts/update-goldens.sh and review the image";
    int w = 0, h = 0;
    const std::vector<std::uint8_t> want = sim::read_png_rgb8(golden.string(), w, h);
    ASSERT_EQ(w, img.width);
    ASSERT_EQ(h, img.height);
    const difference diff = compare(img, want);
    std::printf("%s frame %llu: %zu pixels differ, max |diff| %d\n", name.c_str(), static_cast<unsigned long long>(frame),
                diff.pixels, diff.max_abs);
    EXPECT_EQ(diff.pixels, 0u) << name << " frame " << frame << ": " << diff.pixels << " pixels differ from " << golden
                               << ", max |diff| " << diff.max_abs << " LSB, first at (" << diff.first_x << ","
                               << diff.first_y << ")";
    // every instantiation and band height draws the same pixels
    const difference generic = compare(render(d, frame, false, 0), img.rgb);
    EXPECT_EQ(generic.pixels, 0u) << name << " frame " << frame << ": the generic instantiation differs in " << generic.pixels
                                  << " pixels, max " << generic.max_abs;
    const difference banded = compare(render(d, frame, true, 16), img.rgb);
    EXPECT_EQ(banded.pixels, 0u) << name << " frame " << frame << ": 16-line bands differ in " << banded.pixels
                                 << " pixels, max " << banded.max_abs;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, Golden, ::testing::ValuesIn(scene_names()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string s = i.param;
                           for (char& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

TEST(Golden, EveryGoldenHasAScene) {
  // a golden left behind by a removed or renamed scene is an error too
  const std::vector<std::string> names = scene_names();
  for (const auto& e : fs::directory_iterator(golden_dir)) {
    const std::string f = e.path().filename().string();
    const auto dash = f.rfind("-f");
    ASSERT_NE(dash, std::string::npos) << f;
    EXPECT_TRUE(std::find(names.begin(), names.end(), f.substr(0, dash)) != names.end())
        << f << " has no scene in scenes/: remove it or run scripts/update-goldens.sh";
  }
}

}  // namespace
