// scanshade-sim's commands: the README's examples as written, --out-dir,
// when a frame is timed, --frame bounds, frame numbering, the report's
// command line. The commands are called directly (tool.hpp) where the test
// needs to see what they did, and the binary is run where the command line
// itself is the subject.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "scanshade/sim/scene_desc.hpp"
#include "scanshade/sim/tool.hpp"
#include "scratch_dir.hpp"
#include "target_program.hpp"

namespace fs = std::filesystem;
using namespace scanshade::sim;

namespace {

const fs::path source_dir = SCANSHADE_SOURCE_DIR;
const std::string tiny = std::string(SCANSHADE_TEST_DATA) + "/sim-tool/tiny.toml";

// A scratch folder of this test alone (ctest runs the cases in parallel), made
// empty, under this process's folder (scratch_dir.hpp: kept when a test fails).
fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(scanshade::test::scratch_dir("scanshade-sim-tool")) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct result {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

// Runs `command` with sh in `cwd`.
result shell(const std::string& command, const fs::path& cwd) {
  const fs::path o = cwd / ".stdout", e = cwd / ".stderr";
  const std::string line = "cd '" + cwd.string() + "' && " + command + " >'" + o.string() + "' 2>'" + e.string() + "'";
  const int rc = std::system(line.c_str());
  result r;
  r.status = rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = slurp(o);
  r.err = slurp(e);
  fs::remove(o);
  fs::remove(e);
  return r;
}

// $SCANSHADE_SIM (to try the tests on another build), or this build's
// scanshade-sim, through the emulator on a cross build (target_program.hpp).
std::string sim_command() {
  const char* e = std::getenv("SCANSHADE_SIM");
  return e && *e ? "'" + std::string(e) + "'" : scanshade::test::target_command("'" + std::string(SCANSHADE_SIM) + "'");
}

result sim(const std::string& args, const fs::path& cwd) { return shell(sim_command() + " " + args, cwd); }

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

// Item 4 of issue 15: the README's scanshade-sim lines, exactly as written
// there (only the path of the binary is this build's), in a fresh folder
// with the repository's scenes/.
TEST(SimTool, ReadmeExamplesRunAsWritten) {
  const std::string readme = slurp(source_dir / "README.md");
  const std::string prefix = "build/release/sim/scanshade-sim ";
  std::vector<std::string> commands;
  std::istringstream lines(readme);
  for (std::string l; std::getline(lines, l);)
    if (l.rfind(prefix, 0) == 0) commands.push_back(l.substr(prefix.size()));
  ASSERT_GE(commands.size(), 3u) << "the README's examples moved";
  bool frames_example = false;
  for (const std::string& c : commands) {
    SCOPED_TRACE(c);
    const fs::path cwd = scratch("readme");
    fs::create_directory_symlink(source_dir / "scenes", cwd / "scenes");
    const result r = sim(c, cwd);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    if (c == "render scenes/torus.toml --frames 120 --out-dir frames/") {
      frames_example = true;
      ASSERT_TRUE(fs::is_directory(cwd / "frames"));
      const std::vector<std::string> names = listing(cwd / "frames");
      ASSERT_EQ(names.size(), 120u);
      EXPECT_EQ(names.front(), "frame-0000.png");
      EXPECT_EQ(names.back(), "frame-0119.png");
    }
    if (c.find("--json") != std::string::npos) {
      EXPECT_EQ(r.out.rfind("{\"scene\": ", 0), 0u) << r.out;
    }
  }
  EXPECT_TRUE(frames_example) << "the README no longer has the 120-frame example";
}

TEST(SimTool, OutDirAndItsParentsAreCreated) {
  const fs::path dir = scratch("parents");
  render_args a;
  a.scene = tiny;
  a.frames = 2;
  a.out_dir = (dir / "a" / "b" / "c").string();
  std::ostringstream out;
  const render_outcome done = run_render(a, out);
  EXPECT_EQ(listing(dir / "a" / "b" / "c"), (std::vector<std::string>{"frame-0000.png", "frame-0001.png"}));
  EXPECT_EQ(done.written.size(), 2u);
  // a file in the way is bad input, and nothing is made
  std::ofstream(dir / "file") << "x";
  a.out_dir = (dir / "file").string();
  EXPECT_THROW(run_render(a, out), usage_error);
  a.out_dir = (dir / "file" / "below").string();
  EXPECT_THROW(run_render(a, out), usage_error);
  // a bad scene: no folder either
  a.scene = (dir / "missing.toml").string();
  a.out_dir = (dir / "never").string();
  EXPECT_THROW(run_render(a, out), input_error);
  EXPECT_FALSE(fs::exists(dir / "never"));
}

// Item 5: --out renders the frame once; timing only with --json or --repeat.
TEST(SimTool, OneFrameIsTimedOnlyWhenAsked) {
  const fs::path dir = scratch("timing");
  render_args a;
  a.scene = tiny;
  a.out = (dir / "one.png").string();
  std::ostringstream plain;
  EXPECT_EQ(run_render(a, plain).renders, 1u);
  EXPECT_EQ(plain.str(), "");
  EXPECT_TRUE(fs::exists(a.out));

  a.json = true;
  std::ostringstream json;
  EXPECT_EQ(run_render(a, json).renders, 1u + 15u);  // the frame, then 15 timed
  EXPECT_NE(json.str().find("\"ms_per_frame\": "), std::string::npos);

  a.json = false;
  a.repeat = 7;
  std::ostringstream repeat;
  EXPECT_EQ(run_render(a, repeat).renders, 1u + 7u);
  EXPECT_EQ(repeat.str().rfind("ms_per_frame ", 0), 0u) << repeat.str();
  EXPECT_NE(repeat.str().find("(median of 7 renders)"), std::string::npos) << repeat.str();

  a.json = true;
  a.repeat = 0;
  a.frames = 3;  // the frames themselves are timed
  a.out.clear();
  std::ostringstream frames;
  EXPECT_EQ(run_render(a, frames).renders, 3u);
}

// The active list and kept set-ups a board needs (docs/tools.md, most_active
// and most_kept): in 16-line bands some polygons of the bench sphere cross
// into a later band and keep a set-up; in one band none does, and the list
// holds every polygon that reaches the frame's rows.
TEST(SimTool, JsonSaysTheListAndSetUpsABoardNeeds) {
  const fs::path dir = scratch("json-list");
  const std::string scene = std::string(SCANSHADE_SOURCE_DIR) + "/scenes/mcu/bench-sphere-gouraud.toml";
  auto number = [](const std::string& out, const std::string& key) {
    const std::size_t at = out.find("\"" + key + "\": ");
    EXPECT_NE(at, std::string::npos) << key << " in " << out;
    return at == std::string::npos ? -1L : std::stol(out.substr(at + key.size() + 4));
  };
  const result banded = sim("render '" + scene + "' --band-lines 16 --frames 8 --json", dir);
  ASSERT_EQ(banded.status, 0) << banded.err;
  const long active = number(banded.out, "most_active"), kept = number(banded.out, "most_kept");
  EXPECT_GT(kept, 0);
  EXPECT_LT(kept, active);
  EXPECT_LT(active, number(banded.out, "polygons_drawn"));
  const result whole = sim("render '" + scene + "' --frames 1 --json", dir);
  ASSERT_EQ(whole.status, 0) << whole.err;
  EXPECT_EQ(number(whole.out, "most_kept"), 0);
  EXPECT_GE(number(whole.out, "most_active"), number(whole.out, "polygons_drawn"));
}

// Item 12: --frames N with --json alone times N frames and writes nothing.
TEST(SimTool, FramesWithJsonAloneAreTimed) {
  const fs::path dir = scratch("json-frames");
  const result r = sim("render '" + tiny + "' --frames 4 --json", dir);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"frames\": 4"), std::string::npos) << r.out;
  EXPECT_EQ(listing(dir), std::vector<std::string>{});
  const result bare = sim("render '" + tiny + "' --frames 4", dir);
  EXPECT_EQ(bare.status, 2);
  EXPECT_EQ(bare.err.rfind("error: --frames 4 needs --out-dir DIR", 0), 0u) << bare.err;
  const result both = sim("render '" + tiny + "' --frames 4 --json --repeat 5", dir);
  EXPECT_EQ(both.status, 2) << both.err;
}

// Item 6: a frame number that is not one is refused, not wrapped.
TEST(SimTool, FrameOutOfRangeIsRefused) {
  const fs::path dir = scratch("frame-range");
  for (const char* bad : {"-1", "18446744073709551616", "18446744073709551615", "1099511627777", "x"}) {
    SCOPED_TRACE(bad);
    const result r = sim("render '" + tiny + "' --frame " + bad + " --out out.png", dir);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.png"));
  }
  EXPECT_EQ(sim("render '" + tiny + "' --frame 1099511627776 --out out.png", dir).status, 0);
}

// Item 7: files are named by their animation frame.
TEST(SimTool, OutDirFilesAreNamedByAnimationFrame) {
  const fs::path dir = scratch("numbering");
  const result r = sim("render '" + tiny + "' --frame 40 --frames 3 --out-dir frames", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(listing(dir / "frames"), (std::vector<std::string>{"frame-0040.png", "frame-0041.png", "frame-0042.png"}));
  // frame 41 is the picture of --frame 41 alone
  ASSERT_EQ(sim("render '" + tiny + "' --frame 41 --out one.png", dir).status, 0);
  EXPECT_EQ(slurp(dir / "one.png"), slurp(dir / "frames" / "frame-0041.png"));
}

// Item 11: the Markdown's "produced by" line runs again as written.
TEST(SimTool, ReportNamesItsCommandQuoted) {
  EXPECT_EQ(shell_quote("report"), "report");
  EXPECT_EQ(shell_quote("scenes/trio.toml"), "scenes/trio.toml");
  EXPECT_EQ(shell_quote("rep out.md"), "'rep out.md'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("$HOME"), "'$HOME'");

  const fs::path dir = scratch("report");
  fs::copy_file(tiny, dir / "tiny scene.toml");
  const result r = sim("report 'tiny scene.toml' --timed-frames 5 --markdown 'rep out.md'", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string md = slurp(dir / "rep out.md");
  EXPECT_NE(md.find("scanshade-sim report 'tiny scene.toml' --timed-frames 5 --markdown 'rep out.md'"), std::string::npos)
      << md.substr(0, 400);
}

// Item 10: the fixed-point reach check names the object, as the loader does.
TEST(SimTool, ReachMessageNamesTheObject) {
  const fs::path dir = scratch("reach");
  std::ofstream(dir / "far.toml") << "[[object]]\nprimitive = \"cube\"\n\n[[object]]\nprimitive = \"cube\"\nscale = 1e6\n";
  const result r = sim("render far.toml --out out.png", dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("error: far.toml:4: [[object]] 2: it reaches 1", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(" world units from the eye; the fixed-point range is 512\n"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
  // nor a folder for frames
  EXPECT_EQ(sim("render far.toml --frames 2 --out-dir frames", dir).status, 2);
  EXPECT_FALSE(fs::exists(dir / "frames"));
}
