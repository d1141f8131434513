// scanshade-bake SCENE.toml -o SCENE.hpp: a scene baked for flash (bake.hpp).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <system_error>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "scanshade/sim/bake.hpp"
#include "scanshade/sim/quantise.hpp"
#include "scanshade/sim/scene_desc.hpp"

using namespace scanshade::sim;

namespace {

// Written whole to a temporary file beside the target and renamed into place:
// a reader sees the complete header or none.
bool write_atomically(const std::string& path, const std::string& text, std::string& why) {
  const std::string tmp = path + ".tmp" + std::to_string(static_cast<long>(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      why = "cannot write " + tmp;
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    why = "cannot rename into place: " + ec.message();
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"scanshade-bake: a scene quantised as the simulator does it, written as a C++ header of const data for flash"};
  std::string scene, out;
  bake_options opt;
  app.add_option("scene", scene, "scene file (TOML)")->required();
  app.add_option("-o,--out", out, "the header to write")->required();
  app.add_option("--namespace", opt.name_space, "namespace of the baked names (default: baked)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  try {
    const scene_desc desc = load_scene(scene);
    const quantised_scene q(desc);
    opt.source = std::filesystem::path(scene).filename().string();
    std::string why;
    if (!write_atomically(out, bake_header(q, opt), why)) {
      std::cerr << "error: " << out << ": " << why << "\n";
      return 2;
    }
  } catch (const input_error& e) {
    std::cerr << "error: " << e.message() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << scene << ": " << e.what() << "\n";
    return 2;
  }
  return 0;
}
