#include "scanshade/sim/panel_sim.hpp"

#include <algorithm>

#include <cerrno>
#include <string>
#include <utility>

#include "scanshade/sim/png_io.hpp"

namespace scanshade::sim {

namespace {
constexpr std::uint64_t ms = 1'000'000;  // ns
constexpr std::uint16_t swap_red_blue(std::uint16_t v) {
  return static_cast<std::uint16_t>(((v & 0x1F) << 11) | (v & 0x07E0) | (v >> 11));
}
std::string hex(unsigned v) {
  static const char* digits = "0123456789ABCDEF";
  return std::string("0x") + digits[(v >> 4) & 15] + digits[v & 15];
}
}  // namespace

panel_sim_config sim_config_for(const hal::panel_config& cfg, hal::bus_clocks clocks) {
  const hal::controller_desc& d = hal::describe(cfg.model);
  panel_sim_config s;
  s.ram_width = d.ram_width;
  s.ram_height = d.ram_height;
  s.mount_mx = d.mount_mx;
  s.mount_my = d.mount_my;
  // The configuration gives the margins as seen at rotation 0, where MADCTL
  // carries the mount mirrors: a mirrored axis counts from the far side.
  const int far_x = d.ram_width - cfg.width - cfg.offset_x;
  const int far_y = d.ram_height - cfg.height - cfg.offset_y;
  s.margin_left = d.mount_mx ? far_x : cfg.offset_x;
  s.margin_right = d.mount_mx ? cfg.offset_x : far_x;
  s.margin_top = d.mount_my ? far_y : cfg.offset_y;
  s.margin_bottom = d.mount_my ? cfg.offset_y : far_y;
  s.glass_bgr = cfg.order == hal::colour_order::bgr;
  s.glass_inverted = cfg.invert;
  s.clocks = clocks;
  return s;
}

panel_sim::panel_sim(const panel_sim_config& cfg)
    : cfg_(cfg), gram_(static_cast<std::size_t>(cfg.ram_width) * cfg.ram_height, 0) {
  power_on_reset();
}

void panel_sim::power_on_reset() {
  // Register defaults after reset (GRAM keeps random content; we keep ours).
  sleeping_ = true;
  display_on_ = false;
  invert_ = false;
  madctl_ = 0;
  colmod_ = 0x66;
  xs_ = 0;
  xe_ = cfg_.ram_width - 1;
  ys_ = 0;
  ye_ = cfg_.ram_height - 1;
  cmd_ = -1;
  nparams_ = 0;
  half_ = -1;
}

void panel_sim::clear_counters() {
  command_bytes_ = pixel_bytes_ = transfers_ = 0;
  spi_ns_ = 0;
}

void panel_sim::fault(std::string what) {
  ++fault_count_;
  constexpr std::size_t kept = 100;
  auto kind = std::find_if(fault_kinds_.begin(), fault_kinds_.end(), [&](const auto& k) { return k.first == what; });
  if (kind != fault_kinds_.end()) ++kind->second;
  else if (fault_kinds_.size() < kept) fault_kinds_.emplace_back(what, 1);
  if (violations_.size() < kept) violations_.push_back(std::move(what));
}

hal::status panel_sim::set_reset(bool asserted) {
  if (asserted && !in_reset_) {
    in_reset_ = true;
    reset_low_at_ = now_ns_;
  } else if (!asserted && in_reset_) {
    in_reset_ = false;
    if (now_ns_ - reset_low_at_ < 10'000) {
      fault("RESX pulse shorter than 10 us: the reset is ignored");
      return {};
    }
    power_on_reset();
    next_command_at_ = now_ns_ + 5 * ms;
    slpout_allowed_at_ = now_ns_ + 120 * ms;
  }
  return {};
}

hal::status panel_sim::set_backlight(bool on) {
  backlight_ = on;
  return {};
}

hal::status panel_sim::transfer(hal::dc_level level, std::span<const std::uint8_t> bytes,
                                hal::clock_class clock) {
  if (bytes.size() > cfg_.max_transfer)
    return hal::status::failure(hal::errc::io_error, EMSGSIZE,
                                "transfer of " + std::to_string(bytes.size()) +
                                    " bytes exceeds the link limit " +
                                    std::to_string(cfg_.max_transfer));
  const std::uint32_t hz =
      clock == hal::clock_class::command ? cfg_.clocks.command_hz : cfg_.clocks.pixel_hz;
  const std::uint64_t wire = bytes.size() * 8ull * 1'000'000'000ull / hz;
  spi_ns_ += wire;
  ++transfers_;
  (clock == hal::clock_class::command ? command_bytes_ : pixel_bytes_) += bytes.size();
  if (in_reset_) {
    now_ns_ += wire;
    return {};  // the controller ignores the bus while RESX is low
  }
  for (std::uint8_t b : bytes) {
    if (level == hal::dc_level::command) begin_command(b);
    else if (cmd_ == hal::dcs::ramwr) pixel_byte(b);
    else parameter(b);
    now_ns_ += 8ull * 1'000'000'000ull / hz;
  }
  return {};
}

void panel_sim::begin_command(std::uint8_t cmd) {
  if (now_ns_ < next_command_at_)
    fault("command " + hex(cmd) + " sent " + std::to_string((next_command_at_ - now_ns_) / 1000) +
          " us too early after reset/SWRESET/SLPOUT/SLPIN");
  if (half_ >= 0) fault("RAMWR ended in the middle of a pixel");
  cmd_ = cmd;
  nparams_ = 0;
  half_ = -1;
  switch (cmd) {
    case hal::dcs::swreset:
      power_on_reset();
      cmd_ = cmd;
      next_command_at_ = now_ns_ + 5 * ms;
      slpout_allowed_at_ = now_ns_ + 120 * ms;
      break;
    case hal::dcs::slpout:
      if (now_ns_ < slpout_allowed_at_) fault("SLPOUT less than 120 ms after reset");
      sleeping_ = false;
      next_command_at_ = now_ns_ + 5 * ms;
      slpin_allowed_at_ = now_ns_ + 120 * ms;
      break;
    case hal::dcs::slpin:
      if (now_ns_ < slpin_allowed_at_) fault("SLPIN less than 120 ms after SLPOUT");
      sleeping_ = true;
      next_command_at_ = now_ns_ + 5 * ms;
      break;
    case hal::dcs::invon: invert_ = true; break;
    case hal::dcs::invoff: invert_ = false; break;
    case hal::dcs::dispon: display_on_ = true; break;
    case hal::dcs::dispoff: display_on_ = false; break;
    case hal::dcs::ramwr:
      col_ = xs_;
      row_ = ys_;
      if ((colmod_ & 0x07) != 0x05 && !colmod_fault_reported_) {
        fault("RAMWR while COLMOD is " + hex(colmod_) + ", not 16 bit/pixel");
        colmod_fault_reported_ = true;
      }
      break;
    default: break;  // NORON and vendor commands: no state we model
  }
}

void panel_sim::parameter(std::uint8_t byte) {
  if (nparams_ < 4) params_[nparams_] = byte;
  ++nparams_;
  const bool mv = (madctl_ & hal::madctl::mv) != 0;
  // With MV the column address runs along the GRAM rows.
  const int col_limit = mv ? cfg_.ram_height : cfg_.ram_width;
  const int row_limit = mv ? cfg_.ram_width : cfg_.ram_height;
  switch (cmd_) {
    case hal::dcs::madctl:
      if (nparams_ == 1) madctl_ = byte;
      break;
    case hal::dcs::colmod:
      if (nparams_ == 1) colmod_ = byte;
      break;
    case hal::dcs::caset:
    case hal::dcs::raset:
      if (nparams_ == 4) {
        const int s = (params_[0] << 8) | params_[1], e = (params_[2] << 8) | params_[3];
        const int limit = cmd_ == hal::dcs::caset ? col_limit : row_limit;
        if (s > e || e >= limit)
          fault(std::string(cmd_ == hal::dcs::caset ? "CASET " : "RASET ") + std::to_string(s) +
                ".." + std::to_string(e) + " outside 0.." + std::to_string(limit - 1));
        (cmd_ == hal::dcs::caset ? xs_ : ys_) = s;
        (cmd_ == hal::dcs::caset ? xe_ : ye_) = e;
      }
      break;
    default: break;
  }
}

std::size_t panel_sim::gram_index_of(int col, int row, bool& ok) const {
  const bool mv = (madctl_ & hal::madctl::mv) != 0;
  int px = mv ? row : col, py = mv ? col : row;
  if (madctl_ & hal::madctl::mx) px = cfg_.ram_width - 1 - px;
  if (madctl_ & hal::madctl::my) py = cfg_.ram_height - 1 - py;
  ok = px >= 0 && py >= 0 && px < cfg_.ram_width && py < cfg_.ram_height;
  return ok ? static_cast<std::size_t>(py) * cfg_.ram_width + px : 0;
}

void panel_sim::pixel_byte(std::uint8_t byte) {
  if (half_ < 0) {
    half_ = byte;
    return;
  }
  const auto v = static_cast<std::uint16_t>((half_ << 8) | byte);  // big-endian on the wire
  half_ = -1;
  bool ok = false;
  const std::size_t i = gram_index_of(col_, row_, ok);
  if (ok) gram_[i] = v;
  else fault("RAMWR outside the GRAM");
  // Auto-increment within the window, wrapping to its start.
  if (++col_ > xe_) {
    col_ = xs_;
    if (++row_ > ye_) row_ = ys_;
  }
}

std::vector<std::uint16_t> panel_sim::glass_rgb565() const {
  const int w = glass_width(), h = glass_height();
  std::vector<std::uint16_t> out(static_cast<std::size_t>(w) * h, 0);
  if (!display_on_ || sleeping_ || !backlight_) return out;
  const bool swap = ((madctl_ & hal::madctl::bgr) != 0) != cfg_.glass_bgr;
  const bool inv = invert_ != cfg_.glass_inverted;
  for (int gy = 0; gy < h; ++gy)
    for (int gx = 0; gx < w; ++gx) {
      const int px = cfg_.mount_mx ? cfg_.ram_width - 1 - cfg_.margin_right - gx
                                   : cfg_.margin_left + gx;
      const int py = cfg_.mount_my ? cfg_.ram_height - 1 - cfg_.margin_bottom - gy
                                   : cfg_.margin_top + gy;
      std::uint16_t v = gram(px, py);
      if (swap) v = swap_red_blue(v);
      if (inv) v = static_cast<std::uint16_t>(~v);
      out[static_cast<std::size_t>(gy) * w + gx] = v;
    }
  return out;
}

std::vector<std::uint16_t> panel_sim::view_rgb565(int rotation, int& width, int& height) const {
  const int gw = glass_width(), gh = glass_height();
  const std::vector<std::uint16_t> g = glass_rgb565();
  const bool swapped = rotation == 90 || rotation == 270;
  width = swapped ? gh : gw;
  height = swapped ? gw : gh;
  std::vector<std::uint16_t> out(g.size());
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c) {
      int gx = c, gy = r;  // where host pixel (c, r) lands on the glass
      switch (rotation) {
        case 90: gx = gw - 1 - r; gy = c; break;
        case 180: gx = gw - 1 - c; gy = gh - 1 - r; break;
        case 270: gx = r; gy = gh - 1 - c; break;
        default: break;
      }
      out[static_cast<std::size_t>(r) * width + c] = g[static_cast<std::size_t>(gy) * gw + gx];
    }
  return out;
}

void panel_sim::write_png(const std::string& path, int rotation) const {
  int w = 0, h = 0;
  const std::vector<std::uint16_t> v = view_rgb565(rotation, w, h);
  std::vector<std::uint8_t> rgb(v.size() * 3);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const unsigned r = v[i] >> 11, g = (v[i] >> 5) & 0x3F, b = v[i] & 0x1F;
    rgb[3 * i] = static_cast<std::uint8_t>((r << 3) | (r >> 2));
    rgb[3 * i + 1] = static_cast<std::uint8_t>((g << 2) | (g >> 4));
    rgb[3 * i + 2] = static_cast<std::uint8_t>((b << 3) | (b >> 2));
  }
  write_png_rgb8(path, w, h, rgb.data());
}

}  // namespace scanshade::sim
