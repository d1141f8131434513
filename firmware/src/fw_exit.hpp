// How scanshade-fw ends: bad input exits 2, device trouble 3, each with one
// line saying what is wrong (and, for a device, what to do).
#pragma once

#include <string>

namespace scanshade::fw {

inline constexpr int exit_bad_input = 2;
inline constexpr int exit_device = 3;

struct exit_with {
  int code;
  std::string message;
};

}  // namespace scanshade::fw
