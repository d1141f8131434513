// The web page (scripts/build-web.sh: the core in WebAssembly) in headless
// Chromium: its three canvases hold exactly the pixels `scanshade-sim render`
// writes for web/web-sphere.toml in flat, Gouraud and Phong; moving the
// shininess slider by script changes the Phong canvas to the render of the
// scene with that shininess; the error-map toggle shows render --error-map.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "scanshade/sim/png_io.hpp"
#include "scratch_dir.hpp"
#include "target_program.hpp"
#include "x11_session.hpp"

namespace fs = std::filesystem;
using namespace scanshade;

namespace {

// This process's scratch folder (scratch_dir.hpp: kept when a test fails).
const std::string& scratch_dir() { return test::scratch_dir("scanshade-web"); }

const std::string source = SCANSHADE_SOURCE_DIR;
const std::string sim_tool = test::target_command(SCANSHADE_SIM);  // for a shell line
const std::string web_dir = source + "/build/web";
const std::string tools_dir = source + "/build/web-tools/node_modules";
const std::string scene = source + "/web/web-sphere.toml";
constexpr int frame = 5;

sim::rgb_image png(const std::string& path) {
  sim::rgb_image im;
  im.rgb = sim::read_png_rgb8(path, im.width, im.height);
  return im;
}

sim::rgb_image rendered(const std::string& scene_file, const std::string& options) {
  const std::string out = scratch_dir() + "/render.png";
  const test::command_result r = test::run_command(
      sim_tool + " render " + scene_file + " --frame " + std::to_string(frame) + " " + options + " --out " + out, scratch_dir());
  EXPECT_EQ(r.status, 0) << r.err;
  return png(out);
}

// A canvas dump of capture_page.mjs: raw RGB, its size from sizes.json.
sim::rgb_image canvas(const std::string& name) {
  std::ifstream js(scratch_dir() + "/sizes.json");
  const std::string sizes{std::istreambuf_iterator<char>(js), {}};
  sim::rgb_image im;
  // "NAME":[W,H]
  const std::string key = "\"" + name + "\":[";
  const std::size_t at = sizes.find(key);
  if (at == std::string::npos) return im;
  int w = 0, h = 0;
  if (std::sscanf(sizes.c_str() + at + key.size(), "%d,%d]", &w, &h) != 2) return im;
  im.width = w;
  im.height = h;
  std::ifstream f(scratch_dir() + "/" + name + ".rgb", std::ios::binary);
  im.rgb.assign(std::istreambuf_iterator<char>(f), {});
  return im;
}

}  // namespace

TEST(WebPage, CanvasesEqualTheSimulatorAndTheSlidersChangeThem) {
  for (const char* tool : {"chromium", "node"})
    if (test::find_program(tool).empty())
      GTEST_SKIP() << tool << " is not installed (scripts/build-web.sh installs chromium; node comes with npm)";
  if (!fs::exists(web_dir + "/scanshade.wasm"))
    GTEST_SKIP() << "no web build in " << web_dir << " (emscripten: run scripts/build-web.sh)";
  if (!fs::exists(tools_dir + "/playwright-core"))
    GTEST_SKIP() << "playwright-core is not installed in " << tools_dir << " (scripts/build-web.sh installs it)";

  const test::command_result r = test::run_command(
      "NODE_PATH=" + tools_dir + " node " + source + "/tests/web/capture_page.mjs " + web_dir + " " + scratch_dir() + " " +
          std::to_string(frame),
      scratch_dir());
  ASSERT_EQ(r.status, 0) << r.out << r.err;

  for (const char* mode : {"flat", "gouraud", "phong"}) {
    const sim::rgb_image page = canvas(mode), sim = rendered(scene, std::string("--mode ") + mode);
    EXPECT_EQ(page.width, 160) << mode;
    EXPECT_EQ(test::differing_pixels(page, sim), 0) << mode << ": the canvas is not the simulator's PNG";
  }
  EXPECT_GT(test::differing_pixels(canvas("flat"), canvas("phong")), 0);

  // shininess 8: the scene file with that one value changed
  std::ifstream in(scene);
  std::string text{std::istreambuf_iterator<char>(in), {}};
  const std::string from = "shininess = 32.0";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "shininess = 8.0");
  const std::string scene8 = scratch_dir() + "/web-sphere-shininess8.toml";
  std::ofstream(scene8) << text;
  const sim::rgb_image phong8 = canvas("phong-shininess8");
  EXPECT_GT(test::differing_pixels(phong8, canvas("phong")), 0) << "the slider did not change the Phong canvas";
  EXPECT_EQ(test::differing_pixels(phong8, rendered(scene8, "--mode phong")), 0);

  // the error map toggle (shininess back at 32)
  const std::string map = scratch_dir() + "/map.png";
  const test::command_result e = test::run_command(
      sim_tool + " render " + scene + " --frame " + std::to_string(frame) + " --mode gouraud --error-map " + map, scratch_dir());
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_EQ(test::differing_pixels(canvas("gouraud-error-map"), png(map)), 0);
}
