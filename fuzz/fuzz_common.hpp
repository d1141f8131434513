// Shared by the fuzz targets: the loaders take paths, so each input is
// written to a file in a per-process scratch directory (under $TMPDIR, or
// /tmp), removed when the process exits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

namespace scanshade::fuzz {

class scratch_dir {
 public:
  scratch_dir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/scanshade-fuzz-XXXXXX";
    if (!::mkdtemp(tmpl.data())) {
      std::perror("scanshade fuzz: mkdtemp");
      std::abort();
    }
    dir_ = tmpl;
  }
  ~scratch_dir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  const std::filesystem::path& path() const { return dir_; }

  // Writes `size` bytes to NAME in the directory; returns its path.
  std::string write(const std::string& name, const std::uint8_t* data, std::size_t size) const {
    const std::string p = (dir_ / name).string();
    std::FILE* f = std::fopen(p.c_str(), "wb");
    if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
      std::perror("scanshade fuzz: write");
      std::abort();
    }
    return p;
  }
  std::string write(const std::string& name, const std::string& text) const {
    return write(name, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  }

 private:
  std::filesystem::path dir_;
};

}  // namespace scanshade::fuzz
