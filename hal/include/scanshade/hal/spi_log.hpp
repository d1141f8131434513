// `--spi-log FILE`: every transfer as sent, as records of
//   u8 D/C level (0 command, 1 data) | u32 little-endian length | bytes.
// Written to FILE.partial and renamed on close, so the file is complete or absent.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "scanshade/hal/link.hpp"

namespace scanshade::hal {

class spi_log {
 public:
  spi_log() = default;
  ~spi_log();
  spi_log(const spi_log&) = delete;
  spi_log& operator=(const spi_log&) = delete;

  status open(const std::string& path);
  void record(dc_level level, std::span<const std::uint8_t> bytes);
  status close();  // flushes and renames into place
  bool is_open() const { return file_ != nullptr; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  bool failed_ = false;
};

struct spi_record {
  dc_level level;
  std::vector<std::uint8_t> bytes;
};

// Parses a log (for tests and tools); false if truncated or malformed.
bool parse_spi_log(std::span<const std::uint8_t> file, std::vector<spi_record>& out);

}  // namespace scanshade::hal
