// scanshade-sim view in a real window on a private X server (Xvfb): what the
// window shows is the `render` output of the same frame scaled up, pixel for
// pixel, and keys typed through XTEST change the shading mode, the frame and
// the error map (each checked on the next screenshot). Without a display the
// command is one error line and exit 2.
#include <gtest/gtest.h>

#include <filesystem>

#include "scanshade/sim/png_io.hpp"
#include "scratch_dir.hpp"
#include "target_program.hpp"
#include "x11_session.hpp"

namespace fs = std::filesystem;
using namespace scanshade;
using test::x11_session;

namespace {

// This process's scratch folder (scratch_dir.hpp: kept when a test fails).
const std::string& scratch_dir() { return test::scratch_dir("scanshade-view"); }

const std::string sim_tool = test::target_command(SCANSHADE_SIM);  // for a shell line
// For the sanitize preset: SDL2's start-up leaves a D-Bus connection that
// libdbus keeps until exit, and libdbus has no frame pointers, so LeakSanitizer
// can neither attribute nor suppress it; leak checking is off for the windowed
// children only (ASan's memory checks stay on, and every other test keeps it).
const std::string leak_check_off = "ASAN_OPTIONS=detect_leaks=0";
const std::string scene = std::string(SCANSHADE_SOURCE_DIR) + "/scenes/highlight.toml";

// `scanshade-sim render` of the scene with these options, as the PNG reads back.
sim::rgb_image rendered(const std::string& options) {
  const std::string png = scratch_dir() + "/render.png";
  const test::command_result r = test::run_command(sim_tool + " render " + scene + " " + options + " --out " + png, scratch_dir());
  EXPECT_EQ(r.status, 0) << r.err;
  sim::rgb_image im;
  im.rgb = sim::read_png_rgb8(png, im.width, im.height);
  return im;
}

// Takes screenshots until one equals `want` (the window may still be drawing)
// or a few seconds pass; returns the differing pixels of the last one.
long screenshot_difference(const x11_session& x, const std::string& win, const sim::rgb_image& want) {
  long diff = -2;
  for (int attempt = 0; attempt < 30; ++attempt) {
    sim::rgb_image shot;
    std::string why;
    if (!x.screenshot(win, shot, why)) {
      ADD_FAILURE() << why;
      return -2;
    }
    diff = test::differing_pixels(shot, want);
    if (diff == 0) return 0;
    if (attempt == 29) {  // kept for a person to look at: a failed test keeps its scratch folder
      sim::write_png_rgb8(scratch_dir() + "/shot.png", shot.width, shot.height, shot.rgb.data());
      sim::write_png_rgb8(scratch_dir() + "/want.png", want.width, want.height, want.rgb.data());
      ADD_FAILURE() << "screenshot " << shot.width << "x" << shot.height << " and expected " << want.width << "x"
                    << want.height << " kept as shot.png and want.png in " << scratch_dir()
                    << " (the folder stays, as a test failed)";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return diff;
}

#define SKIP_WITHOUT_X()                                                                                         \
  do {                                                                                                           \
    if (!SCANSHADE_HAVE_SDL2) GTEST_SKIP() << "this build has no SDL2 (install libsdl2-dev: scripts/deps.sh)"; \
    const std::string missing = test::missing_program({"Xvfb", "xdotool", "xwd"});                              \
    if (!missing.empty())                                                                                        \
      GTEST_SKIP() << missing << " is not installed (scripts/deps.sh installs xvfb, xdotool, x11-apps)";         \
  } while (0)

struct view_window_test : testing::Test {
  void start(const std::vector<std::string>& args) {
    session.emplace(scratch_dir());
    ASSERT_TRUE(session->ok()) << session->why();
    std::vector<std::string> argv = test::target_argv(SCANSHADE_SIM);
    argv.insert(argv.end(), {"view", scene});
    argv.insert(argv.end(), args.begin(), args.end());
    view = test::child_process(argv, {"DISPLAY=" + session->display(), leak_check_off}, -1, scratch_dir() + "/view.log");
    win = session->wait_window("scanshade-sim view");
    ASSERT_FALSE(win.empty()) << "no window appeared; view.log: " << log();
  }
  std::string log() const {
    std::ifstream f(scratch_dir() + "/view.log");
    return {std::istreambuf_iterator<char>(f), {}};
  }
  std::optional<x11_session> session;
  test::child_process view;
  std::string win;
};

}  // namespace

TEST(ViewCommand, NoDisplayIsOneErrorLineAndExitTwo) {
  const test::command_result r = test::run_command(
      "env -u DISPLAY -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER " + sim_tool + " view " + scene, scratch_dir());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(ViewCommand, BadSceneIsAnErrorLineAndExitTwo) {
  const test::command_result r = test::run_command(sim_tool + " view " + scratch_dir() + "/absent.toml", scratch_dir());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
}

TEST_F(view_window_test, ShowsTheRenderOfTheSameFrameScaled) {
  SKIP_WITHOUT_X();
  start({"--paused", "--frame", "3", "--scale", "3"});
  const std::string title = session->wait_title(win, "frame 3");
  ASSERT_NE(title.find("frame 3"), std::string::npos)
      << title << "\nwindows:\n" << session->windows() << "view.log: " << log();
  EXPECT_NE(title.find("mode scene"), std::string::npos) << title;
  EXPECT_NE(title.find("ms/frame"), std::string::npos) << title;
  EXPECT_EQ(screenshot_difference(*session, win, test::scale_image(rendered("--frame 3"), 3)), 0);
}

TEST_F(view_window_test, KeysChangeTheModeTheFrameAndTheErrorMap) {
  SKIP_WITHOUT_X();
  start({"--paused", "--frame", "3", "--scale", "2"});
  const std::string first = session->wait_title(win, "frame 3");
  ASSERT_NE(first.find("frame 3"), std::string::npos)
      << first << "\nwindows:\n" << session->windows() << "view.log: " << log();
  const sim::rgb_image scene_own = test::scale_image(rendered("--frame 3"), 2);
  ASSERT_EQ(screenshot_difference(*session, win, scene_own), 0);

  // 1: every object flat; the picture is render --mode flat, not the scene's own
  ASSERT_TRUE(session->key(win, "1"));
  std::string title = session->wait_title(win, "mode flat");
  ASSERT_NE(title.find("mode flat"), std::string::npos) << title;
  const sim::rgb_image flat = test::scale_image(rendered("--frame 3 --mode flat"), 2);
  EXPECT_GT(test::differing_pixels(flat, scene_own), 0);
  EXPECT_EQ(screenshot_difference(*session, win, flat), 0);

  // m: the next mode (gouraud)
  ASSERT_TRUE(session->key(win, "m"));
  title = session->wait_title(win, "mode gouraud");
  ASSERT_NE(title.find("mode gouraud"), std::string::npos) << title;
  EXPECT_EQ(screenshot_difference(*session, win, test::scale_image(rendered("--frame 3 --mode gouraud"), 2)), 0);

  // period: one frame on
  ASSERT_TRUE(session->key(win, "period"));
  title = session->wait_title(win, "frame 4");
  ASSERT_NE(title.find("frame 4"), std::string::npos) << title;
  EXPECT_EQ(screenshot_difference(*session, win, test::scale_image(rendered("--frame 4 --mode gouraud"), 2)), 0);

  // e: the error map against the reference, as render --error-map draws it
  ASSERT_TRUE(session->key(win, "e"));
  title = session->wait_title(win, "error map");
  ASSERT_NE(title.find("error map"), std::string::npos) << title;
  const std::string map_png = scratch_dir() + "/map.png";
  const test::command_result r = test::run_command(
      sim_tool + " render " + scene + " --frame 4 --mode gouraud --error-map " + map_png, scratch_dir());
  ASSERT_EQ(r.status, 0) << r.err;
  sim::rgb_image map;
  map.rgb = sim::read_png_rgb8(map_png, map.width, map.height);
  EXPECT_EQ(screenshot_difference(*session, win, test::scale_image(map, 2)), 0);

  // q: the window closes and the command ends with 0
  ASSERT_TRUE(session->key(win, "q"));
  std::optional<int> status;
  for (int i = 0; i < 100 && !status; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    status = view.exited();
  }
  ASSERT_TRUE(status.has_value()) << "view still running after q";
  EXPECT_EQ(*status, 0) << log();
}

// scanshade-fw --display window: the glass of the simulated ST7735 module
// (GRAM offset, BGR colour order, rotated 90 degrees) as --display sim writes
// it, in a window at the panel's size, with the SPI time in the title.
TEST_F(view_window_test, FirmwareWindowShowsTheSimulatedGlass) {
  SKIP_WITHOUT_X();
  const std::string fw = test::target_command(SCANSHADE_FW);  // for a shell line
  const std::string preset = std::string(SCANSHADE_SOURCE_DIR) + "/firmware/presets/st7735-1.8-tab.toml";
  const std::string common = " --config " + preset + " --rotation 90 --scene " + scene + " --frames 1 --frame 3";
  const std::string frames_dir = scratch_dir() + "/fw-frames";
  const test::command_result r = test::run_command(fw + common + " --display sim --out-dir " + frames_dir, scratch_dir());
  ASSERT_EQ(r.status, 0) << r.err;
  sim::rgb_image glass;
  glass.rgb = sim::read_png_rgb8(frames_dir + "/frame-0003.png", glass.width, glass.height);
  EXPECT_EQ(glass.width, 160);  // rotated: 160 x 128
  EXPECT_EQ(glass.height, 128);

  session.emplace(scratch_dir());
  ASSERT_TRUE(session->ok()) << session->why();
  std::vector<std::string> argv = test::target_argv(SCANSHADE_FW);
  argv.insert(argv.end(), {"--config", preset, "--rotation", "90", "--scene", scene, "--frames", "1", "--frame", "3",
                           "--display", "window", "--json"});
  view = test::child_process(argv, {"DISPLAY=" + session->display(), leak_check_off}, -1, scratch_dir() + "/view.log");
  win = session->wait_window("scanshade-fw window");
  ASSERT_FALSE(win.empty()) << "no window appeared; log: " << log();
  const std::string title = session->wait_title(win, "done");
  EXPECT_NE(title.find("frame 3"), std::string::npos) << title;
  EXPECT_NE(title.find("SPI "), std::string::npos) << title;
  EXPECT_EQ(screenshot_difference(*session, win, glass), 0);

  ASSERT_TRUE(session->key(win, "q"));
  std::optional<int> status;
  for (int i = 0; i < 100 && !status; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    status = view.exited();
  }
  ASSERT_TRUE(status.has_value()) << "scanshade-fw still running after q";
  EXPECT_EQ(*status, 0) << log();
  EXPECT_NE(log().find("\"frames\": 1"), std::string::npos) << log();
}

TEST(FirmwareWindow, NoDisplayIsOneErrorLineAndExitTwo) {
  const test::command_result r = test::run_command(
      "env -u DISPLAY -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER " + test::target_command(SCANSHADE_FW) +
          " --display window --scene " + scene + " --frames 1",
      scratch_dir());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}
