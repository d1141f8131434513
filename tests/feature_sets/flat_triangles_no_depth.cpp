#define SCANSHADE_KERNEL_SET flat_triangles_no_depth
#include "feature_kernels.inc"
