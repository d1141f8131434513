// PNG writer and reader: round trip, and nothing left behind on failure.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "scanshade/sim/png_io.hpp"

namespace fs = std::filesystem;
using namespace scanshade::sim;

namespace {
fs::path make_temp_dir() {
  std::string tmpl = (fs::temp_directory_path() / "scanshade-png-XXXXXX").string();
  return ::mkdtemp(tmpl.data());
}
}  // namespace

TEST(Png, RoundTrip) {
  const fs::path dir = make_temp_dir();
  const int w = 7, h = 5;  // odd sizes: rows are tightly packed, no padding
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w * h * 3));
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 37 + 11);
  const std::string path = (dir / "a.png").string();
  write_png_rgb8(path, w, h, rgb.data());
  int rw = 0, rh = 0;
  EXPECT_EQ(read_png_rgb8(path, rw, rh), rgb);
  EXPECT_EQ(rw, w);
  EXPECT_EQ(rh, h);
  // Overwriting replaces the file; only it is in the directory.
  rgb[0] = 1;
  write_png_rgb8(path, w, h, rgb.data());
  EXPECT_EQ(read_png_rgb8(path, rw, rh)[0], 1);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  fs::remove_all(dir);
}

TEST(Png, UncreatableFileLeavesNothing) {
  // The parent "directory" is a regular file, so no file can be created in it
  // (ENOTDIR): this fails for root as well, unlike a read-only directory.
  const fs::path dir = make_temp_dir();
  const fs::path not_a_dir = dir / "plain-file";
  { std::ofstream(not_a_dir) << "x"; }
  const std::uint8_t px[3] = {1, 2, 3};
  const std::string path = (not_a_dir / "out.png").string();
  try {
    write_png_rgb8(path, 1, 1, px);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u) << "only the plain file may be there";
  fs::remove_all(dir);
}

TEST(Png, FailedRenameLeavesNothing) {
  // The target is a directory: the image is written to the temporary file,
  // the rename fails, and the temporary file must be gone (works as root too).
  const fs::path dir = make_temp_dir();
  fs::create_directory(dir / "taken.png");
  fs::create_directory(dir / "taken.png" / "inside");
  const std::uint8_t px[3] = {1, 2, 3};
  try {
    write_png_rgb8((dir / "taken.png").string(), 1, 1, px);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("taken.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rename"), std::string::npos) << e.what();
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  fs::remove_all(dir);
}

TEST(Png, MissingDirectoryAndBadInput) {
  const std::uint8_t px[3] = {1, 2, 3};
  EXPECT_THROW(write_png_rgb8("/nonexistent-dir/x.png", 1, 1, px), std::runtime_error);
  EXPECT_THROW(write_png_rgb8("/tmp/x.png", 0, 1, px), std::runtime_error);
  int w = 0, h = 0;
  try {
    read_png_rgb8("/nonexistent-dir/x.png", w, h);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.png"), std::string::npos);
  }
  const fs::path dir = make_temp_dir();
  const std::string junk = (dir / "junk.png").string();
  std::ofstream(junk) << "not a png";
  EXPECT_THROW(read_png_rgb8(junk, w, h), std::runtime_error);
  fs::remove_all(dir);
}
