// Facing (issue 15): a mirrored mesh is the same mesh.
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

rgb_image render(const scene_desc& d, std::uint64_t frame = 0, pixel_format format = pixel_format::rgb888) {
  render_options opt;
  opt.format = format;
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
