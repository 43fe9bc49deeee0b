// The packed SGEMM for AVX2 + FMA (this file is compiled with -mavx2 -mfma).
#if defined(__x86_64__)
#define HNDP_SGEMM_NS avx2
#define HNDP_SGEMM_VBYTES 32
#define HNDP_SGEMM_MR 6
#define HNDP_SGEMM_NR 16
#include "sgemm_kernel.inc"
#endif
