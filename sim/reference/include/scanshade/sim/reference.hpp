// The double-precision references the fixed-point core is measured against.
//
// Both references read the core's snapped screen geometry of the same frame
// (frame_renderer::last_geometry(): the polygon records with their 1/16 px
// vertices, raw depths and sources) so that coverage can be compared
// exactly, and compute every value directly in double precision from the
// scene_desc: no incremental stepping, no fixed point (but for the 16-bit
// depths of the depth test, see Depth).
//
// - Coverage: an independent implementation of the fill rule. Pixel (i, j) is
//   sampled at (16 i + 8, 16 j + 8) in 1/16 px and is covered when it is
//   inside, or on a left or top edge of, the polygon; int64 edge functions on
//   the snapped vertices. A polygon that snapping made concave is cut into
//   triangles by the same ear clipping the core uses.
// - Facing: decided from the snapped winding and the sign of the object's
//   scale determinant (docs/scene-format.md, Conventions), not read from
//   the record's back-face flag.
// - Depth: the raw depth interpolated the classic way; the depth test itself
//   uses the core's 16-bit depth of each polygon at each pixel (the core's
//   raster code run on the polygon alone), so that every tie and every
//   decision between surfaces less than one 16-bit step apart is the core's,
//   and depth_max_err measures how far those depths are from the reference's
//   own. Nearer wins, ties keep the first drawn, and the draw order is the
//   core's: front faces first, then back faces, each in record order.
// - same_model: the shading model of each polygon evaluated exactly. Flat:
//   the illumination model at the face centroid with the face normal.
//   Gouraud: the model per vertex, interpolated the classic way (values at the
//   two edge crossings of the scan line interpolated along their edges, then
//   linearly between the crossings: planar interpolation for triangles).
//   Phong: normals interpolated the same way, normalised per pixel, the model
//   per pixel.
// - ideal: per-pixel normalised interpolated normals and the model per pixel
//   for every mode (flat faces use their vertex normals): the shading
//   model's own error. Unlit screen polygons have no model: their ideal is
//   their interpolated intensities.
//
// Intensities are 8-bit per channel as unrounded doubles (0..255).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scanshade/sim/frame_image.hpp"
#include "scanshade/sim/frame_renderer.hpp"
#include "scanshade/sim/scene_desc.hpp"

namespace scanshade::sim {

struct reference_frame {
  int width = 0, height = 0;
  std::vector<double> same_model;    // 3 a pixel, background where not covered
  std::vector<double> ideal;         // 3 a pixel, background where not covered
  std::vector<std::uint8_t> covered; // 1 a pixel: 1 covered by some polygon
  // Largest |16-bit depth the core gives a polygon at a pixel - this
  // reference's double depth there / 65536| over the pixels it covers (LSB of
  // the depth buffer; the rounding alone makes up to 0.5).
  double depth_max_err = 0.0;
};

// Renders both references of the frame whose geometry `geo` holds. `scene`
// must be the scene_desc the renderer was built from (same shading overrides)
// and `frame` the frame number that was rendered.
reference_frame render_reference(const scene_desc& scene, const frame_geometry_view& geo, std::uint64_t frame);

// The illumination model of the scene format in double precision, for one
// unit eye-space normal n at eye-space position p; lights already in eye
// space. Exposed for tests.
struct eye_light {
  bool point = false;
  glm::dvec3 l{0.0, 0.0, 1.0};    // directional: unit vector towards the light
  glm::dvec3 position{0.0};       // point: eye-space position
  glm::dvec3 intensity{1.0};
  glm::dvec3 attenuation{1.0, 0.0, 0.0};
};
glm::dvec3 illuminate_double(const material_desc& m, const glm::dvec3& ambient, const std::vector<eye_light>& lights,
                             bool local_viewer, const glm::dvec3& n, const glm::dvec3& p);

// Errors of an 8-bit core image against a reference, in 8-bit LSB.
//
// Definitions: the error of a channel is |core - reference| with the
// reference unrounded. max_abs_err and rmse run over the three channels of
// every pixel that both renderers cover (pixels neither covers show the
// background in both and are left out; pixels only one covers are counted in
// coverage_mismatch instead, as their "error" is the shade against the
// background). rmse = sqrt(sum err^2 / (3 * compared_pixels)). psnr_db =
// 20 log10(255 / rmse) (infinite, written as null in JSON, when rmse is 0).
struct error_stats {
  double max_abs_err = 0.0;
  double mean_abs_err = 0.0;  // sum err / (3 * compared_pixels)
  double rmse = 0.0;
  double psnr_db = 0.0;
  std::uint64_t coverage_mismatch = 0;
  std::uint64_t compared_pixels = 0;
};

error_stats compare_images(const rgb_image& core, const std::vector<std::uint8_t>& core_covered,
                           const std::vector<double>& reference, const std::vector<std::uint8_t>& reference_covered);

// Which pixels the core covered: the frame rendered a second time with
// another background (a covered pixel shows the same shade in both renders,
// an uncovered one the two different backgrounds). `first` is the frame as
// rendered with the scene's own background.
std::vector<std::uint8_t> core_coverage(const scene_desc& scene, const render_options& options, std::uint64_t frame,
                                        const rgb_image& first);

// Everything a comparison needs, for one scene (shading already overridden),
// numeric configuration and frame. The core image is rendered in rgb888: the
// references are compared with the renderer's own 8-bit intensities, before
// any packing to RGB565.
struct reference_comparison {
  rgb_image core;                       // rgb888
  std::vector<std::uint8_t> core_covered;
  reference_frame reference;
  error_stats same_model;               // core vs same-model reference
  error_stats model;                    // core vs ideal (per-pixel Phong)
};
reference_comparison compare_with_reference(const scene_desc& scene, const numeric_config& numeric, std::uint64_t frame,
                                            int band_lines = 0);

// A heat map of the per-pixel maximum channel error (core vs same-model
// reference), with a colour scale bar labelled in LSB on the right. Pixels
// covered by only one renderer are magenta, pixels covered by neither dark
// grey.
rgb_image error_map_image(const reference_comparison& c);

}  // namespace scanshade::sim
