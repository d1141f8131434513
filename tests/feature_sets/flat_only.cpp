#define SCANSHADE_KERNEL_SET flat_only
#include "feature_kernels.inc"
