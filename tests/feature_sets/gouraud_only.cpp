#define SCANSHADE_KERNEL_SET gouraud_only
#include "feature_kernels.inc"
