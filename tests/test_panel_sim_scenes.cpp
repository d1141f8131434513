// Every demo scene, every panel preset and rotation: rendered in bands,
// sent through the driver, decoded by the simulated panel, the panel shows
// exactly the directly rendered frame.
#include <gtest/gtest.h>

#include <filesystem>

#include "scanshade/hal/dirty.hpp"
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/panel_sim.hpp"
#include "scanshade/sim/scene_desc.hpp"

using namespace scanshade;
using hal::controller;

TEST(PanelSimScenes, DecodedFramesEqualDirectRenders) {
  const auto rgb = hal::colour_order::rgb, bgr = hal::colour_order::bgr;
  const hal::panel_config presets[] = {
      {controller::st7789, 240, 240, 0, 0, 0, rgb, true},
      {controller::st7789, 135, 240, 52, 40, 0, rgb, true},
      {controller::st7789, 240, 280, 0, 20, 0, rgb, true},
      {controller::ili9341, 240, 320, 0, 0, 0, bgr, false},
      {controller::st7735, 128, 160, 2, 1, 0, bgr, false},
      {controller::st7735, 80, 160, 24, 0, 0, rgb, true},
  };
  int scenes = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(SCANSHADE_SOURCE_DIR) + "/scenes")) {
    if (e.path().extension() != ".toml") continue;
    ++scenes;
    const sim::scene_desc base = sim::load_scene(e.path().string());
    for (hal::panel_config c : presets)
      for (int rot : {0, 90, 180, 270}) {
        c.rotation = rot;
        SCOPED_TRACE(e.path().filename().string() + " " + std::string(hal::describe(c.model).name) +
                     " " + std::to_string(c.width) + "x" + std::to_string(c.height) + " r" +
                     std::to_string(rot));
        const hal::panel_geometry g = hal::compute_geometry(c);
        sim::scene_desc scene = base;
        scene.output.width = g.width;
        scene.output.height = g.height;
        sim::render_options o;
        o.band_lines = 16;
        sim::frame_renderer direct(scene, {});
        std::vector<std::uint16_t> expected(static_cast<std::size_t>(g.width) * g.height);
        direct.render(3, [&](const sim::band_view& b) {
          const auto* px = static_cast<const std::uint16_t*>(b.pixels);
          std::copy(px, px + b.lines * b.width, expected.begin() + b.y0 * g.width);
        });
        sim::panel_sim panel(sim::sim_config_for(c, {}));
        std::vector<std::uint8_t> scratch(4096);
        hal::dbi_bus bus(panel, scratch);
        hal::panel_device device(bus, c);
        ASSERT_TRUE(device.init().ok());
        ASSERT_TRUE(panel.set_backlight(true).ok());
        hal::band_flusher flusher(device, hal::dirty_mode::spans);
        sim::frame_renderer banded(scene, o);
        for (std::uint64_t frame : {2u, 3u}) {
          banded.render(frame, [&](const sim::band_view& b) {
            ASSERT_TRUE(flusher.band(b.y0, {static_cast<const std::uint16_t*>(b.pixels), b.width,
                                            b.lines, b.width}).ok());
          });
          flusher.end_frame();
        }
        int w, h;
        ASSERT_EQ(panel.view_rgb565(rot, w, h), expected);
        EXPECT_TRUE(panel.violations().empty());
      }
  }
  EXPECT_GE(scenes, 1);
}
