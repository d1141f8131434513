#define SCANSHADE_KERNEL_SET phong_blinn
#include "feature_kernels.inc"
