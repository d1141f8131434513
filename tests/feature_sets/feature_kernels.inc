// The frame functions of one feature set (SCANSHADE_KERNEL_SET), explicitly
// instantiated, with every kernel kept out of line (SCANSHADE_KERNEL) so that
// the object's symbols name the kernels this set compiles. Included by
// flat_only.cpp, gouraud_only.cpp, phong_blinn.cpp, flat_triangles.cpp and
// flat_triangles_no_depth.cpp; the test
// FeatureKernels.ExcludedKernelsAbsent (check_feature_kernels.cmake) reads
// their symbols with nm.
#define SCANSHADE_KERNEL [[gnu::noinline]] inline

#include "feature_sets.hpp"
#include "scanshade/core/render.hpp"

namespace scanshade::core {
template frame_geometry build_frame<feature_sets::SCANSHADE_KERNEL_SET>(const scene&, std::uint64_t, frame_memory&,
                                                                         std::uint32_t, frame_stats&);
template void render_band<feature_sets::SCANSHADE_KERNEL_SET>(const scene&, frame_memory&, frame_geometry&,
                                                               std::uint32_t, const band_target&, frame_stats&);
}  // namespace scanshade::core
