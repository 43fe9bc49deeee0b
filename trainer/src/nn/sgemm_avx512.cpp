// The packed SGEMM for AVX-512F (this file is compiled with -mavx512f -mfma).
#if defined(__x86_64__)
#define HNDP_SGEMM_NS avx512
#define HNDP_SGEMM_VBYTES 64
#define HNDP_SGEMM_MR 8
#define HNDP_SGEMM_NR 32
#include "sgemm_kernel.inc"
#endif
