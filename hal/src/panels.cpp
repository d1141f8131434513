// Init tables as data. Delays are the datasheets' minimums rounded up:
// SWRESET: 5 ms before any command, 120 ms before SLPOUT (we wait 120);
// SLPOUT: 5 ms before the next command, 120 ms before SLPIN (we wait 120 so
// a stop right after start-up may send SLPIN at once).
// MADCTL, INVON/INVOFF and DISPON follow the table (panel_device::init).
#include <array>

#include "scanshade/hal/panel.hpp"

namespace scanshade::hal {
namespace {

constexpr init_step step(std::uint8_t cmd, std::uint16_t delay_ms = 0) {
  return {cmd, 0, {}, delay_ms};
}
template <typename... P>
constexpr init_step step_p(std::uint8_t cmd, std::uint16_t delay_ms, P... p) {
  return {cmd, static_cast<std::uint8_t>(sizeof...(P)), {static_cast<std::uint8_t>(p)...}, delay_ms};
}

// ST7789V: after reset it only needs sleep out and the pixel format; the
// porch, gate and power defaults of the OTP are right for the modules.
constexpr std::array st7789_init{
    step(dcs::swreset, 120),
    step(dcs::slpout, 120),
    step_p(dcs::colmod, 0, 0x55),  // 16 bit/pixel, 65K colours
    step(dcs::noron, 0),
};

// ILI9341: the vendor power, VCOM and gamma settings the 2.4"/2.8" modules
// are tuned for (as in the Linux mi0283qt/ili9341 and Adafruit drivers).
constexpr std::array ili9341_init{
    step(dcs::swreset, 120),
    step_p(0xCF, 0, 0x00, 0xC1, 0x30),              // power control B
    step_p(0xED, 0, 0x64, 0x03, 0x12, 0x81),        // power on sequence
    step_p(0xE8, 0, 0x85, 0x00, 0x78),              // driver timing A
    step_p(0xCB, 0, 0x39, 0x2C, 0x00, 0x34, 0x02),  // power control A
    step_p(0xF7, 0, 0x20),                          // pump ratio
    step_p(0xEA, 0, 0x00, 0x00),                    // driver timing B
    step_p(0xC0, 0, 0x23),                          // PWCTR1: VRH
    step_p(0xC1, 0, 0x10),                          // PWCTR2
    step_p(0xC5, 0, 0x3E, 0x28),                    // VMCTR1
    step_p(0xC7, 0, 0x86),                          // VMCTR2
    step_p(dcs::colmod, 0, 0x55),
    step_p(0xB1, 0, 0x00, 0x18),                    // frame rate 79 Hz
    step_p(0xB6, 0, 0x08, 0x82, 0x27),              // display function control
    step_p(0xF2, 0, 0x00),                          // 3-gamma off
    step_p(0x26, 0, 0x01),                          // gamma curve 1
    step_p(0xE0, 0, 0x0F, 0x31, 0x2B, 0x0C, 0x0E, 0x08, 0x4E, 0xF1, 0x37, 0x07, 0x10, 0x03,
           0x0E, 0x09, 0x00),
    step_p(0xE1, 0, 0x00, 0x0E, 0x14, 0x03, 0x11, 0x07, 0x31, 0xC1, 0x48, 0x08, 0x0F, 0x0C,
           0x31, 0x36, 0x0F),
    step(dcs::slpout, 120),
    step(dcs::noron, 0),
};

// ST7735R/S: frame rate, power and gamma for the 1.8"/1.44"/0.96" modules.
constexpr std::array st7735_init{
    step(dcs::swreset, 120),
    step(dcs::slpout, 120),
    step_p(0xB1, 0, 0x01, 0x2C, 0x2D),                    // FRMCTR1
    step_p(0xB2, 0, 0x01, 0x2C, 0x2D),                    // FRMCTR2
    step_p(0xB3, 0, 0x01, 0x2C, 0x2D, 0x01, 0x2C, 0x2D),  // FRMCTR3
    step_p(0xB4, 0, 0x07),                                // INVCTR: no line inversion
    step_p(0xC0, 0, 0xA2, 0x02, 0x84),                    // PWCTR1
    step_p(0xC1, 0, 0xC5),                                // PWCTR2
    step_p(0xC2, 0, 0x0A, 0x00),                          // PWCTR3
    step_p(0xC3, 0, 0x8A, 0x2A),                          // PWCTR4
    step_p(0xC4, 0, 0x8A, 0xEE),                          // PWCTR5
    step_p(0xC5, 0, 0x0E),                                // VMCTR1
    step_p(dcs::colmod, 0, 0x05),                         // 16 bit/pixel
    step_p(0xE0, 0, 0x02, 0x1C, 0x07, 0x12, 0x37, 0x32, 0x29, 0x2D, 0x29, 0x25, 0x2B, 0x39,
           0x00, 0x01, 0x03, 0x10),
    step_p(0xE1, 0, 0x03, 0x1D, 0x07, 0x06, 0x2E, 0x2C, 0x29, 0x2D, 0x2E, 0x2E, 0x37, 0x3F,
           0x00, 0x00, 0x02, 0x10),
    step(dcs::noron, 10),
};

constexpr controller_desc st7789_desc{controller::st7789, "st7789", 240, 320, false, false,
                                      62'500'000, st7789_init};
constexpr controller_desc ili9341_desc{controller::ili9341, "ili9341", 240, 320, true, false,
                                       10'000'000, ili9341_init};
constexpr controller_desc st7735_desc{controller::st7735, "st7735", 132, 162, true, true,
                                      15'000'000, st7735_init};

}  // namespace

const controller_desc& describe(controller id) {
  switch (id) {
    case controller::ili9341: return ili9341_desc;
    case controller::st7735: return st7735_desc;
    case controller::st7789: break;
  }
  return st7789_desc;
}

bool parse_controller(std::string_view name, controller& out) {
  for (controller c : {controller::st7789, controller::ili9341, controller::st7735})
    if (describe(c).name == name) {
      out = c;
      return true;
    }
  return false;
}

}  // namespace scanshade::hal
