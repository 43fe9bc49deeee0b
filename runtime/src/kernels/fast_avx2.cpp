// Fast kernels for x86-64 AVX2 + FMA (compiled with -mavx2 -mfma).
#define HNDP_KERNELS_ISA ::hndp::kernels::Isa::kAvx2
#define HNDP_KERNELS_TABLE Avx2Kernels
#define HNDP_CONV_PIXELS_1 6  // 6 x 2 ymm accumulators of 16
#define HNDP_CONV_PIXELS_2 3
#include "kernels/fast_impl.h"
