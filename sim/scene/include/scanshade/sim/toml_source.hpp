// Where a TOML node sits in its file, for error messages: its line, and its
// text as written. Shared by the scene loader and the firmware's config.
#pragma once

#include <algorithm>
#include <fstream>
#include <optional>
#include <string>
#include <toml++/toml.h>

namespace scanshade::sim {

inline int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

// The node's text in its file, when it sits on one line of plain ASCII
// (toml++ counts columns in characters, from 1, the end exclusive).
inline std::optional<std::string> source_text(const toml::node& n) {
  const toml::source_region& s = n.source();
  if (!s.path || s.begin.line == 0 || s.begin.line != s.end.line || s.end.column <= s.begin.column) return std::nullopt;
  std::ifstream f(*s.path, std::ios::binary);
  std::string line;
  for (toml::source_index i = 0; i < s.begin.line; ++i)
    if (!std::getline(f, line)) return std::nullopt;
  if (s.end.column - 1 > line.size()) return std::nullopt;
  if (std::any_of(line.begin(), line.end(), [](char c) { return static_cast<unsigned char>(c) >= 0x80; })) return std::nullopt;
  return line.substr(s.begin.column - 1, s.end.column - s.begin.column);
}

}  // namespace scanshade::sim
