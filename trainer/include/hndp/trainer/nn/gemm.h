// Dense matrix product used by every trainer layer (convolutions via
// im2col, dense layers). Row-major, BLAS-like, no aliasing between c and a/b.
#ifndef HNDP_TRAINER_NN_GEMM_H_
#define HNDP_TRAINER_NN_GEMM_H_

#include <cstddef>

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

// A right-hand operand its producer writes straight into the packed layout of
// the Gemm<float> kernel (a convolution's im2col block for the weight
// gradient), which saves the kernel's own copy of it. Blocks of kc rows x nc
// columns, each in panels of nr columns stored row by row.
struct GemmPackedBLayout {
  int kc = 0, nc = 0, nr = 0;  // nr: a power of two; 0: the kernel packs nothing (Eigen)
  // Floats a k x n operand takes, and where its element (p, j) goes; the nr
  // - j % nr elements from (p, j) along the row are contiguous.
  size_t Size(int k, int n) const;
  size_t Index(int k, int n, int p, int j) const;
};
GemmPackedBLayout PackedBLayout();  // of the current kernel
// c[m x n] = alpha * op(a) * B + beta * c, B (k x n) written in PackedBLayout()
// (its padding columns may hold anything), 64-byte aligned; the same bits as
// Gemm with B plain. Only when PackedBLayout().nr > 0.
void GemmPackedB(Op op_a, int m, int n, int k, float alpha, const float* a, int lda,
                 const float* packed_b, float beta, float* c, int ldc);

// A left-hand operand whose row i is runs of `run` floats `run_stride` apart
// from rows[i]: A(i, p) = rows[i][p / run * run_stride + p % run]. An
// unpadded convolution's im2col block is one (a patch row is `kernel` runs of
// kernel * in_c values, one image row apart), so it is packed straight from
// the image instead of copied out first.
struct GemmRunRowsA {
  const float* const* rows = nullptr;
  int run = 1;
  long run_stride = 0;
};
// c[m x n] = alpha * A * op(b) + beta * c, A (m x k) as above; the same bits as
// Gemm with A written out. Only when PackedBLayout().nr > 0 (a packing kernel).
void GemmRunRows(const GemmRunRowsA& a, Op op_b, int m, int n, int k, float alpha, const float* b,
                 int ldb, float beta, float* c, int ldc);

// "avx512", "avx2" or "eigen": what Gemm<float> uses. On a CPU with both
// packed kernels, the faster one in a short measurement at the first float
// product (they give the same bits, so only the speed depends on it).
const char* GemmKernelName();
// Tests and benches: run Gemm<float> on kernel `name` ("avx512", "avx2",
// "eigen"; "" = the measured choice above). Returns false, changing nothing, for
// a kernel this CPU or build cannot run. Not thread-safe; call before
// training starts.
bool UseGemmKernel(const char* name);

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_GEMM_H_
