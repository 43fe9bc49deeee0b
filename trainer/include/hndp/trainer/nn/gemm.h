// Dense matrix product used by every trainer layer (convolutions via
// im2col, dense layers). Row-major, BLAS-like, no aliasing between c and a/b.
#ifndef HNDP_TRAINER_NN_GEMM_H_
#define HNDP_TRAINER_NN_GEMM_H_

namespace hndp::trainer::nn {

enum class Op { kNone, kTranspose };

// c[m x n] = alpha * op(a) * op(b) + beta * c, all row-major with leading
// dimensions lda/ldb/ldc. op(a) is m x k, op(b) is k x n. beta == 0 ignores the
// old contents of c (NaNs included). Single-threaded: the trainer
// parallelises over the samples of a minibatch instead, so that results do
// not depend on the number of threads.
// float runs on a packed AVX-512 or AVX2+FMA kernel when the CPU has one
// (chosen once at start-up), else on Eigen; double always on Eigen.
template <typename S>
void Gemm(Op op_a, Op op_b, int m, int n, int k, S alpha, const S* a, int lda, const S* b, int ldb,
          S beta, S* c, int ldc);

// "avx512", "avx2" or "eigen": what Gemm<float> uses.
const char* GemmKernelName();
// Tests and benches: run Gemm<float> on kernel `name` ("avx512", "avx2",
// "eigen"; "" = the best this CPU has). Returns false, changing nothing, for
// a kernel this CPU or build cannot run. Not thread-safe; call before
// training starts.
bool UseGemmKernel(const char* name);

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_GEMM_H_
