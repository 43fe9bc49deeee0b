// Fast kernels for x86-64 AVX-512F (compiled with -mavx512f -mavx2 -mfma).
#define HNDP_KERNELS_ISA ::hndp::kernels::Isa::kAvx512
#define HNDP_KERNELS_TABLE Avx512Kernels
#define HNDP_CONV_PIXELS_1 14  // 14 zmm accumulators of 32
#define HNDP_CONV_PIXELS_2 14  // 28 zmm accumulators of 32
#include "kernels/fast_impl.h"
