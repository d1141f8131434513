// scanshade-bake: a quantised scene written as a C++ header of const data for
// flash, with the features it needs and the frame memory it takes, so that a
// board's build compiles only the code that scene uses (docs/mcu.md).
#pragma once

#include <string>

#include "scanshade/core/features.hpp"
#include "scanshade/sim/quantise.hpp"

namespace scanshade::sim {

struct bake_options {
  std::string name_space = "baked";  // the namespace the header's names live in
  std::string source;                // the scene file, named in the header's comment
};

// The header's text: the scene's arrays (constexpr, so they land in
// .rodata), `features` (quantised_scene::needed_features, as the host
// facade derives it) and the scene's limits (`limits(band_lines)`, which
// core::capacity turns into the frame memory's sizes).
std::string bake_header(const quantised_scene& q, const bake_options& options);

}  // namespace scanshade::sim
