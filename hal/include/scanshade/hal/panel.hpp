// The panel layer: what each controller is (GRAM size, init table as data
// with the datasheet delays, how the glass is mounted), and the DBI device
// that turns a panel configuration into MADCTL bits, window offsets and
// CASET/RASET/RAMWR flushes.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "scanshade/hal/dbi_bus.hpp"

namespace scanshade::hal {

namespace dcs {  // MIPI DCS commands
inline constexpr std::uint8_t swreset = 0x01, slpin = 0x10, slpout = 0x11, noron = 0x13,
                              invoff = 0x20, invon = 0x21, dispoff = 0x28, dispon = 0x29,
                              caset = 0x2A, raset = 0x2B, ramwr = 0x2C, madctl = 0x36,
                              colmod = 0x3A;
}  // namespace dcs

namespace madctl {
inline constexpr std::uint8_t my = 0x80, mx = 0x40, mv = 0x20, ml = 0x10, bgr = 0x08, mh = 0x04;
}  // namespace madctl

enum class controller : std::uint8_t { st7789, ili9341, st7735 };

// One entry of an init table: the command, its parameters, then the wait the
// datasheet asks for before the next command.
struct init_step {
  std::uint8_t cmd;
  std::uint8_t length;
  std::array<std::uint8_t, 16> params;
  std::uint16_t delay_ms;
};

// Const facts about a controller (the Zephyr split: config apart from state).
struct controller_desc {
  controller id;
  std::string_view name;
  int ram_width;   // GRAM columns, native orientation
  int ram_height;  // GRAM rows
  // MADCTL MX/MY that show the picture upright at rotation 0: how the glass
  // is usually mounted against the GRAM on these modules.
  bool mount_mx;
  bool mount_my;
  std::uint32_t max_write_hz;  // the datasheet write clock (the default speed)
  std::span<const init_step> init;  // after reset; MADCTL, inversion and DISPON are added
};

const controller_desc& describe(controller id);
bool parse_controller(std::string_view name, controller& out);

enum class colour_order : std::uint8_t { rgb, bgr };

// What the module is: the glass size at rotation 0 and where it sits in GRAM.
struct panel_config {
  controller model = controller::st7789;
  int width = 240;   // glass, at rotation 0 (the controller's native orientation)
  int height = 240;
  int offset_x = 0;  // GRAM columns left of the glass, seen at rotation 0
  int offset_y = 0;  // GRAM rows above the glass, seen at rotation 0
  int rotation = 0;  // 0, 90, 180, 270 (clockwise)
  colour_order order = colour_order::rgb;
  bool invert = false;
};

// The four hidden GRAM margins around the glass, in physical GRAM coordinates
// (before any MADCTL mirroring). Each rotation sees one pair of them.
struct gram_margins {
  int left, top, right, bottom;
};

struct panel_geometry {
  int width, height;          // the picture at the configured rotation
  int column_offset, row_offset;  // added to CASET / RASET
  std::uint8_t madctl;
  gram_margins margins;
};

// Checks sizes, offsets and rotation against the controller.
status validate(const panel_config& cfg);
// Precondition: validate(cfg).ok().
panel_geometry compute_geometry(const panel_config& cfg);

struct rect {
  int x = 0, y = 0, w = 0, h = 0;
};

// The DBI device: one panel on one bus.
class panel_device {
 public:
  panel_device(dbi_bus& bus, const panel_config& cfg);  // cfg validated

  // Hardware reset (if wired) or SWRESET, init table, MADCTL, inversion, DISPON.
  status init();
  // Sends `pixels` (rect.w x rect.h) into rect of the rotated picture.
  status flush(const rect& r, const pixel_view& pixels);
  // DISPOFF + SLPIN, respecting the 120 ms after SLPOUT.
  status sleep();

  const panel_geometry& geometry() const { return geom_; }
  int width() const { return geom_.width; }
  int height() const { return geom_.height; }
  dbi_bus& bus() { return bus_; }

 private:
  status set_window(const rect& r);

  dbi_bus& bus_;
  panel_config cfg_;
  panel_geometry geom_;
  const controller_desc& desc_;
};

// Parameter bytes of CASET/RASET: start and end, big-endian.
inline std::array<std::uint8_t, 4> window_params(int start, int end_inclusive) {
  return {static_cast<std::uint8_t>(start >> 8), static_cast<std::uint8_t>(start & 0xFF),
          static_cast<std::uint8_t>(end_inclusive >> 8),
          static_cast<std::uint8_t>(end_inclusive & 0xFF)};
}

}  // namespace scanshade::hal
