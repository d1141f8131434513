// scanshade-fw configuration: presets load, every error names FILE:LINE.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "fw_config.hpp"
#include "scratch_dir.hpp"

using namespace scanshade;

namespace {
const std::string data = std::string(SCANSHADE_TEST_DATA) + "/fw/";

// This process's scratch folder (scratch_dir.hpp: kept when a test fails).
const std::string& scratch_dir() { return test::scratch_dir("scanshade-fw-config"); }

std::string error_of(const std::string& file) {
  try {
    fw::load_config(data + file);
  } catch (const fw::config_error& e) {
    return e.what();
  }
  return "";
}
// The message of a config with this text (written to a scratch file), or "".
std::string error_of_text(const std::string& text, const std::string& name = "c.toml") {
  const std::string path = (std::filesystem::path(scratch_dir()) / name).string();
  std::ofstream(path) << text;
  try {
    fw::validate_config(fw::load_config(path));
  } catch (const fw::config_error& e) {
    return std::string(e.what()).substr(path.size());
  }
  return "";
}
}  // namespace

TEST(FirmwareConfig, PresetsLoadAndValidate) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(SCANSHADE_SOURCE_DIR) +
                                                           "/firmware/presets")) {
    SCOPED_TRACE(e.path().string());
    const fw::fw_config c = fw::load_config(e.path().string());
    EXPECT_NO_THROW(fw::validate_config(c));
    EXPECT_FALSE(c.simulate);
    EXPECT_GE(c.pins.dc, 0);
    ++n;
  }
  EXPECT_GE(n, 3);
}

TEST(FirmwareConfig, ReadsEveryTable) {
  const fw::fw_config c = fw::load_config(data + "sim_st7735.toml");
  EXPECT_TRUE(c.simulate);
  EXPECT_EQ(c.panel.model, hal::controller::st7735);
  EXPECT_EQ(c.panel.offset_x, 2);
  EXPECT_EQ(c.panel.offset_y, 1);
  EXPECT_EQ(c.panel.order, hal::colour_order::bgr);
  EXPECT_EQ(c.band_lines, 16);
  EXPECT_EQ(c.dirty, hal::dirty_mode::spans);
  EXPECT_EQ(c.spi.pixel_hz, hal::describe(hal::controller::st7735).max_write_hz);
}

TEST(FirmwareConfig, ErrorsNameFileAndLine) {
  EXPECT_EQ(error_of("bad_syntax.toml").rfind(data + "bad_syntax.toml:4: ", 0), 0u)
      << error_of("bad_syntax.toml");
  const std::string unknown = error_of("unknown_key.toml");
  EXPECT_EQ(unknown.rfind(data + "unknown_key.toml:4: unknown key panel.widht", 0), 0u) << unknown;
  const std::string range = error_of("out_of_range.toml");
  EXPECT_EQ(range.rfind(data + "out_of_range.toml:5: [spi] mode = 4 is out of range 0..3", 0), 0u) << range;
  const std::string wide = error_of("too_wide.toml");
  EXPECT_EQ(wide.rfind(data + "too_wide.toml:2: ", 0), 0u) << wide;
  EXPECT_NE(wide.find("rotation = 90"), std::string::npos) << wide;
  EXPECT_NE(error_of("bad_enum.toml").find(":2: [render] dirty = \"sometimes\" must be"), std::string::npos);
  EXPECT_NE(error_of("no_such_file.toml").find("cannot read"), std::string::npos);
}

// Issue 15, items 10 and 13: messages name the table and show the value as
// written; a float where an integer belongs is refused without converting it.
TEST(FirmwareConfig, MessagesNameTheTableAndTheValue) {
  EXPECT_EQ(error_of_text("[gpio]\ndc = -2\n"),
            ":2: [gpio] dc = -2 is out of range 0..1023 (the D/C line must be wired: 4-wire SPI panels need it)");
  EXPECT_EQ(error_of_text("[gpio]\nreset = -2\n"), ":2: [gpio] reset = -2 is out of range -1 (not wired) or 0..1023");
  EXPECT_EQ(error_of_text("[gpio]\nreset = -1\nbacklight = -1\ncs = -1\n"), "");
  EXPECT_EQ(error_of_text("[panel]\nwidth = 240.5\n"), ":2: [panel] width = 240.5 must be an integer");
  EXPECT_EQ(error_of_text("[panel]\nwidth = 1e300\n"), ":2: [panel] width = 1e300 must be an integer");
  EXPECT_EQ(error_of_text("[render]\nframes = -1e300\n"), ":2: [render] frames = -1e300 must be an integer");
  EXPECT_EQ(error_of_text("[spi]\nspeed_hz = \"fast\"\n"), ":2: [spi] speed_hz = \"fast\" must be an integer");
  EXPECT_EQ(error_of_text("[panel]\noffset = [-1, 0]\n"), ":2: [panel] offset = [-1, 0] is out of range: each of x, y 0..200");
  EXPECT_EQ(error_of_text("[panel]\noffset = [1.5, 0]\n").rfind(":2: [panel] offset = [1.5, 0] must be [x, y]", 0), 0u);
  EXPECT_EQ(error_of_text("[panel]\nrotation = 45\n"), ":2: [panel] rotation = 45 must be 0, 90, 180 or 270");
  EXPECT_EQ(error_of_text("[render]\ndirty = \"some\"\n").rfind(":2: [render] dirty = \"some\" must be", 0), 0u);
}

// Item 10: a scene the file names that is not there is the file's error, at its line.
TEST(FirmwareConfig, MissingSceneNamesTheConfigLine) {
  EXPECT_EQ(error_of_text("[render]\nband_lines = 8\nscene = \"nosuch.toml\"\n"),
            ":3: [render] scene = \"nosuch.toml\": no such file (looked for " +
                (std::filesystem::path(scratch_dir()) / "nosuch.toml").string() +
                " and nosuch.toml)");
  EXPECT_EQ(error_of_text("[render]\nscene = \"/no/such/scene.toml\"\n"),
            ":2: [render] scene = \"/no/such/scene.toml\": no such file (looked for /no/such/scene.toml)");
  EXPECT_EQ(error_of_text("[render]\nscene = \"pattern\"\n"), "");
  // a scene beside the config is found from anywhere
  error_of_text("", "beside.toml");
  EXPECT_EQ(error_of_text("[render]\nscene = \"beside.toml\"\n"), "");
}
