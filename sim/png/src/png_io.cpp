// PNG through libpng's simplified API (png_image), which reports errors in
// its message buffer instead of longjmp.
#include "scanshade/sim/png_io.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace scanshade::sim {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": " + why);
}

struct file_closer {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

}  // namespace

void write_png_rgb8(const std::string& path, int width, int height, const std::uint8_t* rgb) {
  if (width <= 0 || height <= 0 || !rgb) fail(path, "no image to write (empty size or no pixels)");
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // A hidden sibling, ".NAME.XXXXXX" (built by append: GCC 12 -O3 warns
  // -Wrestrict on "literal" + std::string).
  std::string tmp_name(1, '.');
  tmp_name.append(target.filename().string()).append(".XXXXXX");
  std::string tmp = (dir / tmp_name).string();
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) fail(path, std::string("cannot create a temporary file in ") + dir.string() + ": " + std::strerror(errno));
  std::unique_ptr<std::FILE, file_closer> file(::fdopen(fd, "wb"));
  if (!file) {
    const int e = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, std::string("cannot open the temporary file: ") + std::strerror(e));
  }
  auto abandon = [&](const std::string& why) {
    file.reset();
    ::unlink(tmp.c_str());
    fail(path, why);
  };

  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  const auto stride = static_cast<png_int_32>(width) * 3;
  if (!png_image_write_to_stdio(&image, file.get(), 0, rgb, stride, nullptr)) {
    const std::string why = image.message;
    png_image_free(&image);
    abandon("cannot write PNG: " + why);
  }
  if (std::fflush(file.get()) != 0 || ::fsync(::fileno(file.get())) != 0) {
    abandon(std::string("cannot write: ") + std::strerror(errno));
  }
  // mkstemp makes the file 0600; give it the usual mode, less the umask.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(::fileno(file.get()), static_cast<mode_t>(0666 & ~mask));
  std::FILE* raw = file.release();
  if (std::fclose(raw) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    fail(path, std::string("cannot write: ") + std::strerror(e));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    fail(path, std::string("cannot rename the finished file into place: ") + std::strerror(e));
  }
}

std::vector<std::uint8_t> read_png_rgb8(const std::string& path, int& width, int& height) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    const std::string why = image.message;
    png_image_free(&image);
    fail(path, "cannot read PNG: " + why);
  }
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(image));
  const png_color black{0, 0, 0};
  if (!png_image_finish_read(&image, &black, pixels.data(), 0, nullptr)) {
    const std::string why = image.message;
    png_image_free(&image);
    fail(path, "cannot read PNG: " + why);
  }
  width = static_cast<int>(image.width);
  height = static_cast<int>(image.height);
  return pixels;
}

}  // namespace scanshade::sim
