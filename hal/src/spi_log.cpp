#include "scanshade/hal/spi_log.hpp"

#include <cerrno>
#include <cstring>

namespace scanshade::hal {

spi_log::~spi_log() {
  if (file_) {  // never closed: drop the partial file
    std::fclose(file_);
    std::remove((path_ + ".partial").c_str());
  }
}

status spi_log::open(const std::string& path) {
  path_ = path;
  file_ = std::fopen((path + ".partial").c_str(), "wb");
  if (!file_) {
    const int err = errno;
    return status::failure(errc::io_error, err,
                           "cannot write " + path + ": " + std::strerror(err));
  }
  failed_ = false;
  return {};
}

void spi_log::record(dc_level level, std::span<const std::uint8_t> bytes) {
  if (!file_) return;
  const auto n = static_cast<std::uint32_t>(bytes.size());
  const std::uint8_t head[5] = {static_cast<std::uint8_t>(level), static_cast<std::uint8_t>(n),
                                static_cast<std::uint8_t>(n >> 8),
                                static_cast<std::uint8_t>(n >> 16),
                                static_cast<std::uint8_t>(n >> 24)};
  if (std::fwrite(head, 1, 5, file_) != 5 ||
      (n && std::fwrite(bytes.data(), 1, n, file_) != n))
    failed_ = true;
}

status spi_log::close() {
  if (!file_) return {};
  const bool ok = std::fclose(file_) == 0 && !failed_;
  file_ = nullptr;
  const std::string tmp = path_ + ".partial";
  if (!ok || std::rename(tmp.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    return status::failure(errc::io_error, err, "cannot write " + path_ + ": " + std::strerror(err));
  }
  return {};
}

bool parse_spi_log(std::span<const std::uint8_t> file, std::vector<spi_record>& out) {
  std::size_t i = 0;
  while (i < file.size()) {
    if (file.size() - i < 5 || file[i] > 1) return false;
    const std::uint32_t n = file[i + 1] | (file[i + 2] << 8) | (file[i + 3] << 16) |
                            (static_cast<std::uint32_t>(file[i + 4]) << 24);
    i += 5;
    if (file.size() - i < n) return false;
    out.push_back({static_cast<dc_level>(file[i - 5]),
                   std::vector<std::uint8_t>(file.begin() + static_cast<std::ptrdiff_t>(i),
                                             file.begin() + static_cast<std::ptrdiff_t>(i + n))});
    i += n;
  }
  return true;
}

}  // namespace scanshade::hal
