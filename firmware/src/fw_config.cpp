#include "fw_config.hpp"

#include <filesystem>
#include <set>
#include <toml++/toml.h>

namespace scanshade::fw {

namespace {

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

struct reader {
  const std::string& file;

  [[noreturn]] void fail(const toml::node& n, const std::string& what) const {
    throw config_error(file, line_of(n), what);
  }
  void only_keys(const toml::table& t, const std::string& where,
                 std::initializer_list<const char*> keys) const {
    std::set<std::string> known(keys.begin(), keys.end());
    for (const auto& [k, v] : t)
      if (!known.count(std::string(k.str()))) {
        std::string list;
        for (const char* key : keys) list += std::string(list.empty() ? "" : ", ") + key;
        fail(v, "unknown key " + where + std::string(k.str()) + " (known: " + list + ")");
      }
  }
  template <typename T>
  bool get(const toml::table& t, const char* key, T& out, std::int64_t lo, std::int64_t hi) const {
    const toml::node* n = t.get(key);
    if (!n) return false;
    // Only an integer node is read as one: value<std::int64_t>() converts a
    // float without a range check (width = 1e300 would be undefined).
    const toml::value<std::int64_t>* i = n->as_integer();
    if (!i) fail(*n, std::string(key) + " must be an integer");
    const std::int64_t v = i->get();
    if (v < lo || v > hi)
      fail(*n, std::string(key) + " = " + std::to_string(v) + " is out of range " +
                   std::to_string(lo) + ".." + std::to_string(hi));
    out = static_cast<T>(v);
    return true;
  }
  bool get(const toml::table& t, const char* key, bool& out) const {
    const toml::node* n = t.get(key);
    if (!n) return false;
    if (!n->is_boolean()) fail(*n, std::string(key) + " must be true or false");
    out = *n->value<bool>();
    return true;
  }
  bool get(const toml::table& t, const char* key, std::string& out) const {
    const toml::node* n = t.get(key);
    if (!n) return false;
    if (!n->is_string()) fail(*n, std::string(key) + " must be a string");
    out = *n->value<std::string>();
    return true;
  }
  const toml::table* table(const toml::table& root, const char* key) const {
    const toml::node* n = root.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(*n, std::string(key) + " must be a table ([" + key + "])");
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
  const reader r{path};
  r.only_keys(root, "", {"display", "panel", "spi", "gpio", "render"});
  if (const toml::node* n = root.get("display")) {
    std::string d;
    r.get(root, "display", d);
    if (d == "sim") c.simulate = true;
    else if (d == "hardware") c.simulate = false;
    else r.fail(*n, "display must be \"hardware\" or \"sim\"");
  }
  if (const toml::table* t = r.table(root, "panel")) {
    r.only_keys(*t, "panel.", {"controller", "width", "height", "rotation", "offset",
                               "colour_order", "invert"});
    std::string s;
    if (r.get(*t, "controller", s) && !hal::parse_controller(s, c.panel.model))
      r.fail(*t->get("controller"), "controller must be st7789, ili9341 or st7735");
    r.get(*t, "width", c.panel.width, 1, 320);
    r.get(*t, "height", c.panel.height, 1, 320);
    if (r.get(*t, "rotation", c.panel.rotation, 0, 270) && c.panel.rotation % 90 != 0)
      r.fail(*t->get("rotation"), "rotation must be 0, 90, 180 or 270");
    if (const toml::node* n = t->get("offset")) {
      const toml::array* a = n->as_array();
      if (!a || a->size() != 2 || !(*a)[0].is_integer() || !(*a)[1].is_integer())
        r.fail(*n, "offset must be [x, y]: the GRAM columns and rows left of and above the glass at rotation 0");
      const std::int64_t x = (*a)[0].as_integer()->get(), y = (*a)[1].as_integer()->get();
      if (x < 0 || y < 0 || x > 200 || y > 200) r.fail(*n, "offset out of range 0..200");
      c.panel.offset_x = static_cast<int>(x);
      c.panel.offset_y = static_cast<int>(y);
    }
    if (r.get(*t, "colour_order", s)) {
      if (s == "rgb") c.panel.order = hal::colour_order::rgb;
      else if (s == "bgr") c.panel.order = hal::colour_order::bgr;
      else r.fail(*t->get("colour_order"), "colour_order must be \"rgb\" or \"bgr\"");
    }
    r.get(*t, "invert", c.panel.invert);
    // Default clock: the datasheet write clock of the controller.
    c.spi.pixel_hz = hal::describe(c.panel.model).max_write_hz;
  }
  if (const toml::table* t = r.table(root, "spi")) {
    r.only_keys(*t, "spi.", {"device", "speed_hz", "command_speed_hz", "mode"});
    r.get(*t, "device", c.spi.device);
    r.get(*t, "speed_hz", c.spi.pixel_hz, 100'000, 125'000'000);
    r.get(*t, "command_speed_hz", c.spi.command_hz, 0, 125'000'000);
    r.get(*t, "mode", c.spi.mode, 0, 3);
  }
  if (const toml::table* t = r.table(root, "gpio")) {
    r.only_keys(*t, "gpio.", {"chip", "dc", "reset", "backlight", "cs", "backlight_active_low"});
    r.get(*t, "chip", c.pins.chip);
    r.get(*t, "dc", c.pins.dc, 0, 1023);
    r.get(*t, "reset", c.pins.reset, -1, 1023);
    r.get(*t, "backlight", c.pins.backlight, -1, 1023);
    r.get(*t, "cs", c.pins.cs, -1, 1023);
    r.get(*t, "backlight_active_low", c.pins.backlight_active_low);
  }
  if (const toml::table* t = r.table(root, "render")) {
    r.only_keys(*t, "render.", {"scene", "band_lines", "dirty", "overlap", "frames"});
    if (r.get(*t, "scene", c.scene) && c.scene != "pattern" &&
        std::filesystem::path(c.scene).is_relative()) {
      // Relative to the config file, so a unit file can point at it from anywhere.
      const auto beside = std::filesystem::path(path).parent_path() / c.scene;
      if (std::filesystem::exists(beside)) c.scene = beside.string();
    }
    r.get(*t, "band_lines", c.band_lines, 1, 320);
    std::string s;
    if (r.get(*t, "dirty", s) && !hal::parse_dirty_mode(s, c.dirty))
      r.fail(*t->get("dirty"), "dirty must be \"off\", \"rows\" or \"spans\"");
    if (r.get(*t, "overlap", s)) {
      if (s == "auto") c.overlap = overlap_mode::automatic;
      else if (s == "on") c.overlap = overlap_mode::on;
      else if (s == "off") c.overlap = overlap_mode::off;
      else r.fail(*t->get("overlap"), "overlap must be \"auto\", \"on\" or \"off\"");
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
}

}  // namespace scanshade::fw
