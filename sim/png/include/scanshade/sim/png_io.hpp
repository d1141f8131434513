// 8-bit RGB PNG files through libpng. Writing is atomic: the image goes to a
// temporary file in the target's directory and is renamed into place, so a
// reader sees either the complete file or none.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace scanshade::sim {

// `rgb` holds height rows of width * 3 bytes (R, G, B), tightly packed.
// Throws std::runtime_error naming the path and the reason.
void write_png_rgb8(const std::string& path, int width, int height, const std::uint8_t* rgb);

// Reads any PNG as 8-bit RGB (palette, grey and 16-bit are converted, alpha
// is dropped). Throws std::runtime_error naming the path and the reason.
std::vector<std::uint8_t> read_png_rgb8(const std::string& path, int& width, int& height);

}  // namespace scanshade::sim
