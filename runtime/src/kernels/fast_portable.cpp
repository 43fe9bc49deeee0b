// Fast kernels for any CPU (baseline flags: SSE2 on x86-64, NEON on aarch64).
#define HNDP_KERNELS_ISA ::hndp::kernels::Isa::kPortable
#define HNDP_KERNELS_TABLE PortableKernels
#if defined(__aarch64__)
#define HNDP_CONV_PIXELS_1 6  // 6 x 4 q-register accumulators of 32
#define HNDP_CONV_PIXELS_2 3
#else
#define HNDP_CONV_PIXELS_1 3  // 3 x 4 xmm accumulators of 16
#define HNDP_CONV_PIXELS_2 1
#endif
#include "kernels/fast_impl.h"
