// libFuzzer target: OBJ files through load_obj_polygons (the line scan plus
// tinyobjloader), with and without file normals, then the mesh builder the
// scene loader runs on every loaded soup. input_error is the only expected
// failure; anything else (another exception, a crash, a sanitizer report)
// is a bug.
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"
#include "scanshade/sim/mesh_build.hpp"
#include "scanshade/sim/obj_mesh.hpp"
#include "scanshade/sim/scene_desc.hpp"

using namespace scanshade;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzz::scratch_dir dir;
  const std::string path = dir.write("input.obj", data, size);
  for (const bool file_normals : {false, true}) {
    sim::polygon_soup soup;
    try {
      soup = sim::load_obj_polygons(path, file_normals);
    } catch (const sim::input_error&) {
      return 0;  // bad input, rejected as it should be
    }
    // The options the scene loader can ask for: smooth, creased, triangulated.
    sim::mesh_build_options options;
    options.crease_deg = file_normals ? 180.0 : 30.0;
    options.triangulate = file_normals;
    (void)sim::build_mesh(soup, options);
  }
  return 0;
}
