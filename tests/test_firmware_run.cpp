// scanshade-fw end to end on the simulated panel: exit codes and messages,
// the SPI log decodes to the frame shown, dirty mode, SIGTERM shutdown, and
// a 20,000-frame soak with flat memory.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include "scanshade/hal/spi_log.hpp"
#include "scanshade/hal/test_pattern.hpp"
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/panel_sim.hpp"
#include "scanshade/sim/scene_desc.hpp"
#include "scratch_dir.hpp"
#include "target_program.hpp"

namespace fs = std::filesystem;
using namespace scanshade;

namespace {

// This process's scratch folder (scratch_dir.hpp: kept when a test fails).
const std::string& scratch_dir() { return test::scratch_dir("scanshade-fw"); }

// scanshade-fw as the words that start it: $SCANSHADE_FW (a command, to try
// the tests on another build), else this build's binary, through the
// emulator on a cross build (target_program.hpp).
std::vector<std::string> firmware_argv() {
  if (const char* e = std::getenv("SCANSHADE_FW")) {
    std::vector<std::string> words;
    std::istringstream in(e);
    for (std::string w; in >> w;) words.push_back(w);
    return words;
  }
  const fs::path self = fs::read_symlink("/proc/self/exe").parent_path();
  for (const fs::path& p : {self / "../firmware/scanshade-fw", self / "fw/scanshade-fw",
                           self / "firmware/scanshade-fw"})
    if (fs::exists(p)) return test::target_argv(fs::canonical(p).string());
  return test::target_argv("scanshade-fw");
}

std::string firmware() {
  std::string line;
  for (const std::string& w : firmware_argv()) line += (line.empty() ? "" : " ") + w;
  return line;
}

struct result {
  int status = -1;
  std::string out, err;
};

result run(const std::string& args) {
  const std::string dir = scratch_dir();
  const std::string o = dir + "/fw_out.txt", e = dir + "/fw_err.txt";
  result r;
  const int rc = std::system((firmware() + " " + args + " >" + o + " 2>" + e).c_str());
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream fo(o), fe(e);
  r.out.assign(std::istreambuf_iterator<char>(fo), {});
  r.err.assign(std::istreambuf_iterator<char>(fe), {});
  return r;
}

double json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return -1;
  return std::stod(json.substr(at + key.size() + 4));
}

std::vector<std::uint8_t> read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

const std::string data = std::string(SCANSHADE_TEST_DATA) + "/fw/";

}  // namespace

TEST(FirmwareRun, MissingSpidevExitsThreeWithTheFix) {
  const result r = run("--display st7789 --spi /dev/spidev9.9 --frames 1");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_EQ(r.err.rfind("error: /dev/spidev9.9", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("dtparam=spi=on"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

TEST(FirmwareRun, ConfigErrorsExitTwoAndWriteNothing) {
  const std::string log = scratch_dir() + "/fw_bad.log";
  const std::string out = scratch_dir() + "/fw_bad_frames";
  fs::remove_all(out);
  fs::remove(log);
  const result r = run("--config " + data + "unknown_key.toml --display sim --frames 1 --spi-log " +
                       log + " --out-dir " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("error: " + data + "unknown_key.toml:4: ", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(log));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run("--frames -3").status, 2);
  EXPECT_EQ(run("--display sim --scene " + data + "no_scene.toml --frames 1").status, 2);
}

TEST(FirmwareRun, SpiLogReplaysToTheFrameShown) {
  const std::string log = scratch_dir() + "/fw_replay.log";
  const std::string out = scratch_dir() + "/fw_replay";
  fs::remove_all(out);
  for (int rot : {0, 90, 180, 270}) {
    SCOPED_TRACE(rot);
    const result r = run("--config " + data + "sim_st7735.toml --rotation " + std::to_string(rot) +
                         " --frames 5 --frame 40 --spi-log " + log + " --out-dir " + out + " --json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::exists(out + "/frame-0044.png"));  // named by animation frame: 40..44
    EXPECT_EQ(json_number(r.out, "protocol_faults"), 0);
    std::vector<hal::spi_record> recs;
    ASSERT_TRUE(hal::parse_spi_log(read_all(log), recs));
    // The log as a logic analyser saw it, fed to a fresh panel of the same module.
    hal::panel_config c;
    c.model = hal::controller::st7735;
    c.width = 128;
    c.height = 160;
    c.offset_x = 2;
    c.offset_y = 1;
    c.order = hal::colour_order::bgr;
    sim::panel_sim_config sc = sim::sim_config_for(c, {});
    sc.reset_line = false;
    sim::panel_sim panel(sc);
    ASSERT_TRUE(panel.set_backlight(true).ok());
    std::size_t i = 0;
    for (; i < recs.size(); ++i) {
      // Stop before the shutdown (DISPOFF, SLPIN) so the picture is still on.
      if (recs[i].level == hal::dc_level::command && recs[i].bytes.size() == 1 &&
          recs[i].bytes[0] == hal::dcs::dispoff)
        break;
      ASSERT_TRUE(panel.transfer(recs[i].level, recs[i].bytes, hal::clock_class::pixel).ok());
      panel.delay_us(200'000);  // the log has no timing
    }
    ASSERT_EQ(recs.size() - i, 2u);  // DISPOFF, SLPIN
    EXPECT_EQ(recs.back().bytes[0], hal::dcs::slpin);
    int w, h;
    const auto seen = panel.view_rgb565(rot, w, h);
    std::vector<std::uint16_t> expected(static_cast<std::size_t>(w) * h);
    hal::test_pattern_band(expected.data(), 0, h, w, h, 44);
    EXPECT_EQ(seen, expected);
  }
}

TEST(FirmwareRun, DirtyModeSendsFewerBytes) {
  const result full = run("--display sim --frames 40 --dirty off --json");
  const result dirty = run("--display sim --frames 40 --dirty spans --json");
  const result rows = run("--display sim --frames 40 --dirty rows --json");
  ASSERT_EQ(full.status, 0) << full.err;
  ASSERT_EQ(dirty.status, 0) << dirty.err;
  ASSERT_EQ(rows.status, 0) << rows.err;
  const double f = json_number(full.out, "spi_bytes_per_frame");
  const double d = json_number(dirty.out, "spi_bytes_per_frame");
  const double r = json_number(rows.out, "spi_bytes_per_frame");
  EXPECT_GT(f, 115200);
  EXPECT_LT(d * 4, f) << dirty.out;
  EXPECT_LT(d, r);
  EXPECT_LT(r, f);
  for (const char* key : {"frames", "fps", "render_ms_per_frame", "spi_bytes_per_frame", "spi_ms_per_frame"})
    EXPECT_GE(json_number(full.out, key), 0) << key;
}

TEST(FirmwareRun, SigtermFinishesTheBandSleepsThePanelAndExitsZero) {
  const std::string log = scratch_dir() + "/fw_term.log";
  fs::remove(log);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    std::vector<std::string> words = firmware_argv();
    words.insert(words.end(), {"--display", "sim", "--frames", "0", "--spi-log", log});
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  kill(pid, SIGTERM);
  int st = 0;
  ASSERT_EQ(waitpid(pid, &st, 0), pid);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 0);
  std::vector<hal::spi_record> recs;
  ASSERT_TRUE(hal::parse_spi_log(read_all(log), recs));
  ASSERT_GE(recs.size(), 4u);
  EXPECT_EQ(recs[recs.size() - 2].bytes, std::vector<std::uint8_t>{hal::dcs::dispoff});
  EXPECT_EQ(recs.back().bytes, std::vector<std::uint8_t>{hal::dcs::slpin});
}

TEST(FirmwareRun, SoakTwentyThousandFramesWithFlatMemory) {
  const result r = run("--config " + data + "sim_st7735.toml --frames 20000 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json_number(r.out, "frames"), 20000);
  EXPECT_EQ(json_number(r.out, "protocol_faults"), 0);
  const double first = json_number(r.out, "rss_kb_first_frame");
  const double end = json_number(r.out, "rss_kb_end");
  EXPECT_GT(first, 0);
  // kB: nothing grows per frame. AddressSanitizer's allocator keeps its own
  // caches (measured 1.6 MB over the run, with LeakSanitizer reporting nothing),
  // so a sanitized build gets a bound that still catches 100 bytes a frame.
  // Under qemu-user (a cross build's tests) the RSS is the emulator's, whose
  // translation cache grows as code first runs, more so once the band
  // pipeline's second thread starts: on arm64 1308 kB over 2,000 frames and
  // 936 kB over 40,000 (8 to 12 kB with --overlap off), so not per frame; it
  // gets the sanitized build's bound.
#if defined(__SANITIZE_ADDRESS__)
  constexpr double max_growth_kb = 3072;
#else
  const double max_growth_kb = std::string(SCANSHADE_EMULATOR).empty() ? 256 : 3072;
#endif
  EXPECT_LT(end - first, max_growth_kb) << r.out;
}

TEST(FirmwareRun, ReplayOfTheSpiLogShowsTheLastFrame) {
  const std::string log = scratch_dir() + "/fw_replay_src.log";
  const std::string out = scratch_dir() + "/fw_replay_src";
  const std::string png = scratch_dir() + "/fw_replayed.png";
  fs::remove_all(out);
  fs::remove(png);
  const result rec = run("--config " + data + "sim_st7735.toml --rotation 90 --frames 3 --frame 12 --spi-log " + log +
                         " --out-dir " + out);
  ASSERT_EQ(rec.status, 0) << rec.err;
  // the replay decodes what was sent (the shutdown's DISPOFF/SLPIN included)
  // and shows the picture from before the display went off
  const result rep = run("--config " + data + "sim_st7735.toml --rotation 90 --replay " + log + " --out " + png + " --json");
  ASSERT_EQ(rep.status, 0) << rep.err;
  EXPECT_EQ(json_number(rep.out, "protocol_faults"), 0) << rep.err;
  EXPECT_EQ(read_all(png), read_all(out + "/frame-0014.png"));  // frames 12, 13, 14

  // a log cut in the middle of a record is bad input, and nothing is written
  const std::vector<std::uint8_t> whole = read_all(log);
  const std::string cut = scratch_dir() + "/fw_replay_cut.log";
  { std::ofstream(cut, std::ios::binary).write(reinterpret_cast<const char*>(whole.data()), 7); }
  fs::remove(png);
  const result bad = run("--display sim --replay " + cut + " --out " + png);
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err.rfind("error: ", 0), 0u) << bad.err;
  EXPECT_FALSE(fs::exists(png));
}

// ---- issue 15 -----------------------------------------------------------------

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// Item 7: --out-dir files are named by their animation frame.
TEST(FirmwareRun, OutDirFilesAreNamedByAnimationFrame) {
  const std::string out = scratch_dir() + "/fw_numbered";
  fs::remove_all(out);
  const result r = run("--display sim --frames 2 --frame 40 --out-dir " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(out)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"frame-0040.png", "frame-0041.png"}));
}

// Item 8: --replay needs --out (or --json); a log of another panel is a
// fault summary, one line with each kind counted, and exit 2.
TEST(FirmwareRun, ReplayFaultsAreSummarisedAndFail) {
  const std::string log = scratch_dir() + "/fw_ili.log";
  const std::string png = scratch_dir() + "/fw_ili.png";
  const result rec = run("--preset ili9341-2.8-breakout --display sim --frames 1 --spi-log " + log);
  ASSERT_EQ(rec.status, 0) << rec.err;

  const result bare = run("--preset ili9341-2.8-breakout --replay " + log);
  EXPECT_EQ(bare.status, 2);
  EXPECT_EQ(bare.err, "error: --replay needs --out FILE.png for the picture the glass would show (or --json for the counts alone)\n");

  const result same = run("--preset ili9341-2.8-breakout --replay " + log + " --json");
  EXPECT_EQ(same.status, 0) << same.err;
  EXPECT_EQ(json_number(same.out, "protocol_faults"), 0);
  EXPECT_GT(json_number(same.out, "records"), 0);
  EXPECT_GT(json_number(same.out, "bytes"), 153600);

  fs::remove(png);
  const result other = run("--preset st7735-1.8-tab --replay " + log + " --out " + png + " --json");
  EXPECT_EQ(other.status, 2);
  const std::vector<std::string> err = lines_of(other.err);
  ASSERT_EQ(err.size(), 1u) << other.err;
  EXPECT_EQ(err[0].rfind("error: " + log + ": ", 0), 0u) << err[0];
  EXPECT_NE(err[0].find(" protocol faults on the simulated st7735 128x160: "), std::string::npos) << err[0];
  EXPECT_NE(err[0].find("RAMWR outside the GRAM (x"), std::string::npos) << err[0];
  // every fault counted, not the first 100
  const double faults = json_number(other.out, "protocol_faults");
  EXPECT_GT(faults, 100) << other.out;
  EXPECT_NE(err[0].find(": " + std::to_string(static_cast<long long>(faults)) + " protocol faults"), std::string::npos);
  EXPECT_TRUE(fs::exists(png));  // the picture that panel would show, written all the same
}

// Item 12: an unknown preset lists the presets there are.
TEST(FirmwareRun, UnknownPresetListsThePresets) {
  const result r = run("--preset nosuch --display sim --frames 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("error: no preset \"nosuch\" in ", 0), 0u) << r.err;
  for (const auto& e : fs::directory_iterator(std::string(SCANSHADE_SOURCE_DIR) + "/firmware/presets"))
    EXPECT_NE(r.err.find(e.path().stem().string()), std::string::npos) << r.err;
}

// Item 10: a config naming a scene that is not there: the config's FILE:LINE.
TEST(FirmwareRun, MissingSceneOfTheConfigNamesItsLine) {
  const std::string cfg = scratch_dir() + "/fw_noscene.toml";
  std::ofstream(cfg) << "display = \"sim\"\n\n[render]\nscene = \"no-such-scene.toml\"\n";
  const result r = run("--config " + cfg + " --frames 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("error: " + cfg + ":4: [render] scene = \"no-such-scene.toml\": no such file", 0), 0u) << r.err;
  // --scene replaces it: then the scene loader names the file it could not read
  const result flag = run("--config " + cfg + " --frames 1 --scene " + scratch_dir() + "/nor-this.toml");
  EXPECT_EQ(flag.status, 2);
  EXPECT_EQ(flag.err.rfind("error: " + scratch_dir() + "/nor-this.toml", 0), 0u) << flag.err;
}

// Item 9: a scene whose [output] shape differs from the panel's keeps its
// whole horizontal extent: trio.toml (320x120, fov_y 22) on the 240x240
// panel is the same scene rendered at 240x240 with the vertical view widened
// by (320/120) / (240/240).
TEST(FirmwareRun, SceneOfAnotherShapeKeepsItsHorizontalExtent) {
  const std::string scene = std::string(SCANSHADE_SOURCE_DIR) + "/scenes/trio.toml";
  const std::string log = scratch_dir() + "/fw_trio.log";
  const result r = run("--display sim --scene " + scene + " --frames 1 --band-lines 240 --spi-log " + log);
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<hal::spi_record> recs;
  ASSERT_TRUE(hal::parse_spi_log(read_all(log), recs));
  hal::panel_config c;
  c.model = hal::controller::st7789;
  c.width = 240;
  c.height = 240;
  sim::panel_sim_config sc = sim::sim_config_for(c, {});
  sc.reset_line = false;
  sim::panel_sim panel(sc);
  ASSERT_TRUE(panel.set_backlight(true).ok());
  for (const hal::spi_record& rec : recs) {
    if (rec.level == hal::dc_level::command && rec.bytes.size() == 1 && rec.bytes[0] == hal::dcs::dispoff) break;
    ASSERT_TRUE(panel.transfer(rec.level, rec.bytes, hal::clock_class::pixel).ok());
    panel.delay_us(200'000);
  }
  int w = 0, h = 0;
  const std::vector<std::uint16_t> shown = panel.view_rgb565(0, w, h);
  ASSERT_EQ(w, 240);
  ASSERT_EQ(h, 240);

  auto render = [&](double fov_y_deg) {
    sim::scene_desc d = sim::load_scene(scene);
    EXPECT_EQ(d.output.width, 320);
    EXPECT_EQ(d.output.height, 120);
    d.output.width = 240;
    d.output.height = 240;
    d.camera.fov_y_deg = fov_y_deg;
    sim::frame_renderer fr(d, {});
    std::vector<std::uint16_t> px(240 * 240);
    fr.render(0, [&](const sim::band_view& b) {
      const auto* p = static_cast<const std::uint16_t*>(b.pixels);
      std::copy(p, p + static_cast<std::ptrdiff_t>(b.lines) * b.width, px.begin() + static_cast<std::ptrdiff_t>(b.y0) * 240);
    });
    return px;
  };
  const double deg = 3.14159265358979323846 / 180.0;
  const double widened = 2.0 * std::atan(std::tan(22.0 * deg / 2.0) * (320.0 / 120.0) / (240.0 / 240.0)) / deg;
  EXPECT_EQ(shown, render(widened));
  EXPECT_NE(shown, render(22.0));  // the scene's own vertical view cuts the outer spheres
}
