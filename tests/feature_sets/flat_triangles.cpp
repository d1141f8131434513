#define SCANSHADE_KERNEL_SET flat_triangles
#include "feature_kernels.inc"
