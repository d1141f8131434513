// libFuzzer target: scene files through load_scene (toml++, every table
// reader, the primitives, OBJ meshes and the mesh builder). The input is the
// scene file; it sits in a scratch directory next to copies of the test
// meshes (meshes/*.obj, also cube.obj at the top), so `mesh = "..."` can name
// real files. input_error is the only expected failure; anything else
// (another exception, a crash, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <filesystem>
#include <string_view>

#include <toml++/toml.h>

#include "fuzz_common.hpp"
#include "scanshade/sim/scene_desc.hpp"

using namespace scanshade;

namespace {

const fuzz::scratch_dir& scene_dir() {
  static const fuzz::scratch_dir dir = [] {
    fuzz::scratch_dir d;
    namespace fs = std::filesystem;
    fs::create_directories(d.path() / "meshes");
    for (const auto& e : fs::directory_iterator(SCANSHADE_FUZZ_MESH_DIR)) {
      if (e.path().extension() == ".obj") fs::copy_file(e.path(), d.path() / "meshes" / e.path().filename());
    }
    fs::copy_file(d.path() / "meshes" / "cube.obj", d.path() / "cube.obj");
    return d;
  }();
  return dir;
}

// Primitives may have up to 1024 x 1024 faces: a three-line scene with one
// such sphere takes about 5 minutes and 1.3 GB under ASan, so the fuzzer
// would report every big primitive as a hang. Those are valid (if slow)
// scenes, not bugs; skip scenes whose primitives would have more than
// max_faces faces in all. Returns false for them.
constexpr std::int64_t max_faces = 20000;

bool small_enough(std::string_view text) {
  toml::table root;
  try {
    root = toml::parse(text);
  } catch (const toml::parse_error&) {
    return true;  // the loader rejects it before building anything
  }
  const toml::array* objects = root["object"].as_array();
  if (!objects) return true;
  std::int64_t faces = 0;
  for (const auto& node : *objects) {
    const toml::table* t = node.as_table();
    if (!t) continue;
    // Integers only from integer nodes: value<std::int64_t>() on a float
    // node converts without a range check (rings = 81e300 is undefined
    // behaviour there), and the loader refuses a float anyway.
    auto get = [&](const char* key, std::int64_t fallback) {
      const toml::value<std::int64_t>* v = (*t)[key].as_integer();
      return v ? std::clamp<std::int64_t>(v->get(), 0, 1 << 20) : fallback;
    };
    faces += std::max({get("segments", 32) * get("rings", 16), get("subdivisions", 1) * get("subdivisions", 1),
                       std::int64_t{6}});
    if (faces > max_faces) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // mesh = "/proc/..." or "/sys/..." would read the machine's special files
  // (regular files, some of them endless or blocking); keep to the scratch
  // directory's meshes.
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (text.find("/proc") != std::string_view::npos || text.find("/sys") != std::string_view::npos ||
      text.find("/dev") != std::string_view::npos) {
    return -1;  // not added to the corpus
  }
  if (!small_enough(text)) return -1;
  const std::string path = scene_dir().write("scene.toml", data, size);
  try {
    (void)sim::load_scene(path);
  } catch (const sim::input_error&) {
    // bad input, rejected as it should be
  }
  return 0;
}
