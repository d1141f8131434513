// Facing and depth ties (issue 15, items 1-3): a mirrored mesh is the same
// mesh, two-sided closed meshes look like single-sided ones, and the core and
// the double-precision reference decide depth ties the same way.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "scanshade/sim/frame_image.hpp"
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/reference.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace {

namespace fs = std::filesystem;
using namespace scanshade;
using namespace scanshade::sim;

const fs::path data_dir = fs::path(SCANSHADE_TEST_DATA) / "facing";
const fs::path scenes_dir = fs::path(SCANSHADE_SOURCE_DIR) / "scenes";

rgb_image render(const scene_desc& d, std::uint64_t frame = 0, pixel_format format = pixel_format::rgb888,
                 int band_lines = 0) {
  render_options opt;
  opt.format = format;
  opt.band_lines = band_lines;
  frame_renderer r(d, opt);
  return render_image(r, frame);
}

struct difference {
  std::size_t pixels = 0;
  int max_abs = 0;
};

difference compare(const rgb_image& a, const rgb_image& b) {
  difference d;
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  for (std::size_t p = 0; p < static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height); ++p) {
    int m = 0;
    for (std::size_t c = 0; c < 3; ++c) m = std::max(m, std::abs(a.rgb[3 * p + c] - b.rgb[3 * p + c]));
    if (m > 0) ++d.pixels;
    d.max_abs = std::max(d.max_abs, m);
  }
  return d;
}

}  // namespace

// Item 1: scale = [-1, 1, 1] mirrors the sphere in x, and the UV sphere is
// symmetric under that mirror, so with `two_sided` (as the docs recommended
// for a negative scale) and without it the picture is the one of the
// unmirrored sphere drawn the same way, pixel for pixel, in every shading mode,
// and the reference (which decides facing itself) agrees.
// (Before the fix the mirrored faces counted as back faces: lit from inside,
// 22153 pixels different in Phong.)
TEST(Facing, MirroredSphereIsTheSameSphere) {
  const scene_desc base = load_scene((data_dir / "mirrored-sphere.toml").string());
  for (shading_mode mode : {shading_mode::flat, shading_mode::gouraud, shading_mode::phong}) {
    for (bool two_sided : {true, false}) {
      scene_desc plain = base;
      override_shading(plain, mode);
      plain.objects[0].two_sided = two_sided;
      const rgb_image want = render(plain);
      scene_desc mirrored = plain;
      mirrored.objects[0].scale = glm::dvec3(-1.0, 1.0, 1.0);
      SCOPED_TRACE("mode " + std::to_string(static_cast<int>(mode)) + (two_sided ? " two-sided" : " single-sided"));
      const difference d = compare(render(mirrored), want);
      std::printf("[ measured ] mirrored sphere, mode %d, %s: %zu pixels differ, max %d\n", static_cast<int>(mode),
                  two_sided ? "two-sided" : "single-sided", d.pixels, d.max_abs);
      EXPECT_EQ(d.pixels, 0u) << "max " << d.max_abs;
      const reference_comparison c = compare_with_reference(mirrored, numeric_config{}, 0);
      // the reference decides facing itself: it must see the same sphere
      EXPECT_EQ(c.same_model.coverage_mismatch, 0u);
      EXPECT_LE(c.same_model.max_abs_err, mode == shading_mode::phong ? 2.0 : 1.0);
      EXPECT_LE(c.model.max_abs_err, compare_with_reference(plain, numeric_config{}, 0).model.max_abs_err + 1e-9);
    }
  }
}

// Items 1 and 2 together, the issue's own example: the mirrored two-sided
// Phong sphere against the plain single-sided one, as the panel shows them
// (rgb565, the tools' default).
TEST(Facing, MirroredTwoSidedSphereAsThePanelShowsIt) {
  const scene_desc plain = load_scene((data_dir / "mirrored-sphere.toml").string());
  scene_desc mirrored = plain;
  mirrored.objects[0].scale = glm::dvec3(-1.0, 1.0, 1.0);
  mirrored.objects[0].two_sided = true;
  const difference d = compare(render(mirrored, 0, pixel_format::rgb565), render(plain, 0, pixel_format::rgb565));
  std::printf("[ measured ] the issue's mirrored sphere (rgb565): %zu pixels differ, max %d\n", d.pixels, d.max_abs);
  EXPECT_EQ(d.pixels, 0u) << "max " << d.max_abs;
}

// Item 2: every scene in scenes/ is made of closed meshes seen from outside,
// where no back face is ever visible: two-sided, each frame must be the
// single-sided frame exactly. At a silhouette a back face meets a front face
// at the same 16-bit depth; the tie is the front face's because front faces
// are drawn first. (Before that rule: 826 pixels differed in these frames.)
TEST(Facing, TwoSidedClosedMeshesLookSingleSided) {
  std::vector<fs::path> scenes;
  for (const auto& e : fs::directory_iterator(scenes_dir))
    if (e.path().extension() == ".toml") scenes.push_back(e.path());
  std::sort(scenes.begin(), scenes.end());
  ASSERT_FALSE(scenes.empty());
  std::size_t total = 0;
  for (const fs::path& path : scenes) {
    const scene_desc loaded = load_scene(path.string());
    for (shading_mode mode : {shading_mode::flat, shading_mode::gouraud, shading_mode::phong}) {
      scene_desc single = loaded;
      override_shading(single, mode);
      scene_desc two = single;
      for (object_desc& o : two.objects) o.two_sided = true;
      for (std::uint64_t frame = 0; frame <= 120; frame += 8) {
        SCOPED_TRACE(path.filename().string() + " mode " + std::to_string(static_cast<int>(mode)) + " frame " +
                     std::to_string(frame));
        const rgb_image want = render(single, frame);
        const difference d = compare(render(two, frame), want);
        total += d.pixels;
        EXPECT_EQ(d.pixels, 0u) << "max " << d.max_abs;
        // in bands of 7 lines (binned by the counting sort) and as the panel shows it
        EXPECT_EQ(compare(render(two, frame, pixel_format::rgb888, 7), want).pixels, 0u);
        EXPECT_EQ(compare(render(two, frame, pixel_format::rgb565), render(single, frame, pixel_format::rgb565)).pixels, 0u);
      }
      // the reference draws the back faces too, in the same order
      const reference_comparison c = compare_with_reference(two, numeric_config{}, 0);
      EXPECT_EQ(c.same_model.coverage_mismatch, 0u);
      EXPECT_LE(c.same_model.max_abs_err, mode == shading_mode::phong ? 2.0 : 1.0);
    }
  }
  std::printf("[ measured ] two-sided against single-sided, every scene x mode x 16 frames: %zu pixels differ\n", total);
}

// Item 3: a cube resting exactly on a plane (tests/data/facing): along the
// line where they touch the two have the same depth, and the core and the
// reference must decide that tie the same way (the documented rule in
// docs/scene-format.md). Flat shading: any pixel decided differently shows
// as the difference between the two materials.
TEST(Facing, DepthTiesDecidedAsTheReferenceDecidesThem) {
  const scene_desc s = load_scene((data_dir / "cube-on-plane.toml").string());
  const reference_comparison c = compare_with_reference(s, numeric_config{}, 0);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < c.core_covered.size(); ++i) {
    if (c.core_covered[i] == 0 || c.reference.covered[i] == 0) continue;
    double e = 0.0;
    for (std::size_t k = 0; k < 3; ++k) e = std::max(e, std::abs(c.core.rgb[3 * i + k] - c.reference.same_model[3 * i + k]));
    if (e > 1.0) ++bad;
  }
  std::printf("[ measured ] cube on plane: max_abs_err %.3f, %zu pixels above 1 LSB, coverage_mismatch %llu, depth_max_err %.6f\n",
              c.same_model.max_abs_err, bad, static_cast<unsigned long long>(c.same_model.coverage_mismatch),
              c.reference.depth_max_err);
  EXPECT_LE(c.reference.depth_max_err, 0.5 + 1.0 / 16.0);
  EXPECT_EQ(c.same_model.coverage_mismatch, 0u);
  EXPECT_LE(c.same_model.max_abs_err, 1.0);
  EXPECT_EQ(bad, 0u);
}
