// Scene loading: every key, defaults, each class of bad input with its exact
// line, mesh building (concave split, crease angle, cancelling normals) and
// the primitives' face counts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <set>
#include <string>

#include <glm/geometric.hpp>

#include "scanshade/sim/mesh_build.hpp"
#include "scanshade/sim/obj_mesh.hpp"
#include "scanshade/sim/primitives.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace fs = std::filesystem;
using namespace scanshade::sim;

namespace {

const std::string data_dir = std::string(SCANSHADE_TEST_DATA) + "/scene-load";

// A fresh directory per test for scenes written on the fly.
class scratch {
 public:
  scratch() {
    std::string tmpl = (fs::temp_directory_path() / "scanshade-scene-XXXXXX").string();
    dir_ = ::mkdtemp(tmpl.data());
  }
  ~scratch() { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  fs::path dir_;
};

// Loads `text` as a scene and expects an input_error at `line` whose message
// contains `part`.
void expect_scene_error(const std::string& text, int line, const std::string& part,
                        const std::map<std::string, std::string>& extra_files = {}) {
  scratch dir;
  for (const auto& [name, content] : extra_files) dir.write(name, content);
  const std::string path = dir.write("scene.toml", text);
  try {
    load_scene(path);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const input_error& e) {
    EXPECT_EQ(e.line(), line) << e.message();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.message();
  }
}

const char* cube_obj =
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";

}  // namespace

// --- every key and the defaults -------------------------------------------

TEST(SceneLoad, EveryKeyLoads) {
  const scene_desc s = load_scene(data_dir + "/full.toml");
  EXPECT_EQ(s.output.width, 320);
  EXPECT_EQ(s.output.height, 200);
  EXPECT_EQ(s.output.background, (std::array<int, 3>{10, 20, 30}));
  EXPECT_TRUE(s.output.dither);

  EXPECT_EQ(s.camera.eye, glm::dvec3(1, 2, 5));
  EXPECT_EQ(s.camera.target, glm::dvec3(0, 0.5, 0));
  EXPECT_EQ(s.camera.up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(s.camera.projection, projection_kind::orthographic);
  EXPECT_EQ(s.camera.fov_y_deg, 55.0);
  EXPECT_EQ(s.camera.height_world, 3.0);
  EXPECT_EQ(s.camera.near, 0.5);
  EXPECT_EQ(s.camera.far, 50.0);
  EXPECT_TRUE(s.camera.local_viewer);
  EXPECT_EQ(s.ambient, glm::dvec3(0.1, 0.2, 0.3));

  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[0].kind, light_kind::directional);
  EXPECT_EQ(s.lights[0].direction, glm::dvec3(-1, -2, -3));
  EXPECT_EQ(s.lights[0].intensity, glm::dvec3(0.9, 0.8, 0.7));
  EXPECT_EQ(s.lights[1].kind, light_kind::point);
  EXPECT_EQ(s.lights[1].position, glm::dvec3(2, 3, 4));
  EXPECT_EQ(s.lights[1].attenuation, glm::dvec3(1.0, 0.1, 0.01));

  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].name, "clay");
  EXPECT_EQ(s.materials[0].color, glm::dvec3(200, 120, 80));
  EXPECT_EQ(s.materials[0].ka, 0.25);
  EXPECT_EQ(s.materials[0].kd, 0.6);
  EXPECT_EQ(s.materials[0].ks, 0.4);
  EXPECT_EQ(s.materials[0].shininess, 32.0);
  EXPECT_EQ(s.materials[0].specular, specular_model::blinn);
  EXPECT_EQ(s.materials[1].color, glm::dvec3(180.5, 180, 190));
  EXPECT_EQ(s.materials[1].shininess, 200.0);
  EXPECT_EQ(s.materials[1].specular, specular_model::phong);

  ASSERT_EQ(s.objects.size(), 2u);
  const object_desc& cube = s.objects[0];
  EXPECT_EQ(cube.material, 1);
  EXPECT_EQ(cube.shading, shading_mode::flat);
  EXPECT_TRUE(cube.two_sided);
  EXPECT_EQ(cube.translate, glm::dvec3(1, -1, 0.5));
  EXPECT_EQ(cube.rotate_deg, glm::dvec3(10, 30, 0));
  EXPECT_EQ(cube.scale, glm::dvec3(1, 2, 0.5));
  EXPECT_EQ(cube.spin_deg_per_frame, glm::dvec3(0, 3, 0));
  EXPECT_EQ(cube.mesh.faces.size(), 6u);
  EXPECT_EQ(cube.mesh.vertices.size(), 24u);  // crease 60 on a cube
  EXPECT_EQ(cube.source, data_dir + "/full.toml:51");
  const object_desc& sphere = s.objects[1];
  EXPECT_EQ(sphere.material, 0);
  EXPECT_EQ(sphere.shading, shading_mode::phong);
  EXPECT_EQ(sphere.scale, glm::dvec3(2.0));
  EXPECT_EQ(sphere.mesh.faces.size(), 32u * 16u);

  ASSERT_EQ(s.polygons.size(), 2u);
  EXPECT_FALSE(s.polygons[0].lit);
  EXPECT_EQ(s.polygons[0].vertices[0].x, 10.25);
  EXPECT_EQ(s.polygons[0].vertices[2].y, 230.75);
  EXPECT_EQ(s.polygons[0].vertices[1].intensity, glm::dvec3(0, 255, 0));
  EXPECT_EQ(s.polygons[0].flat_intensity, glm::dvec3(85, 85, 85));
  EXPECT_TRUE(s.polygons[1].lit);
  EXPECT_EQ(s.polygons[1].material, 0);
  EXPECT_EQ(s.polygons[1].shading, shading_mode::phong);
  EXPECT_EQ(s.polygons[1].vertices[0].normal, glm::dvec3(0, 0, 1));  // normalised
  EXPECT_NEAR(glm::length(s.polygons[1].vertices[1].normal), 1.0, 1e-15);
  EXPECT_EQ(s.polygons[1].vertices[2].depth, 1.0);
}

TEST(SceneLoad, Defaults) {
  const scene_desc s = load_scene(data_dir + "/defaults.toml");
  EXPECT_EQ(s.output.width, 240);
  EXPECT_EQ(s.output.height, 240);
  EXPECT_EQ(s.output.background, (std::array<int, 3>{0, 0, 0}));
  EXPECT_FALSE(s.output.dither);
  EXPECT_EQ(s.camera.eye, glm::dvec3(0, 0, 4));
  EXPECT_EQ(s.camera.target, glm::dvec3(0));
  EXPECT_EQ(s.camera.up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(s.camera.projection, projection_kind::perspective);
  EXPECT_EQ(s.camera.fov_y_deg, 40.0);
  EXPECT_EQ(s.camera.near, 0.1);
  EXPECT_EQ(s.camera.far, 100.0);
  EXPECT_FALSE(s.camera.local_viewer);
  EXPECT_EQ(s.ambient, glm::dvec3(0.2));
  EXPECT_TRUE(s.lights.empty());
  ASSERT_EQ(s.materials.size(), 1u);  // the built-in "default"
  EXPECT_EQ(s.materials[0].name, "default");
  ASSERT_EQ(s.objects.size(), 1u);
  const object_desc& o = s.objects[0];
  EXPECT_EQ(o.material, 0);
  EXPECT_EQ(o.shading, shading_mode::gouraud);
  EXPECT_FALSE(o.two_sided);
  EXPECT_EQ(o.scale, glm::dvec3(1));
  EXPECT_EQ(o.translate, glm::dvec3(0));
  EXPECT_EQ(o.spin_deg_per_frame, glm::dvec3(0));
  EXPECT_EQ(o.mesh.faces.size(), 6u);
  EXPECT_EQ(o.mesh.vertices.size(), 8u);  // crease 180: one normal per corner
}

TEST(SceneLoad, PointLightDefaultsAndMaterialDefaults) {
  scratch dir;
  const auto s = load_scene(dir.write("s.toml",
                                      "[[light]]\nkind = \"point\"\nposition = [1, 2, 3]\n"
                                      "[[material]]\nname = \"m\"\n"));
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].attenuation, glm::dvec3(1, 0, 0));
  EXPECT_EQ(s.lights[0].intensity, glm::dvec3(1));
  EXPECT_EQ(s.materials[0].color, glm::dvec3(200));
  EXPECT_EQ(s.materials[0].ka, 0.2);
  EXPECT_EQ(s.materials[0].kd, 0.7);
  EXPECT_EQ(s.materials[0].ks, 0.0);
  EXPECT_EQ(s.materials[0].shininess, 32.0);
  EXPECT_EQ(s.materials[0].specular, specular_model::phong);
}

TEST(SceneLoad, MeshPathIsRelativeToTheSceneFile) {
  scratch dir;
  dir.write("sub/meshes/c.obj", cube_obj);
  const auto s = load_scene(dir.write("sub/s.toml", "[[object]]\nmesh = \"meshes/c.obj\"\n"));
  EXPECT_EQ(s.objects.at(0).mesh.faces.size(), 6u);
}

TEST(SceneLoad, OverrideShading) {
  scene_desc s = load_scene(data_dir + "/full.toml");
  override_shading(s, shading_mode::gouraud);
  for (const auto& o : s.objects) EXPECT_EQ(o.shading, shading_mode::gouraud);
  for (const auto& p : s.polygons) EXPECT_EQ(p.shading, shading_mode::gouraud);
}

// --- bad input, each with its line ----------------------------------------

TEST(SceneErrors, MessageFormat) {
  const input_error e("scene.toml", 12, "[[material]] \"clay\": shininess = 0 is outside 1..10000");
  EXPECT_EQ(e.message(), "scene.toml:12: [[material]] \"clay\": shininess = 0 is outside 1..10000");
  EXPECT_EQ(input_error("a.obj", 0, "no faces").message(), "a.obj: no faces");
}

TEST(SceneErrors, ExampleMessageFromTheBrief) {
  scratch dir;
  const std::string path = dir.write("scene.toml", "[[material]]\nname = \"clay\"\n\n\nshininess = 0\n");
  try {
    load_scene(path);
    FAIL();
  } catch (const input_error& e) {
    EXPECT_EQ(e.message(), path + ":5: [[material]] \"clay\": shininess = 0 is outside 1..10000");
  }
}

TEST(SceneErrors, UnknownKeyNamesKeyAndLine) {
  expect_scene_error("[output]\nwidth = 10\n\nwidht = 12\n", 4, "unknown key \"widht\"");
  expect_scene_error("# top\n\nfoo = 1\n", 3, "unknown key \"foo\"");
  expect_scene_error("[camera]\nnear = 0.1\n[camera.extra]\n", 3, "unknown key \"extra\"");
  expect_scene_error("[[object]]\nprimitive = \"cube\"\nrings = 3\n", 3, "unknown key \"rings\"");
  expect_scene_error("[[light]]\nkind = \"directional\"\nposition = [1, 2, 3]\n", 3, "unknown key \"position\"");
  expect_scene_error("[[object]]\nprimitive = \"sphere\"\nuse_file_normals = true\n", 3,
                     "unknown key \"use_file_normals\"");
  expect_scene_error("[[polygon]]\nvertices = [[0,0,0],[1,0,0],[0,1,0]]\n"
                     "intensities = [[0,0,0],[0,0,0],[0,0,0]]\ncolour = 1\n",
                     4, "unknown key \"colour\"");
}

TEST(SceneErrors, OutOfRange) {
  expect_scene_error("[output]\nwidth = 0\n", 2, "width = 0 is outside 1..4096");
  expect_scene_error("[output]\nheight = 5000\n", 2, "height = 5000 is outside 1..4096");
  expect_scene_error("[output]\nbackground = [0, 256, 0]\n", 2, "background[1] = 256 is outside 0..255");
  expect_scene_error("[camera]\nfov_y_deg = 171\n", 2, "fov_y_deg = 171 is outside 1..170");
  expect_scene_error("[camera]\nnear = 0\n", 2, "near = 0 must be > 0 and <= 1000000");
  expect_scene_error("[camera]\nnear = 1.0\nfar = 1.0\n", 3, "far = 1 must be greater than near = 1");
  expect_scene_error("[ambient]\nintensity = [0.2, -0.1, 0.2]\n", 2, "intensity[1] = -0.1 is outside 0..64");
  expect_scene_error("[ambient]\nintensity = [0.2, 65, 0.2]\n", 2, "intensity[1] = 65 is outside 0..64");
  expect_scene_error("[camera]\nnear = 1\nfar = 600\n", 3, "far = 600 must be > 0 and <= 512");
  expect_scene_error("[[material]]\nname = \"m\"\nka = 1.5\n", 3, "[[material]] \"m\": ka = 1.5 is outside 0..1");
  expect_scene_error("[[material]]\nname = \"m\"\ncolor = [0, 0, 300]\n", 3, "color[2] = 300 is outside 0..255");
  expect_scene_error("[[object]]\nprimitive = \"cube\"\ncrease_deg = 181\n", 3, "crease_deg = 181 is outside 0..180");
  expect_scene_error("[[object]]\nprimitive = \"sphere\"\nsegments = 2\n", 3, "segments = 2 is outside 3..512");
  expect_scene_error("[[object]]\nprimitive = \"torus\"\nminor_radius = 2\n", 3,
                     "minor_radius = 2 must be less than major_radius = 1");
  expect_scene_error("[[object]]\nprimitive = \"cube\"\nscale = [1, 0, 1]\n", 3, "must not be zero");
  expect_scene_error("[[object]]\nprimitive = \"cube\"\nscale = [0, 1, 1]\n", 3,
                     "[[object]] 1: scale = [0, 1, 1] must not be zero in any axis");
  expect_scene_error("[[object]]\nprimitive = \"cube\"\nscale = [0.0,1,1]\n", 3, "scale = [0.0,1,1] must not be zero");
  expect_scene_error("[[object]]\nprimitive = \"cube\"\nscale = 0\n", 3, "must not be zero");
  expect_scene_error("[[polygon]]\nvertices = [[0,0,0],[1,0,1.5],[0,1,0]]\n"
                     "intensities = [[0,0,0],[0,0,0],[0,0,0]]\n",
                     2, "vertices[1].depth = 1.5 is outside 0..1");
  expect_scene_error("[[polygon]]\nvertices = [[0,0,0],[1e8,0,0],[0,1,0]]\n"
                     "intensities = [[0,0,0],[0,0,0],[0,0,0]]\n",
                     2, "vertices[1].x = 1e8 is outside -10000000..10000000");
  expect_scene_error("[[polygon]]\nvertices = [[0,0,0],[1,0,0],[0,1,0]]\n"
                     "intensities = [[0,0,0],[0,0,0],\n  [0,0,256]]\n",
                     4, "intensities[2][2] = 256 is outside 0..255");
}

TEST(SceneErrors, NonFinite) {
  expect_scene_error("[camera]\n\nfov_y_deg = nan\n", 3, "fov_y_deg = nan is not a finite number");
  expect_scene_error("[camera]\neye = [0, inf, 4]\n", 2, "eye[1] = inf is not a finite number");
  expect_scene_error("[[material]]\nname = \"m\"\nshininess = -inf\n", 3, "is not a finite number");
  expect_scene_error("[[polygon]]\nvertices = [[0,0,0],[1,0,0],[0,nan,0]]\n"
                     "intensities = [[0,0,0],[0,0,0],[0,0,0]]\n",
                     2, "vertices[2].y = nan is not a finite number");
}

TEST(SceneErrors, WrongType) {
  expect_scene_error("[output]\nwidth = \"240\"\n", 2, "width = \"240\" must be an integer");
  expect_scene_error("[output]\nwidth = 240.0\n", 2, "width = 240.0 must be an integer");
  expect_scene_error("[output]\nwidth = 2.4e2 # as written\n", 2, "width = 2.4e2 must be an integer");
  expect_scene_error("[[object]]\nprimitive = \"sphere\"\nrings = 81e300\n", 3, "rings = 81e300 must be an integer");
  expect_scene_error("[output]\ndither = 1\n", 2, "dither = 1 must be true or false");
  expect_scene_error("[camera]\neye = [0, 0]\n", 2, "eye has 2 elements, must be an array of 3");
  expect_scene_error("[camera]\neye = 4\n", 2, "eye = 4 must be an array of 3");
  expect_scene_error("[camera]\nprojection = \"fisheye\"\n", 2,
                     "projection = \"fisheye\" must be one of \"perspective\", \"orthographic\"");
  expect_scene_error("output = 3\n", 1, "output = 3 must be a table");
  expect_scene_error("[light]\nkind = \"point\"\n", 1, "light must be an array of tables, written [[light]]");
  expect_scene_error("[[material]]\nname = \"m\"\nkd = \"high\"\n", 3, "kd = \"high\" must be a number");
  expect_scene_error("[[object]]\nprimitive = \"cube\"\nshading = \"toon\"\n", 3, "shading = \"toon\" must be one of");
  expect_scene_error("[[object]]\nprimitive = \"cone\"\n", 2, "primitive = \"cone\" must be one of");
}

TEST(SceneErrors, GeometryOfCameraAndLights) {
  expect_scene_error("[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]\n", 3, "eye and target are the same point");
  expect_scene_error("[camera]\neye = [0, 5, 0]\n\nup = [0, 2, 0]\n", 4, "up is parallel to the view direction");
  expect_scene_error("[camera]\nup = [0, 0, 0]\n", 2, "up = [0, 0, 0] has no direction");
  expect_scene_error("[[light]]\ndirection = [0, 0, 0]\n", 2, "direction = [0, 0, 0] has no direction");
  expect_scene_error("[[light]]\nkind = \"point\"\n", 1, "needs position");
  expect_scene_error("[[light]]\nkind = \"point\"\nposition = [0,0,0]\nattenuation = [0, 0, 0]\n", 4,
                     "divides by zero");
}

TEST(SceneErrors, Materials) {
  expect_scene_error("[[material]]\nname = \"clay\"\n\n[[object]]\nprimitive = \"cube\"\nmaterial = \"stone\"\n", 6,
                     "material = \"stone\" is not defined (defined: \"clay\")");
  expect_scene_error("[[material]]\nname = \"a\"\n[[material]]\nname = \"a\"\n", 4, "\"a\" is already defined");
  expect_scene_error("[[material]]\nka = 0.1\n", 1, "needs name");
  expect_scene_error("[[polygon]]\nvertices = [[0,0,0],[1,0,0],[0,1,0]]\nnormals = [[0,0,1],[0,0,1],[0,0,1]]\n", 1,
                     "needs material");
}

TEST(SceneErrors, Polygons) {
  expect_scene_error("[[material]]\nname = \"m\"\n[[polygon]]\nvertices = [[0,0,0],[1,0,0],[0,1,0]]\n"
                     "normals = [[0,0,1],\n [0,0,0], [0,0,1]]\nmaterial = \"m\"\n",
                     6, "normals[1] = [0, 0, 0] has no direction");
  expect_scene_error("[[polygon]]\nvertices = [[0,0,0],[1,0,0]]\nintensities = [[0,0,0],[0,0,0]]\n", 2,
                     "vertices has 2 elements, must be an array of at least 3");
  expect_scene_error("[[polygon]]\nvertices = [[0,0,0],[1,0,0],[0,1,0]]\nintensities = [[0,0,0],[0,0,0]]\n", 3,
                     "intensities has 2 elements, must be an array of one per vertex (3)");
  expect_scene_error("[[material]]\nname = \"m\"\n[[polygon]]\nvertices = [[0,0,0],[1,0,0],[0,1,0],[1,1,0]]\n"
                     "normals = [[0,0,1]]\nmaterial = \"m\"\n",
                     5, "normals has 1 element, must be an array of one per vertex (4)");
  expect_scene_error("[[polygon]]\nvertices = [[0,0,0],[1,0,0],[0,1,0]]\n", 1, "needs intensities");
  expect_scene_error("[[material]]\nname = \"m\"\n[[polygon]]\nvertices = [[0,0,0],[1,0,0],[0,1,0]]\n"
                     "intensities = [[0,0,0],[0,0,0],[0,0,0]]\nnormals = [[0,0,1],[0,0,1],[0,0,1]]\n",
                     6, "both intensities and normals");
}

TEST(SceneErrors, MissingFiles) {
  expect_scene_error("[[object]]\n\nmesh = \"nowhere.obj\"\n", 3, "mesh = \"nowhere.obj\": no such file");
  try {
    load_scene("/nonexistent/scene.toml");
    FAIL();
  } catch (const input_error& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.file(), "/nonexistent/scene.toml");
  }
  expect_scene_error("[[object]]\nmesh = \"m.obj\"\nprimitive = \"cube\"\n", 3, "both mesh and primitive");
  expect_scene_error("[[object]]\nmaterial = \"x\"\n", 1, "needs mesh");
}

TEST(SceneErrors, TomlSyntax) {
  expect_scene_error("[output]\nwidth = 10\nheight = = 3\n", 3, "TOML syntax");
  expect_scene_error("[output]\nwidth = 10\n[output]\n", 3, "TOML syntax");
}

// --- OBJ errors: the OBJ file and its line ---------------------------------

namespace {
void expect_obj_error(const std::string& obj, int line, const std::string& part,
                      const std::string& object_keys = "") {
  scratch dir;
  const std::string obj_path = dir.write("m.obj", obj);
  const std::string scene = dir.write("s.toml", "[[object]]\nmesh = \"m.obj\"\n" + object_keys);
  try {
    load_scene(scene);
    ADD_FAILURE() << "no error for OBJ:\n" << obj;
  } catch (const input_error& e) {
    EXPECT_EQ(e.file(), obj_path);
    EXPECT_EQ(e.line(), line) << e.message();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.message();
  }
}
}  // namespace

TEST(ObjErrors, BrokenIndex) {
  try {
    load_scene(data_dir + "/bad_index.toml");
    FAIL();
  } catch (const input_error& e) {
    EXPECT_EQ(e.file(), data_dir + "/meshes/bad_index.obj");
    EXPECT_EQ(e.line(), 5);
    EXPECT_EQ(std::string(e.what()), "face: vertex index 7 is outside 1..3");
  }
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", 4, "index 0");
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", 4, "refers before the first");
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n", 5, "normal index 2 is outside 1..1");
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", 4, "not an integer");
}

// A face of n corners on a circle (a disc), after one comment line.
std::string disc_obj(int n) {
  std::string obj = "# disc\n";
  for (int i = 0; i < n; ++i) {
    const double a = 6.283185307179586 * i / n;
    obj += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
  }
  obj += "f";
  for (int i = 1; i <= n; ++i) obj += " " + std::to_string(i);
  return obj + "\n";
}

TEST(ObjErrors, FaceCornersBeyondTheReaderAreRefusedNotTruncated) {
  // tinyobjloader counts a face's corners in 8 bits: 301 corners came back
  // as 45 and a different polygon was drawn, silently.
  {
    scratch dir;
    const polygon_soup soup = load_obj_polygons(dir.write("disc.obj", disc_obj(255)), false);
    ASSERT_EQ(soup.polygons.size(), 1u);
    EXPECT_EQ(soup.polygons[0].size(), 255u);
  }
  expect_obj_error(disc_obj(256), 258, "face has 256 vertices, at most 255 are supported");
  expect_obj_error(disc_obj(301), 303, "face has 301 vertices, at most 255 are supported");
}

TEST(ObjErrors, NonFiniteAndAbsurd) {
  try {
    load_obj_polygons(data_dir + "/meshes/nan.obj", false);
    FAIL();
  } catch (const input_error& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("nan is not a finite number"), std::string::npos) << e.message();
  }
  expect_obj_error("v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n", 2, "inf is not a finite number");
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1e400 0\nf 1 2 3\n", 3, "not a finite number");
  expect_obj_error("v 0 0 0\nv 2e6 0 0\nv 0 1 0\nf 1 2 3\n", 2, "coordinate 2e6 is outside -1e6..1e6");
  expect_obj_error("v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", 1, "needs 3 numbers");
  expect_obj_error("v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n", 2, "\"zero\" is not a number");
}

TEST(ObjErrors, ShortFaceAndEmpty) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n", 5, "face has 2 vertices, needs at least 3");
  expect_obj_error("v 0 0 0\nv 1 0 0\n", 0, "no faces");
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", 0, "no face with a non-zero area");
}

TEST(ObjErrors, ZeroFileNormal) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n", 5, "zero-length normal",
                   "use_file_normals = true\n");
}

// --- OBJ and mesh building --------------------------------------------------

TEST(ObjMesh, ConcavePolygonSplitAndDegenerateFacesDropped) {
  const polygon_soup soup = load_obj_polygons(data_dir + "/meshes/lshape.obj", false);
  ASSERT_EQ(soup.polygons.size(), 3u);
  EXPECT_EQ(soup.polygons[0].size(), 6u);  // kept whole by tinyobjloader
  mesh_build_stats st;
  const mesh_desc m = build_mesh(soup, {}, &st);
  EXPECT_EQ(st.dropped_degenerate, 2u);
  EXPECT_EQ(st.polygons_split, 1u);
  ASSERT_EQ(m.faces.size(), 2u);  // an L splits into two convex quads
  double area = 0.0;
  for (const auto& f : m.faces) {
    EXPECT_EQ(f.vertices.size(), 4u);
    EXPECT_EQ(f.normal, glm::dvec3(0, 0, 1));
    std::vector<glm::dvec2> pts;
    for (auto v : f.vertices) pts.push_back({m.vertices[v].position.x, m.vertices[v].position.y});
    EXPECT_TRUE(is_convex_2d(pts));
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto a = pts[i], b = pts[(i + 1) % pts.size()];
      area += 0.5 * (a.x * b.y - a.y * b.x);
    }
  }
  EXPECT_DOUBLE_EQ(area, 3.0);  // CCW kept, nothing lost
}

TEST(ObjMesh, FileNormals) {
  const polygon_soup soup = load_obj_polygons(data_dir + "/meshes/normals.obj", true);
  const mesh_desc m = build_mesh(soup, {});
  ASSERT_EQ(m.faces.size(), 1u);
  EXPECT_EQ(m.vertices[m.faces[0].vertices[0]].normal, glm::dvec3(0, 0, 1));
  EXPECT_NEAR(m.vertices[m.faces[0].vertices[2]].normal.y, std::sqrt(0.5), 1e-15);
  const mesh_desc averaged = build_mesh(load_obj_polygons(data_dir + "/meshes/normals.obj", false), {});
  EXPECT_EQ(averaged.vertices[averaged.faces[0].vertices[2]].normal, glm::dvec3(0, 0, 1));
}

TEST(MeshBuild, CreaseAngleOnCube) {
  const polygon_soup cube = make_cube({});
  EXPECT_EQ(cube.positions.size(), 8u);
  const mesh_desc sharp = build_mesh(cube, {60.0, false});
  EXPECT_EQ(sharp.vertices.size(), 24u);
  for (const auto& f : sharp.faces) {
    for (auto v : f.vertices) EXPECT_EQ(sharp.vertices[v].normal, f.normal);
  }
  const mesh_desc smooth = build_mesh(cube, {180.0, false});
  EXPECT_EQ(smooth.vertices.size(), 8u);
  for (const auto& v : smooth.vertices) {
    EXPECT_NEAR(glm::length(v.normal), 1.0, 1e-15);
    EXPECT_NEAR(glm::dot(v.normal, glm::normalize(v.position)), 1.0, 1e-15);  // corners point outwards
  }
  EXPECT_EQ(build_mesh(cube, {90.0, false}).vertices.size(), 8u);  // 90 degrees is within 90
}

TEST(MeshBuild, CancellingNormalsGiveTheFaceNormal) {
  // Two faces on one plane, opposite windings: at the shared corners the
  // normals cancel, so each corner takes its own face's normal.
  polygon_soup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  s.polygons = {{0, 1, 2, 3}, {3, 2, 1, 0}};
  const mesh_desc m = build_mesh(s, {180.0, false});
  ASSERT_EQ(m.faces.size(), 2u);
  EXPECT_EQ(m.faces[0].normal, glm::dvec3(0, 0, 1));
  EXPECT_EQ(m.faces[1].normal, glm::dvec3(0, 0, -1));
  for (const auto& f : m.faces) {
    for (auto v : f.vertices) {
      EXPECT_FALSE(std::isnan(m.vertices[v].normal.x));
      EXPECT_EQ(m.vertices[v].normal, f.normal);
    }
  }
  EXPECT_EQ(m.vertices.size(), 8u);
}

TEST(MeshBuild, RepeatedAndCollinearCornersRemovedConvexKeptWhole) {
  polygon_soup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 2, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 0}};
  s.polygons = {{0, 1, 2, 3, 4, 5, 6}};
  mesh_build_stats st;
  const mesh_desc m = build_mesh(s, {}, &st);
  ASSERT_EQ(m.faces.size(), 1u);
  EXPECT_EQ(m.faces[0].vertices.size(), 4u);  // a square, not triangulated
  EXPECT_EQ(st.vertices_removed, 3u);
  EXPECT_EQ(st.polygons_split, 0u);
  EXPECT_EQ(st.dropped_degenerate, 0u);
}

TEST(MeshBuild, TriangulateOption) {
  const mesh_desc m = build_mesh(make_cube({}), {180.0, true});
  EXPECT_EQ(m.faces.size(), 12u);
  for (const auto& f : m.faces) EXPECT_EQ(f.vertices.size(), 3u);
}

TEST(MeshBuild, NonPlanarQuadIsSplitIntoTriangles) {
  polygon_soup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5}, {0, 1, 0}};
  s.polygons = {{0, 1, 2, 3}};
  const mesh_desc m = build_mesh(s, {});
  ASSERT_EQ(m.faces.size(), 2u);
  for (const auto& f : m.faces) {
    EXPECT_EQ(f.vertices.size(), 3u);
    EXPECT_GT(f.normal.z, 0.0);
  }
}

TEST(MeshBuild, NewellNormal) {
  EXPECT_EQ(newell_normal({{0, 0, 0}, {2, 0, 0}, {0, 3, 0}}), glm::dvec3(0, 0, 1));
  EXPECT_EQ(newell_normal({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}), glm::dvec3(0));
}

TEST(ConvexPartition, StarAndComb) {
  // A pentagram outline (10 corners, concave) and a comb; parts must be
  // convex, wound like the input, and cover the same area.
  auto check = [](const std::vector<glm::dvec2>& pts) {
    auto area = [](const std::vector<glm::dvec2>& p) {
      double a = 0.0;
      for (std::size_t i = 0; i < p.size(); ++i) a += p[i].x * p[(i + 1) % p.size()].y - p[i].y * p[(i + 1) % p.size()].x;
      return 0.5 * a;
    };
    const auto parts = convex_partition_2d(pts);
    double sum = 0.0;
    for (const auto& part : parts) {
      std::vector<glm::dvec2> q;
      for (auto i : part) q.push_back(pts[i]);
      EXPECT_TRUE(is_convex_2d(q));
      EXPECT_GT(area(q) * area(pts), 0.0);
      sum += area(q);
    }
    EXPECT_NEAR(sum, area(pts), 1e-12);
    return parts.size();
  };
  std::vector<glm::dvec2> star;
  for (int i = 0; i < 10; ++i) {
    const double a = std::numbers::pi / 2 + i * std::numbers::pi / 5;
    const double r = i % 2 ? 0.4 : 1.0;
    star.push_back({r * std::cos(a), r * std::sin(a)});
  }
  EXPECT_LE(check(star), 6u);
  std::vector<glm::dvec2> star_cw(star.rbegin(), star.rend());
  check(star_cw);
  const std::vector<glm::dvec2> comb{{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  check(comb);
  const std::vector<glm::dvec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_EQ(check(square), 1u);
}

TEST(ScreenPolygons, ConcaveIsSplitIntoConvexParts) {
  scratch dir;
  const auto s = load_scene(dir.write("s.toml",
                                      "[[polygon]]\n"
                                      "vertices = [[0,0,0.5],[20,0,0.5],[20,10,0.5],[10,10,0.5],[10,20,0.5],[0,20,0.5]]\n"
                                      "intensities = [[0,0,0],[60,0,0],[120,0,0],[180,0,0],[240,0,0],[6,0,0]]\n"
                                      "[[polygon]]\n"
                                      "vertices = [[0,0,0],[10,0,0],[10,10,0],[5,10,0],[0,10,0]]\n"
                                      "intensities = [[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0]]\n"));
  ASSERT_EQ(s.polygons.size(), 3u);  // the L as two parts, the square (with a straight corner) whole
  std::set<double> reds;
  for (int k = 0; k < 2; ++k) {
    const auto& p = s.polygons[static_cast<std::size_t>(k)];
    std::vector<glm::dvec2> pts;
    for (const auto& v : p.vertices) {
      pts.push_back({v.x, v.y});
      reds.insert(v.intensity.x);
    }
    EXPECT_TRUE(is_convex_2d(pts));
    EXPECT_EQ(p.flat_intensity, glm::dvec3(101, 0, 0));  // the whole polygon's mean
  }
  EXPECT_EQ(reds.size(), 6u);  // every vertex kept with its own intensity
  EXPECT_EQ(s.polygons[2].vertices.size(), 5u);
}

TEST(ScreenPolygons, StraightCornersOfASplitPolygonAreKept) {
  // An L (clockwise on screen) with an extra corner half-way along its
  // bottom edge and a repeated corner: every written vertex with its own
  // intensity still appears in some part.
  scratch dir;
  const auto s = load_scene(dir.write("s.toml",
                                      "[[polygon]]\n"
                                      "vertices = [[0,0,0],[0,20,0],[10,20,0],[20,20,0],[20,10,0],[10,10,0],[10,0,0],[10,0,0]]\n"
                                      "intensities = [[1,0,0],[2,0,0],[3,0,0],[4,0,0],[5,0,0],[6,0,0],[7,0,0],[8,0,0]]\n"));
  ASSERT_EQ(s.polygons.size(), 2u);
  std::set<double> seen;
  std::size_t count = 0;
  for (const auto& p : s.polygons) {
    for (const auto& v : p.vertices) seen.insert(v.intensity.x);
    count += p.vertices.size();
  }
  EXPECT_EQ(seen, (std::set<double>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(count, 8u + 2u);  // the diagonal's two ends appear in both parts
}

// An outline that meets itself goes out as the parts of its even-odd region,
// every part with the outline as written; a crossing point gets the mean of
// the values along its two edges.
TEST(ScreenPolygons, SelfMeetingOutlineIsSplitByTheEvenOddRule) {
  scratch dir;
  const auto s = load_scene(dir.write("s.toml",
                                      "[[polygon]]\n"
                                      "vertices = [[10,10,0],[90,90,0],[90,10,1],[10,90,1]]\n"
                                      "intensities = [[0,0,0],[200,0,0],[0,0,0],[100,0,0]]\n"));
  ASSERT_EQ(s.polygons.size(), 2u);  // the bowtie's two triangles
  for (const auto& p : s.polygons) {
    ASSERT_TRUE(p.outline);
    EXPECT_EQ(p.outline->size(), 4u);
    EXPECT_EQ(p.outline, s.polygons[0].outline);
    ASSERT_EQ(p.vertices.size(), 3u);
    bool crossing = false;
    for (const auto& v : p.vertices) {
      if (v.x != 50.0 || v.y != 50.0) continue;
      crossing = true;
      EXPECT_DOUBLE_EQ(v.intensity.x, 0.5 * (100.0 + 50.0));  // halfway along both edges
      EXPECT_DOUBLE_EQ(v.depth, 0.5);
    }
    EXPECT_TRUE(crossing);
  }
}

// A {301/150} star polygon: its edges cross into far more pieces than the
// split takes; refused with the polygon's line.
TEST(ScreenPolygons, OutlineCrossingTooOftenIsRefused) {
  std::string v = "vertices = [", in = "intensities = [";
  for (int k = 0; k < 301; ++k) {
    const double a = 2 * std::numbers::pi * (150 * k % 301) / 301;
    v += (k ? "," : "") + std::string("[") + std::to_string(100 + 90 * std::cos(a)) + "," + std::to_string(100 + 90 * std::sin(a)) + ",0]";
    in += (k ? "," : "") + std::string("[0,0,0]");
  }
  expect_scene_error("[output]\nwidth = 10\n\n[[polygon]]\n" + v + "]\n" + in + "]\n", 4, "more than 8192 pieces");
}

// --- primitives ----------------------------------------------------------------

namespace {
// Every face of a closed convex primitive faces away from `centre_of(face)`.
void expect_outward(const mesh_desc& m, const std::function<glm::dvec3(glm::dvec3)>& centre_of) {
  for (const auto& f : m.faces) {
    glm::dvec3 c{0.0};
    for (auto v : f.vertices) c += m.vertices[v].position;
    c /= static_cast<double>(f.vertices.size());
    EXPECT_GT(glm::dot(f.normal, c - centre_of(c)), 0.0);
  }
}
}  // namespace

TEST(Primitives, SphereFaces) {
  // segments * rings faces: 2 * segments pole triangles and quads elsewhere.
  const mesh_desc m = build_mesh(make_sphere({1.0, 32, 16}), {});
  EXPECT_EQ(m.faces.size(), 512u);
  std::size_t tris = 0, quads = 0;
  for (const auto& f : m.faces) (f.vertices.size() == 3 ? tris : quads) += 1;
  EXPECT_EQ(tris, 64u);
  EXPECT_EQ(quads, 448u);
  EXPECT_EQ(m.vertices.size(), 32u * 15u + 2u);
  expect_outward(m, [](glm::dvec3) { return glm::dvec3(0); });
  // As triangles: 2 * segments * (rings - 1) = 960, never the 1024 of 32 x 16 x 2.
  EXPECT_EQ(build_mesh(make_sphere({1.0, 32, 16}), {180.0, true}).faces.size(), 960u);
  EXPECT_EQ(build_mesh(make_sphere({1.0, 24, 12}), {}).faces.size(), 288u);
  EXPECT_EQ(build_mesh(make_sphere({1.0, 3, 2}), {}).faces.size(), 6u);
}

TEST(Primitives, OtherFaceCounts) {
  const mesh_desc cube = build_mesh(make_cube({}), {});
  EXPECT_EQ(cube.faces.size(), 6u);
  expect_outward(cube, [](glm::dvec3) { return glm::dvec3(0); });

  const mesh_desc torus = build_mesh(make_torus({1.0, 0.25, 32, 16}), {});
  EXPECT_EQ(torus.faces.size(), 512u);
  for (const auto& f : torus.faces) EXPECT_EQ(f.vertices.size(), 4u);  // planar quads stay quads
  expect_outward(torus, [](glm::dvec3 c) { return glm::normalize(glm::dvec3(c.x, 0, c.z)); });

  const mesh_desc cyl = build_mesh(make_cylinder({1.0, 2.0, 24, true}), {});
  EXPECT_EQ(cyl.faces.size(), 26u);  // 24 sides + two 24-gon caps
  expect_outward(cyl, [](glm::dvec3) { return glm::dvec3(0); });
  EXPECT_EQ(build_mesh(make_cylinder({1.0, 2.0, 24, false}), {}).faces.size(), 24u);

  const mesh_desc plane = build_mesh(make_plane({2.0, 4}), {});
  EXPECT_EQ(plane.faces.size(), 16u);
  for (const auto& f : plane.faces) EXPECT_EQ(f.normal, glm::dvec3(0, 1, 0));
}

TEST(Primitives, SceneKeys) {
  scratch dir;
  const auto s = load_scene(dir.write("s.toml",
                                      "[[object]]\nprimitive = \"torus\"\nmajor_radius = 2\nminor_radius = 0.5\n"
                                      "segments = 8\nrings = 6\n"
                                      "[[object]]\nprimitive = \"cylinder\"\nradius = 0.5\nheight = 3\nsegments = 5\n"
                                      "capped = false\n"
                                      "[[object]]\nprimitive = \"plane\"\nsize = 4\nsubdivisions = 3\n"
                                      "[[object]]\nprimitive = \"cube\"\nsize = 1\ntriangulate = true\n"));
  ASSERT_EQ(s.objects.size(), 4u);
  EXPECT_EQ(s.objects[0].mesh.faces.size(), 48u);
  EXPECT_EQ(s.objects[1].mesh.faces.size(), 5u);
  EXPECT_EQ(s.objects[2].mesh.faces.size(), 9u);
  EXPECT_EQ(s.objects[3].mesh.faces.size(), 12u);
  for (const auto& v : s.objects[3].mesh.vertices) EXPECT_EQ(std::abs(v.position.x), 0.5);
}

// Seen reviewing the OBJ scan for fuzz/fuzz_obj (which reproduces it): the
// most negative long as an index was negated
// (signed overflow) before the range check.
TEST(ObjErrors, MostNegativeIndexIsOutOfRange) {
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -9223372036854775808\n", 4, "refers before the first");
  expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//-9223372036854775808\n", 5,
                   "refers before the first");
}
