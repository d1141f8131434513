#include <string>

#include "scanshade/hal/panel.hpp"

namespace scanshade::hal {

status validate(const panel_config& cfg) {
  const controller_desc& d = describe(cfg.model);
  auto bad = [](std::string m) { return status::failure(errc::invalid_argument, 0, std::move(m)); };
  const std::string name(d.name);
  if (cfg.rotation != 0 && cfg.rotation != 90 && cfg.rotation != 180 && cfg.rotation != 270)
    return bad("rotation " + std::to_string(cfg.rotation) + " is not 0, 90, 180 or 270");
  if (cfg.width < 1 || cfg.height < 1) return bad("width and height must be at least 1");
  if (cfg.width > d.ram_width || cfg.height > d.ram_height) {
    std::string m = "a " + std::to_string(cfg.width) + "x" + std::to_string(cfg.height) +
                    " glass does not fit the " + name + " GRAM (" + std::to_string(d.ram_width) +
                    "x" + std::to_string(d.ram_height) + ")";
    if (cfg.height <= d.ram_width && cfg.width <= d.ram_height)
      m += ": give the native size width = " + std::to_string(cfg.height) + ", height = " +
           std::to_string(cfg.width) + " and rotation = 90 for landscape";
    return bad(m);
  }
  if (cfg.offset_x < 0 || cfg.offset_y < 0 || cfg.offset_x + cfg.width > d.ram_width ||
      cfg.offset_y + cfg.height > d.ram_height)
    return bad("offset (" + std::to_string(cfg.offset_x) + ", " + std::to_string(cfg.offset_y) +
               ") puts the glass outside the " + name + " GRAM");
  return {};
}

panel_geometry compute_geometry(const panel_config& cfg) {
  const controller_desc& d = describe(cfg.model);
  // The margins in physical GRAM order: at rotation 0 MADCTL holds the mount
  // mirrors, so a mirrored axis sees its far margin first.
  const int rest_x = d.ram_width - cfg.width - cfg.offset_x;
  const int rest_y = d.ram_height - cfg.height - cfg.offset_y;
  gram_margins m{};
  m.left = d.mount_mx ? rest_x : cfg.offset_x;
  m.right = d.mount_mx ? cfg.offset_x : rest_x;
  m.top = d.mount_my ? rest_y : cfg.offset_y;
  m.bottom = d.mount_my ? cfg.offset_y : rest_y;

  // Clockwise rotation on a glass mounted with (mx, my):
  //   0: mx my | 90: MV !mx my | 180: !mx !my | 270: MV mx !my
  bool mv = false, mx = d.mount_mx, my = d.mount_my;
  switch (cfg.rotation) {
    case 90: mv = true; mx = !mx; break;
    case 180: mx = !mx; my = !my; break;
    case 270: mv = true; my = !my; break;
    default: break;
  }
  panel_geometry g{};
  g.margins = m;
  g.madctl = static_cast<std::uint8_t>((my ? madctl::my : 0) | (mx ? madctl::mx : 0) |
                                       (mv ? madctl::mv : 0) |
                                       (cfg.order == colour_order::bgr ? madctl::bgr : 0));
  // Host columns run along physical x (or y with MV); a mirrored axis starts
  // counting from the far edge, so its offset is the far margin.
  if (!mv) {
    g.width = cfg.width;
    g.height = cfg.height;
    g.column_offset = mx ? m.right : m.left;
    g.row_offset = my ? m.bottom : m.top;
  } else {
    g.width = cfg.height;
    g.height = cfg.width;
    g.column_offset = my ? m.bottom : m.top;
    g.row_offset = mx ? m.right : m.left;
  }
  return g;
}

panel_device::panel_device(dbi_bus& bus, const panel_config& cfg)
    : bus_(bus), cfg_(cfg), geom_(compute_geometry(cfg)), desc_(describe(cfg.model)) {}

status panel_device::init() {
  dbi_link& link = bus_.link();
  if (link.has_reset_line()) {
    // RESX low >= 10 us, then 120 ms before commands (5 ms from sleep-in, but
    // the panel may have been running).
    if (status s = link.set_reset(true); !s) return s;
    link.delay_us(20);
    if (status s = link.set_reset(false); !s) return s;
    link.delay_us(120'000);
  }
  for (const init_step& st : desc_.init) {
    if (status s = bus_.command(st.cmd, std::span(st.params).first(st.length)); !s) return s;
    if (st.delay_ms) link.delay_us(std::uint32_t{st.delay_ms} * 1000u);
  }
  const std::uint8_t mad[1] = {geom_.madctl};
  if (status s = bus_.command(dcs::madctl, mad); !s) return s;
  if (status s = bus_.command(cfg_.invert ? dcs::invon : dcs::invoff); !s) return s;
  if (status s = bus_.command(dcs::dispon); !s) return s;
  link.delay_us(20'000);  // drivers wait 20-120 ms before the first frame shows
  return {};
}

status panel_device::set_window(const rect& r) {
  const int x0 = geom_.column_offset + r.x, y0 = geom_.row_offset + r.y;
  const auto c = window_params(x0, x0 + r.w - 1);
  const auto ra = window_params(y0, y0 + r.h - 1);
  if (status s = bus_.command(dcs::caset, c); !s) return s;
  if (status s = bus_.command(dcs::raset, ra); !s) return s;
  return bus_.command(dcs::ramwr);
}

status panel_device::flush(const rect& r, const pixel_view& pixels) {
  if (r.w <= 0 || r.h <= 0) return {};
  if (r.x < 0 || r.y < 0 || r.x + r.w > geom_.width || r.y + r.h > geom_.height ||
      pixels.width != r.w || pixels.height != r.h)
    return status::failure(errc::invalid_argument, 0, "flush rectangle outside the panel");
  if (status s = set_window(r); !s) return s;
  return bus_.write_pixels(pixels);
}

status panel_device::sleep() {
  if (status s = bus_.command(dcs::dispoff); !s) return s;
  if (status s = bus_.command(dcs::slpin); !s) return s;
  bus_.link().delay_us(5'000);  // 5 ms after SLPIN before the next command
  return {};
}

}  // namespace scanshade::hal
