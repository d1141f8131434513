// scanshade-fw configuration: presets load, every error names FILE:LINE.
#include <gtest/gtest.h>

#include <filesystem>

#include "fw_config.hpp"

using namespace scanshade;

namespace {
const std::string data = std::string(SCANSHADE_TEST_DATA) + "/fw/";

std::string error_of(const std::string& file) {
  try {
    fw::load_config(data + file);
  } catch (const fw::config_error& e) {
    return e.what();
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
  EXPECT_EQ(range.rfind(data + "out_of_range.toml:5: mode = 4 is out of range 0..3", 0), 0u) << range;
  const std::string wide = error_of("too_wide.toml");
  EXPECT_EQ(wide.rfind(data + "too_wide.toml:2: ", 0), 0u) << wide;
  EXPECT_NE(wide.find("rotation = 90"), std::string::npos) << wide;
  EXPECT_NE(error_of("bad_enum.toml").find(":2: dirty must be"), std::string::npos);
  EXPECT_NE(error_of("no_such_file.toml").find("cannot read"), std::string::npos);
}
