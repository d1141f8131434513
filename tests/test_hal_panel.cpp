// Panel layer: MADCTL and offsets per controller and rotation, init and
// flush byte streams, chunking, the SPI log format and the errno messages.
#include <gtest/gtest.h>

#include <filesystem>

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include "hal_recording_link.hpp"
#include "scanshade/hal/dirty.hpp"
#include "scanshade/hal/errors.hpp"
#include "scanshade/hal/panel.hpp"
#include "scanshade/hal/spi_log.hpp"
#include "scratch_dir.hpp"

using namespace scanshade;
using hal::controller;

namespace {

// This process's scratch folder (scratch_dir.hpp: kept when a test fails).
const std::string& scratch_dir() { return test::scratch_dir("scanshade-hal"); }


hal::panel_config cfg(controller m, int w, int h, int ox, int oy, int rot,
                      hal::colour_order o = hal::colour_order::rgb) {
  hal::panel_config c;
  c.model = m;
  c.width = w;
  c.height = h;
  c.offset_x = ox;
  c.offset_y = oy;
  c.rotation = rot;
  c.order = o;
  return c;
}

struct geometry_case {
  const char* what;
  hal::panel_config config;
  int madctl, col, row, width, height;
};

}  // namespace

// Expected values are those of drivers known to work on these modules
// (Linux ili9341/st7735r, Adafruit ST77xx/ILI9341, TFT_eSPI's T-Display).
TEST(HalPanel, MadctlAndOffsetsPerRotation) {
  const auto bgr = hal::colour_order::bgr;
  const geometry_case cases[] = {
      {"st7789 240x240 r0", cfg(controller::st7789, 240, 240, 0, 0, 0), 0x00, 0, 0, 240, 240},
      {"st7789 240x240 r90", cfg(controller::st7789, 240, 240, 0, 0, 90), 0x60, 0, 0, 240, 240},
      {"st7789 240x240 r180", cfg(controller::st7789, 240, 240, 0, 0, 180), 0xC0, 0, 80, 240, 240},
      {"st7789 240x240 r270", cfg(controller::st7789, 240, 240, 0, 0, 270), 0xA0, 80, 0, 240, 240},
      {"st7789 135x240 r0", cfg(controller::st7789, 135, 240, 52, 40, 0), 0x00, 52, 40, 135, 240},
      {"st7789 135x240 r90", cfg(controller::st7789, 135, 240, 52, 40, 90), 0x60, 40, 53, 240, 135},
      {"st7789 135x240 r180", cfg(controller::st7789, 135, 240, 52, 40, 180), 0xC0, 53, 40, 135, 240},
      {"st7789 135x240 r270", cfg(controller::st7789, 135, 240, 52, 40, 270), 0xA0, 40, 52, 240, 135},
      {"st7789 240x280 r90", cfg(controller::st7789, 240, 280, 0, 20, 90), 0x60, 20, 0, 280, 240},
      {"ili9341 r0", cfg(controller::ili9341, 240, 320, 0, 0, 0, bgr), 0x48, 0, 0, 240, 320},
      {"ili9341 r90", cfg(controller::ili9341, 240, 320, 0, 0, 90, bgr), 0x28, 0, 0, 320, 240},
      {"ili9341 r180", cfg(controller::ili9341, 240, 320, 0, 0, 180, bgr), 0x88, 0, 0, 240, 320},
      {"ili9341 r270", cfg(controller::ili9341, 240, 320, 0, 0, 270, bgr), 0xE8, 0, 0, 320, 240},
      {"st7735 green r0", cfg(controller::st7735, 128, 160, 2, 1, 0, bgr), 0xC8, 2, 1, 128, 160},
      {"st7735 green r90", cfg(controller::st7735, 128, 160, 2, 1, 90, bgr), 0xA8, 1, 2, 160, 128},
      {"st7735 green r180", cfg(controller::st7735, 128, 160, 2, 1, 180, bgr), 0x08, 2, 1, 128, 160},
      {"st7735 green r270", cfg(controller::st7735, 128, 160, 2, 1, 270, bgr), 0x68, 1, 2, 160, 128},
      // 1.44": the glass sits 3 rows from one end of the 162-row GRAM, 31 from the other.
      {"st7735 144 r0", cfg(controller::st7735, 128, 128, 2, 3, 0, bgr), 0xC8, 2, 3, 128, 128},
      {"st7735 144 r90", cfg(controller::st7735, 128, 128, 2, 3, 90, bgr), 0xA8, 3, 2, 128, 128},
      {"st7735 144 r180", cfg(controller::st7735, 128, 128, 2, 3, 180, bgr), 0x08, 2, 31, 128, 128},
      {"st7735 144 r270", cfg(controller::st7735, 128, 128, 2, 3, 270, bgr), 0x68, 31, 2, 128, 128},
      {"st7735 mini r0", cfg(controller::st7735, 80, 160, 24, 0, 0), 0xC0, 24, 0, 80, 160},
      {"st7735 mini r180", cfg(controller::st7735, 80, 160, 24, 0, 180), 0x00, 28, 2, 80, 160},
  };
  for (const geometry_case& c : cases) {
    SCOPED_TRACE(c.what);
    ASSERT_TRUE(hal::validate(c.config).ok()) << hal::validate(c.config).message();
    const hal::panel_geometry g = hal::compute_geometry(c.config);
    EXPECT_EQ(g.madctl, c.madctl);
    EXPECT_EQ(g.column_offset, c.col);
    EXPECT_EQ(g.row_offset, c.row);
    EXPECT_EQ(g.width, c.width);
    EXPECT_EQ(g.height, c.height);
  }
}

TEST(HalPanel, ValidateRejectsWhatDoesNotFit) {
  auto c = cfg(controller::st7735, 160, 80, 0, 0, 0);
  hal::status s = hal::validate(c);
  EXPECT_EQ(s.code(), hal::errc::invalid_argument);
  EXPECT_NE(s.message().find("width = 80, height = 160"), std::string::npos) << s.message();
  EXPECT_FALSE(hal::validate(cfg(controller::st7789, 240, 240, 0, 81, 0)).ok());
  EXPECT_FALSE(hal::validate(cfg(controller::st7789, 240, 240, 0, 0, 45)).ok());
}

TEST(HalPanel, St7789InitStream) {
  test::recording_link link;
  std::uint8_t scratch[64];
  hal::dbi_bus bus(link, scratch);
  auto c = cfg(controller::st7789, 240, 240, 0, 0, 90);
  c.invert = true;
  hal::panel_device panel(bus, c);
  ASSERT_TRUE(panel.init().ok());
  const std::vector<std::string> expected{
      "R1", "D20", "R0", "D120000",   // hardware reset, 120 ms
      "C01", "D120000",               // SWRESET, 120 ms before SLPOUT
      "C11", "D120000",               // SLPOUT
      "C3A", "P55",                   // COLMOD 16 bit
      "C13",                          // NORON
      "C36", "P60",                   // MADCTL MV|MX for 90 degrees
      "C21",                          // INVON
      "C29", "D20000"};               // DISPON
  EXPECT_EQ(link.events, expected);
  for (std::size_t i = 0; i < link.events.size(); ++i)
    EXPECT_EQ(link.clocks[i], hal::clock_class::command) << i;
}

TEST(HalPanel, InitWithoutResetLineUsesSwreset) {
  for (controller m : {controller::st7789, controller::ili9341, controller::st7735}) {
    test::recording_link link(4096, false);
    std::uint8_t scratch[64];
    hal::dbi_bus bus(link, scratch);
    const auto& d = hal::describe(m);
    hal::panel_device panel(bus, cfg(m, d.ram_width == 132 ? 128 : 240, 160, 0, 0, 0));
    ASSERT_TRUE(panel.init().ok());
    ASSERT_GE(link.events.size(), 3u);
    EXPECT_EQ(link.events[0], "C01") << d.name;
    EXPECT_EQ(link.events[1], "D120000") << d.name;
    EXPECT_EQ(link.events.back(), "D20000");
    EXPECT_EQ(link.events[link.events.size() - 2], "C29");
  }
}

TEST(HalPanel, FlushStreamWindowsWithOffsetsAndBigEndianPixels) {
  test::recording_link link;
  std::uint8_t scratch[64];
  hal::dbi_bus bus(link, scratch);
  hal::panel_device panel(bus, cfg(controller::st7789, 240, 240, 0, 0, 180));
  const std::uint16_t px[4] = {0xF800, 0x07E0, 0x001F, 0x1234};
  ASSERT_TRUE(panel.flush({10, 5, 2, 2}, {px, 2, 2, 2}).ok());
  const std::vector<std::string> expected{"C2A", "P00 0A 00 0B",  // columns 10..11
                                          "C2B", "P00 55 00 56",  // rows 80+5..80+6
                                          "C2C", "PF8 00 07 E0 00 1F 12 34"};
  EXPECT_EQ(link.events, expected);
  EXPECT_EQ(link.clocks.back(), hal::clock_class::pixel);
  EXPECT_EQ(bus.counters().pixel_bytes, 8u);
  EXPECT_EQ(bus.counters().command_bytes, 11u);
}

TEST(HalPanel, PixelsAreChunkedToTheTransferLimitOnPixelBoundaries) {
  test::recording_link link(7);  // odd limit: chunks must stay even
  std::uint8_t scratch[1024];
  hal::dbi_bus bus(link, scratch);
  std::vector<std::uint16_t> px(50, 0xABCD);
  ASSERT_TRUE(bus.write_pixels({px.data(), 10, 5, 10}).ok());
  std::size_t total = 0;
  for (std::size_t n : link.sizes) {
    EXPECT_LE(n, 7u);
    EXPECT_EQ(n % 2, 0u);
    total += n;
  }
  EXPECT_EQ(total, 100u);
  EXPECT_EQ(link.events.size(), 17u);  // 16 x 6 bytes + 4
}

TEST(HalPanel, SpiLogRecordsEveryTransferAndIsAtomic) {
  const std::string path = scratch_dir() + "/hal_spi.log";
  std::remove(path.c_str());
  test::recording_link link(4);
  std::uint8_t scratch[64];
  hal::dbi_bus bus(link, scratch);
  {
    hal::spi_log log;
    ASSERT_TRUE(log.open(path).ok());
    bus.set_log(&log);
    const std::uint8_t p[2] = {0x12, 0x34};
    ASSERT_TRUE(bus.command(0x2A, p).ok());
    const std::uint16_t px[3] = {1, 2, 3};
    ASSERT_TRUE(bus.write_pixels({px, 3, 1, 3}).ok());
    EXPECT_FALSE(std::ifstream(path).good());  // not there until closed
    ASSERT_TRUE(log.close().ok());
  }
  std::ifstream f(path, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), {});
  const std::vector<std::uint8_t> expected{0, 1, 0, 0, 0, 0x2A, 1, 2, 0, 0, 0, 0x12, 0x34,
                                           1, 4, 0, 0, 0, 0, 1, 0, 2, 1, 2, 0, 0, 0, 0, 3};
  EXPECT_EQ(bytes, expected);
  std::vector<hal::spi_record> recs;
  ASSERT_TRUE(hal::parse_spi_log(bytes, recs));
  EXPECT_EQ(recs.size(), 4u);
  bytes.pop_back();
  recs.clear();
  EXPECT_FALSE(hal::parse_spi_log(bytes, recs));
}

TEST(HalErrors, SpidevMessagesNameTheFix) {
  EXPECT_NE(hal::spidev_open_message("/dev/spidev9.9", ENOENT).find("dtparam=spi=on"),
            std::string::npos);
  EXPECT_NE(hal::spidev_open_message("/dev/spidev0.0", EACCES).find("spi group"), std::string::npos);
  EXPECT_NE(hal::spidev_ioctl_message("/dev/spidev0.0", "SPI_IOC_MESSAGE", EMSGSIZE).find("bufsiz"),
            std::string::npos);
  EXPECT_EQ(hal::errc_from_errno(ENOENT), hal::errc::not_found);
  EXPECT_EQ(hal::errc_from_errno(EACCES), hal::errc::permission_denied);
  EXPECT_EQ(hal::errc_from_errno(EBUSY), hal::errc::busy);
}

TEST(HalErrors, GpioMessagesNameConsumerChipsAndGroups) {
  const std::string busy = hal::gpio_line_message("gpiochip0", 25, "dc", EBUSY, "spi0 CS1", 54);
  EXPECT_NE(busy.find("\"spi0 CS1\""), std::string::npos) << busy;
  EXPECT_NE(busy.find("line 25 (dc)"), std::string::npos) << busy;
  const std::string missing = hal::gpio_line_message("gpiochip0", 99, "reset", EINVAL, "", 54);
  EXPECT_NE(missing.find("0..53"), std::string::npos) << missing;
  const std::string perm = hal::gpio_line_message("gpiochip0", 24, "backlight", EACCES, "", 54);
  EXPECT_NE(perm.find("gpio group"), std::string::npos);
  const std::string chip = hal::gpio_chip_message("pinctrl-foo", ENOENT, "gpiochip0 [pinctrl-bcm2711]");
  EXPECT_NE(chip.find("pinctrl-bcm2711"), std::string::npos) << chip;
  EXPECT_NE(hal::gpio_chip_message("gpiochip0", ENOSYS, "").find("libgpiod"), std::string::npos);
}

// Wire-order pixels (the core's rgb565_be) go out as the same transfers as
// the host-order values they encode: full-width views from the caller's
// memory, narrower ones (a dirty span) copied row by row.
TEST(HalPanel, WireOrderPixelsSendTheSameTransfers) {
  std::vector<std::uint16_t> host(12 * 7), wire(host.size());
  for (std::size_t i = 0; i < host.size(); ++i) {
    host[i] = static_cast<std::uint16_t>(0x1234 + 977 * i);
    const std::uint8_t be[2] = {static_cast<std::uint8_t>(host[i] >> 8), static_cast<std::uint8_t>(host[i] & 0xFF)};
    std::memcpy(&wire[i], be, 2);
  }
  struct region {
    int x, y, w, h;
  };
  for (const std::size_t limit : {6u, 7u, 64u, 4096u})
    for (const region r : {region{0, 0, 12, 7}, region{0, 2, 12, 1}, region{3, 1, 5, 4}, region{11, 0, 1, 7}}) {
      SCOPED_TRACE("limit " + std::to_string(limit) + " region " + std::to_string(r.x) + "," + std::to_string(r.y) +
                   " " + std::to_string(r.w) + "x" + std::to_string(r.h));
      test::recording_link a(limit), b(limit);
      std::vector<std::uint8_t> sa(64), sb(64);
      hal::dbi_bus bus_a(a, sa), bus_b(b, sb);
      const std::ptrdiff_t at = r.y * 12 + r.x;
      ASSERT_TRUE(bus_a.write_pixels({host.data() + at, r.w, r.h, 12}).ok());
      ASSERT_TRUE(bus_b.write_pixels({wire.data() + at, r.w, r.h, 12, hal::pixel_order::wire}).ok());
      EXPECT_EQ(a.events, b.events);
      EXPECT_FALSE(b.events.empty());
      EXPECT_EQ(bus_a.counters().transfers, bus_b.counters().transfers);
      EXPECT_EQ(bus_b.zero_copy_bytes(), r.w == 12 || r.h == 1 ? static_cast<std::uint64_t>(2 * r.w * r.h) : 0u);
    }
}
