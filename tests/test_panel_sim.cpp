// The simulated panel: what the driver sends, decoded as the controller
// would, shows exactly the picture the host rendered, in every rotation of
// every panel preset; wrong settings show as wrong pictures; protocol faults
// are caught.
#include <gtest/gtest.h>

#include <cerrno>
#include <random>

#include "scanshade/hal/dirty.hpp"
#include "scanshade/hal/panel.hpp"
#include "scanshade/hal/test_pattern.hpp"
#include "scanshade/sim/panel_sim.hpp"

using namespace scanshade;
using hal::controller;

namespace {

struct preset {
  const char* name;
  hal::panel_config cfg;
};

hal::panel_config make(controller m, int w, int h, int ox, int oy, hal::colour_order o, bool inv) {
  hal::panel_config c;
  c.model = m;
  c.width = w;
  c.height = h;
  c.offset_x = ox;
  c.offset_y = oy;
  c.order = o;
  c.invert = inv;
  return c;
}

const auto rgb = hal::colour_order::rgb;
const auto bgr = hal::colour_order::bgr;
const preset presets[] = {
    {"st7789 240x240", make(controller::st7789, 240, 240, 0, 0, rgb, true)},
    {"st7789 240x320", make(controller::st7789, 240, 320, 0, 0, rgb, false)},
    {"st7789 135x240", make(controller::st7789, 135, 240, 52, 40, rgb, true)},
    {"st7789 240x280", make(controller::st7789, 240, 280, 0, 20, rgb, true)},
    {"ili9341 240x320", make(controller::ili9341, 240, 320, 0, 0, bgr, false)},
    {"st7735 128x160", make(controller::st7735, 128, 160, 2, 1, bgr, false)},
    {"st7735 128x128", make(controller::st7735, 128, 128, 2, 3, bgr, false)},
    {"st7735 80x160", make(controller::st7735, 80, 160, 24, 0, rgb, true)},
};

struct rig {
  sim::panel_sim panel;
  std::vector<std::uint8_t> scratch = std::vector<std::uint8_t>(4096);
  hal::dbi_bus bus;
  hal::panel_device device;
  rig(const hal::panel_config& c, const sim::panel_sim_config& s)
      : panel(s), bus(panel, scratch, s.clocks), device(bus, c) {}
};

std::vector<std::uint16_t> pattern(int w, int h, std::uint64_t frame) {
  std::vector<std::uint16_t> f(static_cast<std::size_t>(w) * h);
  hal::test_pattern_band(f.data(), 0, h, w, h, frame);
  return f;
}

void send_frame(hal::band_flusher& flusher, const std::vector<std::uint16_t>& f, int w, int h,
                int band_lines) {
  for (int y = 0; y < h; y += band_lines) {
    const int n = std::min(band_lines, h - y);
    ASSERT_TRUE(flusher.band(y, {f.data() + static_cast<std::ptrdiff_t>(y) * w, w, n, w}).ok());
  }
  flusher.end_frame();
}

}  // namespace

TEST(PanelSim, EveryPresetAndRotationDecodesToTheRenderedFrame) {
  for (const preset& p : presets)
    for (int rot : {0, 90, 180, 270}) {
      SCOPED_TRACE(std::string(p.name) + " rotation " + std::to_string(rot));
      hal::panel_config c = p.cfg;
      c.rotation = rot;
      ASSERT_TRUE(hal::validate(c).ok());
      rig r(c, sim::sim_config_for(c, {}));
      ASSERT_TRUE(r.device.init().ok());
      ASSERT_TRUE(r.panel.set_backlight(true).ok());
      const int w = r.device.width(), h = r.device.height();
      hal::band_flusher flusher(r.device, hal::dirty_mode::off);
      for (std::uint64_t frame : {0u, 7u}) {
        const auto expected = pattern(w, h, frame);
        send_frame(flusher, expected, w, h, 16);
        int vw = 0, vh = 0;
        const auto seen = r.panel.view_rgb565(rot, vw, vh);
        ASSERT_EQ(vw, w);
        ASSERT_EQ(vh, h);
        ASSERT_EQ(seen, expected);
      }
      EXPECT_TRUE(r.panel.violations().empty()) << r.panel.violations().front();
      EXPECT_TRUE(r.panel.display_on());
      EXPECT_FALSE(r.panel.sleeping());
      ASSERT_TRUE(r.device.sleep().ok());
      EXPECT_TRUE(r.panel.sleeping());
      EXPECT_TRUE(r.panel.violations().empty()) << r.panel.violations().front();
    }
}

TEST(PanelSim, WrongColourOrderOrInversionShows) {
  hal::panel_config c = presets[0].cfg;  // IPS, RGB
  const int w = 240, h = 240;
  const auto expected = pattern(w, h, 0);
  for (int variant = 0; variant < 2; ++variant) {
    sim::panel_sim_config s = sim::sim_config_for(c, {});
    (variant == 0 ? s.glass_bgr : s.glass_inverted) ^= true;  // the module differs from the config
    rig r(c, s);
    ASSERT_TRUE(r.device.init().ok());
    ASSERT_TRUE(r.panel.set_backlight(true).ok());
    hal::band_flusher flusher(r.device, hal::dirty_mode::off);
    send_frame(flusher, expected, w, h, 240);
    int vw, vh;
    const auto seen = r.panel.view_rgb565(0, vw, vh);
    const std::uint16_t red_bar = expected[static_cast<std::size_t>(10) * w + 5 * w / 8 + 1];
    ASSERT_EQ(red_bar, 0xF800);
    const std::uint16_t shown = seen[static_cast<std::size_t>(10) * w + 5 * w / 8 + 1];
    EXPECT_EQ(shown, variant == 0 ? 0x001F : static_cast<std::uint16_t>(~0xF800));
  }
}

TEST(PanelSim, DirtyModeSendsFewerBytesAndDecodesTheSameFrames) {
  for (hal::dirty_mode mode : {hal::dirty_mode::rows, hal::dirty_mode::spans}) {
    hal::panel_config c = presets[0].cfg;
    c.rotation = 90;
    rig full(c, sim::sim_config_for(c, {})), dirty(c, sim::sim_config_for(c, {}));
    for (rig* r : {&full, &dirty}) {
      ASSERT_TRUE(r->device.init().ok());
      ASSERT_TRUE(r->panel.set_backlight(true).ok());
      r->panel.clear_counters();
    }
    hal::band_flusher f_full(full.device, hal::dirty_mode::off), f_dirty(dirty.device, mode);
    for (std::uint64_t frame = 0; frame < 30; ++frame) {
      const auto expected = pattern(240, 240, frame);
      send_frame(f_full, expected, 240, 240, 24);
      send_frame(f_dirty, expected, 240, 240, 24);
      int w, h;
      ASSERT_EQ(dirty.panel.view_rgb565(90, w, h), expected) << "frame " << frame;
    }
    EXPECT_LT(dirty.panel.bytes() * 4, full.panel.bytes())
        << "dirty " << dirty.panel.bytes() << " full " << full.panel.bytes();
    EXPECT_LT(dirty.panel.spi_seconds(), full.panel.spi_seconds());
    EXPECT_TRUE(dirty.panel.violations().empty());
  }
}

TEST(PanelSim, RamwrAutoIncrementsAndWrapsInsideTheWindow) {
  hal::panel_config c = presets[1].cfg;  // 240x320, no offsets, MADCTL 0
  rig r(c, sim::sim_config_for(c, {}));
  ASSERT_TRUE(r.device.init().ok());
  const std::uint16_t px[5] = {1, 2, 3, 4, 5};
  const auto ca = hal::window_params(10, 11), ra = hal::window_params(20, 21);
  ASSERT_TRUE(r.bus.command(hal::dcs::caset, ca).ok());
  ASSERT_TRUE(r.bus.command(hal::dcs::raset, ra).ok());
  ASSERT_TRUE(r.bus.command(hal::dcs::ramwr).ok());
  ASSERT_TRUE(r.bus.write_pixels({px, 5, 1, 5}).ok());
  EXPECT_EQ(r.panel.gram(10, 20), 5);  // the fifth pixel wrapped to the window start
  EXPECT_EQ(r.panel.gram(11, 20), 2);
  EXPECT_EQ(r.panel.gram(10, 21), 3);
  EXPECT_EQ(r.panel.gram(11, 21), 4);
  EXPECT_EQ(r.panel.gram(12, 20), 0);
}

TEST(PanelSim, CatchesMissingWaitsAndBadWindows) {
  sim::panel_sim_config s;
  s.reset_line = false;
  sim::panel_sim panel(s);
  std::uint8_t scratch[64];
  hal::dbi_bus bus(panel, scratch);
  ASSERT_TRUE(bus.command(hal::dcs::swreset).ok());
  ASSERT_TRUE(bus.command(hal::dcs::slpout).ok());  // no 120 ms wait
  ASSERT_GE(panel.violations().size(), 1u);
  const auto bad = hal::window_params(0, 240);  // 241 columns on a 240-wide GRAM
  panel.delay_us(200'000);
  ASSERT_TRUE(bus.command(hal::dcs::caset, bad).ok());
  EXPECT_NE(panel.violations().back().find("CASET"), std::string::npos);
  ASSERT_TRUE(bus.command(hal::dcs::ramwr).ok());
  EXPECT_NE(panel.violations().back().find("COLMOD"), std::string::npos);
}

TEST(PanelSim, RejectsTransfersLongerThanTheLinkLimit) {
  sim::panel_sim_config s;
  s.max_transfer = 16;
  sim::panel_sim panel(s);
  std::uint8_t big[32] = {};
  const hal::status st = panel.transfer(hal::dc_level::data, big, hal::clock_class::pixel);
  EXPECT_EQ(st.sys_errno(), EMSGSIZE);
}

TEST(PanelSim, CountsBytesAndModelsSpiTime) {
  hal::panel_config c = presets[0].cfg;
  hal::bus_clocks clocks{10'000'000, 40'000'000};
  rig r(c, sim::sim_config_for(c, clocks));
  ASSERT_TRUE(r.device.init().ok());
  r.panel.clear_counters();
  const std::uint64_t before = r.bus.counters().bytes();
  hal::band_flusher flusher(r.device, hal::dirty_mode::off);
  send_frame(flusher, pattern(240, 240, 0), 240, 240, 240);
  EXPECT_EQ(r.panel.pixel_bytes(), 240u * 240u * 2u);
  EXPECT_EQ(r.panel.command_bytes(), 11u);
  EXPECT_NEAR(r.panel.spi_seconds(), 115200 * 8 / 40e6 + 11 * 8 / 10e6, 1e-6);
  EXPECT_EQ(r.bus.counters().bytes() - before, r.panel.bytes());
}
