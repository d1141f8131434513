#include "fw_config.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <toml++/toml.h>

#include "scanshade/sim/toml_source.hpp"

namespace scanshade::fw {

namespace {

using sim::line_of;
using sim::source_text;

// " = VALUE" for a message, or "" when the text cannot be had.
std::string shown(const toml::node& n) {
  const std::optional<std::string> t = source_text(n);
  return t ? " = " + *t : std::string();
}

// Reads one table; every message starts with the table's name ("[panel] ").
struct reader {
  const std::string& file;
  std::string where;  // "[panel] ", or "" at the top

  reader in(const char* table) const { return reader{file, "[" + std::string(table) + "] "}; }

  [[noreturn]] void fail(const toml::node& n, const std::string& what) const {
    throw config_error(file, line_of(n), where + what);
  }
  // `dotted` names the table in the key ("panel."), as the docs write them.
  void only_keys(const toml::table& t, const std::string& dotted,
                 std::initializer_list<const char*> keys) const {
    std::set<std::string> known(keys.begin(), keys.end());
    for (const auto& [k, v] : t)
      if (!known.count(std::string(k.str()))) {
        std::string list;
        for (const char* key : keys) list += std::string(list.empty() ? "" : ", ") + key;
        throw config_error(file, line_of(v), "unknown key " + dotted + std::string(k.str()) + " (known: " + list + ")");
      }
  }
  // A range for messages; lo = -1 is "not wired" for a GPIO line.
  static std::string range_text(std::int64_t lo, std::int64_t hi, bool minus_one_unwired) {
    if (minus_one_unwired && lo == -1) return "-1 (not wired) or 0.." + std::to_string(hi);
    return std::to_string(lo) + ".." + std::to_string(hi);
  }
  template <typename T>
  bool get(const toml::table& t, const char* key, T& out, std::int64_t lo, std::int64_t hi,
           const char* why = nullptr) const {
    const toml::node* n = t.get(key);
    if (!n) return false;
    // Only an integer node is read as one: value<std::int64_t>() converts a
    // float without a range check (width = 1e300 would be undefined).
    const toml::value<std::int64_t>* i = n->as_integer();
    if (!i) fail(*n, std::string(key) + shown(*n) + " must be an integer");
    const std::int64_t v = i->get();
    if (v < lo || v > hi)
      fail(*n, std::string(key) + " = " + std::to_string(v) + " is out of range " +
                   range_text(lo, hi, where == "[gpio] ") + (why ? std::string(" (") + why + ")" : ""));
    out = static_cast<T>(v);
    return true;
  }
  bool get(const toml::table& t, const char* key, bool& out) const {
    const toml::node* n = t.get(key);
    if (!n) return false;
    if (!n->is_boolean()) fail(*n, std::string(key) + shown(*n) + " must be true or false");
    out = *n->value<bool>();
    return true;
  }
  bool get(const toml::table& t, const char* key, std::string& out) const {
    const toml::node* n = t.get(key);
    if (!n) return false;
    if (!n->is_string()) fail(*n, std::string(key) + shown(*n) + " must be a string");
    out = *n->value<std::string>();
    return true;
  }
  const toml::table* table(const toml::table& root, const char* key) const {
    const toml::node* n = root.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(*n, std::string(key) + shown(*n) + " must be a table ([" + key + "])");
    return n->as_table();
  }
};

}  // namespace

fw_config default_config() {
  fw_config c;
  c.panel.model = hal::controller::st7789;
  c.panel.width = 240;
  c.panel.height = 240;
  c.spi.pixel_hz = 32'000'000;
  c.spi.command_hz = 10'000'000;
  return c;
}

fw_config load_config(const std::string& path) {
  fw_config c = default_config();
  c.path = path;
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const std::string what(e.description());
    if (!std::filesystem::exists(path)) throw config_error(path, 0, "cannot read the file");
    throw config_error(path, static_cast<int>(e.source().begin.line), what);
  }
  const reader top{path, ""};
  top.only_keys(root, "", {"display", "panel", "spi", "gpio", "render"});
  if (const toml::node* n = root.get("display")) {
    std::string d;
    top.get(root, "display", d);
    if (d == "sim") c.simulate = true;
    else if (d == "hardware") c.simulate = false;
    else top.fail(*n, "display = \"" + d + "\" must be \"hardware\" or \"sim\"");
  }
  if (const toml::table* t = top.table(root, "panel")) {
    const reader r = top.in("panel");
    r.only_keys(*t, "panel.", {"controller", "width", "height", "rotation", "offset",
                               "colour_order", "invert"});
    std::string s;
    if (r.get(*t, "controller", s) && !hal::parse_controller(s, c.panel.model))
      r.fail(*t->get("controller"), "controller" + shown(*t->get("controller")) + " must be st7789, ili9341 or st7735");
    r.get(*t, "width", c.panel.width, 1, 320);
    r.get(*t, "height", c.panel.height, 1, 320);
    if (r.get(*t, "rotation", c.panel.rotation, 0, 270) && c.panel.rotation % 90 != 0)
      r.fail(*t->get("rotation"), "rotation" + shown(*t->get("rotation")) + " must be 0, 90, 180 or 270");
    if (const toml::node* n = t->get("offset")) {
      const toml::array* a = n->as_array();
      if (!a || a->size() != 2 || !(*a)[0].is_integer() || !(*a)[1].is_integer())
        r.fail(*n, "offset" + shown(*n) + " must be [x, y]: the GRAM columns and rows left of and above the glass at rotation 0");
      const std::int64_t x = (*a)[0].as_integer()->get(), y = (*a)[1].as_integer()->get();
      if (x < 0 || y < 0 || x > 200 || y > 200)
        r.fail(*n, "offset" + shown(*n) + " is out of range: each of x, y 0..200");
      c.panel.offset_x = static_cast<int>(x);
      c.panel.offset_y = static_cast<int>(y);
    }
    if (r.get(*t, "colour_order", s)) {
      if (s == "rgb") c.panel.order = hal::colour_order::rgb;
      else if (s == "bgr") c.panel.order = hal::colour_order::bgr;
      else r.fail(*t->get("colour_order"), "colour_order" + shown(*t->get("colour_order")) + " must be \"rgb\" or \"bgr\"");
    }
    r.get(*t, "invert", c.panel.invert);
    // Default clock: the datasheet write clock of the controller.
    c.spi.pixel_hz = hal::describe(c.panel.model).max_write_hz;
  }
  if (const toml::table* t = top.table(root, "spi")) {
    const reader r = top.in("spi");
    r.only_keys(*t, "spi.", {"device", "speed_hz", "command_speed_hz", "mode"});
    r.get(*t, "device", c.spi.device);
    r.get(*t, "speed_hz", c.spi.pixel_hz, 100'000, 125'000'000);
    r.get(*t, "command_speed_hz", c.spi.command_hz, 0, 125'000'000);
    r.get(*t, "mode", c.spi.mode, 0, 3);
  }
  if (const toml::table* t = top.table(root, "gpio")) {
    const reader r = top.in("gpio");
    r.only_keys(*t, "gpio.", {"chip", "dc", "reset", "backlight", "cs", "backlight_active_low"});
    r.get(*t, "chip", c.pins.chip);
    r.get(*t, "dc", c.pins.dc, 0, 1023, "the D/C line must be wired: 4-wire SPI panels need it");
    r.get(*t, "reset", c.pins.reset, -1, 1023);
    r.get(*t, "backlight", c.pins.backlight, -1, 1023);
    r.get(*t, "cs", c.pins.cs, -1, 1023);
    r.get(*t, "backlight_active_low", c.pins.backlight_active_low);
  }
  if (const toml::table* t = top.table(root, "render")) {
    const reader r = top.in("render");
    r.only_keys(*t, "render.", {"scene", "band_lines", "dirty", "overlap", "frames"});
    if (r.get(*t, "scene", c.scene) && c.scene != "pattern") {
      c.scene_line = line_of(*t->get("scene"));
      c.scene_written = c.scene;
      if (std::filesystem::path(c.scene).is_relative()) {
        // Relative to the config file, so a unit file can point at it from anywhere.
        const auto beside = std::filesystem::path(path).parent_path() / c.scene;
        if (std::filesystem::exists(beside)) c.scene = beside.string();
      }
    }
    r.get(*t, "band_lines", c.band_lines, 1, 320);
    std::string s;
    if (r.get(*t, "dirty", s) && !hal::parse_dirty_mode(s, c.dirty))
      r.fail(*t->get("dirty"), "dirty" + shown(*t->get("dirty")) + " must be \"off\", \"rows\" or \"spans\"");
    if (r.get(*t, "overlap", s)) {
      if (s == "auto") c.overlap = overlap_mode::automatic;
      else if (s == "on") c.overlap = overlap_mode::on;
      else if (s == "off") c.overlap = overlap_mode::off;
      else r.fail(*t->get("overlap"), "overlap" + shown(*t->get("overlap")) + " must be \"auto\", \"on\" or \"off\"");
    }
    r.get(*t, "frames", c.frames, 0, std::int64_t{1} << 40);
  }
  // Panel facts checked once the whole file is read; the line is the [panel] table's.
  if (const hal::status s = hal::validate(c.panel); !s) {
    const toml::node* p = root.get("panel");
    throw config_error(path, p ? line_of(*p) : 0, s.message());
  }
  return c;
}

void validate_config(const fw_config& cfg) {
  const std::string file = cfg.path.empty() ? std::string("command line") : cfg.path;
  if (const hal::status s = hal::validate(cfg.panel); !s) throw config_error(file, 0, s.message());
  if (cfg.band_lines < 1) throw config_error(file, 0, "band_lines must be at least 1");
  if (cfg.spi.pixel_hz < 100'000) throw config_error(file, 0, "spi speed below 100 kHz");
  // A scene the file names and that is not there: the file's line, not only the scene's name.
  std::error_code ec;
  if (cfg.scene_line > 0 && cfg.scene != "pattern" && !std::filesystem::is_regular_file(cfg.scene, ec)) {
    std::string looked = cfg.scene;
    if (std::filesystem::path(cfg.scene_written).is_relative())
      looked = (std::filesystem::path(cfg.path).parent_path() / cfg.scene_written).string() + " and " + cfg.scene;
    throw config_error(file, cfg.scene_line,
                       "[render] scene = \"" + cfg.scene_written + "\": no such file (looked for " + looked + ")");
  }
}

}  // namespace scanshade::fw
