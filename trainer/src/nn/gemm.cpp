#include "hndp/trainer/nn/gemm.h"

#include <time.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace hndp::trainer::nn {

#if defined(HNDP_TRAINER_SGEMM_X86)
// sgemm_avx2.cpp / sgemm_avx512.cpp (sgemm_kernel.inc): C = (overwrite ? 0 : C) +
// alpha op(A) op(B).
namespace avx2 {
int PackASize();
int PackBSize();
void PackedBBlocks(int*, int*, int*);
void Sgemm(bool, bool, int, int, int, float, const float*, int, const float* const*, int, long,
           const float*, int, const float*, bool, float*, int, float*, float*);
}  // namespace avx2
namespace avx512 {
int PackASize();
int PackBSize();
void PackedBBlocks(int*, int*, int*);
void Sgemm(bool, bool, int, int, int, float, const float*, int, const float* const*, int, long,
           const float*, int, const float*, bool, float*, int, float*, float*);
}  // namespace avx512
#endif

namespace {

enum class Kernel { kEigen, kAvx2, kAvx512 };

Kernel Detect() {
#if defined(HNDP_TRAINER_SGEMM_X86)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return Kernel::kAvx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return Kernel::kAvx2;
#endif
  return Kernel::kEigen;
}

const Kernel kBest = Detect();
bool g_forced = false;  // UseGemmKernel named one
Kernel g_forced_kernel = kBest;

template <typename S>
using RowMap = Eigen::Map<const Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>,
                          0, Eigen::OuterStride<>>;
template <typename S>
using RowMapMut = Eigen::Map<Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0,
                             Eigen::OuterStride<>>;

template <typename S, typename A, typename B>
void Accumulate(const A& a, const B& b, S alpha, S beta, RowMapMut<S>& c) {
  if (beta == S(0)) {
    c.noalias() = alpha * (a * b);
  } else {
    if (beta != S(1)) c *= beta;
    c.noalias() += alpha * (a * b);
  }
}

template <typename S>
void EigenGemm(Op op_a, Op op_b, int m, int n, int k, S alpha, const S* a, int lda, const S* b,
               int ldb, S beta, S* c, int ldc) {
  RowMapMut<S> cm(c, m, n, Eigen::OuterStride<>(ldc));
  // Stored shapes: a is m x k (or k x m when transposed), b is k x n (or n x k).
  const bool ta = op_a == Op::kTranspose, tb = op_b == Op::kTranspose;
  RowMap<S> am(a, ta ? k : m, ta ? m : k, Eigen::OuterStride<>(lda));
  RowMap<S> bm(b, tb ? n : k, tb ? k : n, Eigen::OuterStride<>(ldb));
  if (!ta && !tb) Accumulate(am, bm, alpha, beta, cm);
  if (!ta && tb) Accumulate(am, bm.transpose(), alpha, beta, cm);
  if (ta && !tb) Accumulate(am.transpose(), bm, alpha, beta, cm);
  if (ta && tb) Accumulate(am.transpose(), bm.transpose(), alpha, beta, cm);
}

#if defined(HNDP_TRAINER_SGEMM_X86)
// Per-thread packing buffers, 64-byte aligned (the kernels load packed panels aligned).
struct PackBuffers {
  struct Free {
    void operator()(float* p) const { std::free(p); }
  };
  std::unique_ptr<float, Free> a, b;
  PackBuffers(int a_size, int b_size)
      : a(static_cast<float*>(std::aligned_alloc(64, (size_t(a_size) * 4 + 63) / 64 * 64))),
        b(static_cast<float*>(std::aligned_alloc(64, (size_t(b_size) * 4 + 63) / 64 * 64))) {}
};
#endif

#if defined(HNDP_TRAINER_SGEMM_X86)
// The packed kernel on op(a) or `a_runs`, and op(b) or `packed_b` already in its layout.
void PackedSgemm(Kernel kernel, bool ta, bool tb, int m, int n, int k, float alpha, const float* a,
                 int lda, const GemmRunRowsA* a_runs, const float* b, int ldb,
                 const float* packed_b, float beta, float* c, int ldc) {
  // beta 0: the kernel stores its first k block instead of zeroing C first.
  const bool overwrite = beta == 0.0f;
  if (!overwrite && beta != 1.0f) {
    RowMapMut<float> cm(c, m, n, Eigen::OuterStride<>(ldc));
    cm *= beta;
  }
  const GemmRunRowsA runs = a_runs ? *a_runs : GemmRunRowsA{};  // rows null: a is plain
  if (kernel == Kernel::kAvx512) {
    thread_local PackBuffers buf(avx512::PackASize(), avx512::PackBSize());
    avx512::Sgemm(ta, tb, m, n, k, alpha, a, lda, runs.rows, runs.run, runs.run_stride, b, ldb,
                  packed_b, overwrite, c, ldc, buf.a.get(), buf.b.get());
  } else {
    thread_local PackBuffers buf(avx2::PackASize(), avx2::PackBSize());
    avx2::Sgemm(ta, tb, m, n, k, alpha, a, lda, runs.rows, runs.run, runs.run_stride, b, ldb,
                packed_b, overwrite, c, ldc, buf.a.get(), buf.b.get());
  }
}
#endif

#if defined(HNDP_TRAINER_SGEMM_X86)
double ThreadSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Thread CPU seconds of the fastest of 5 products of one cache block
// (96 x 256 rows of A against 256 x 512 of B) with `kernel`.
double TimeKernel(Kernel kernel, const float* a, const float* b, float* c) {
  double best = 1e9;
  for (int i = 0; i < 6; ++i) {
    const double t0 = ThreadSeconds();
    PackedSgemm(kernel, false, false, 96, 512, 256, 1.0f, a, 256, nullptr, b, 512, nullptr, 0.0f, c,
                512);
    const double t = ThreadSeconds() - t0;
    if (i > 0 && t < best) best = t;  // the first one warms caches and buffers
  }
  return best;
}
#endif

// AVX-512 unless the AVX2 kernel is measured faster on this CPU: some CPUs
// split 512-bit operations in two or lower their clock for them. Both give
// the same bits (Gemm.PackedKernelsGiveTheSameBits), so the choice changes the
// speed, never a trained model. A few ms, once, at the first float product.
Kernel Measured() {
#if defined(HNDP_TRAINER_SGEMM_X86)
  if (kBest != Kernel::kAvx512) return kBest;
  std::vector<float> a(96 * 256), b(256 * 512), c(96 * 512);
  for (size_t i = 0; i < a.size(); ++i) a[i] = float(i % 7) * 0.25f - 0.5f;
  for (size_t i = 0; i < b.size(); ++i) b[i] = float(i % 5) * 0.25f - 0.5f;
  const double wide = TimeKernel(Kernel::kAvx512, a.data(), b.data(), c.data());
  const double narrow = TimeKernel(Kernel::kAvx2, a.data(), b.data(), c.data());
  return narrow < 0.95 * wide ? Kernel::kAvx2 : Kernel::kAvx512;
#else
  return kBest;
#endif
}

// The kernel in use: the one UseGemmKernel named, else HNDP_GEMM_KERNEL
// (avx512, avx2, eigen; for benchmarks and reproducing a CPU's choice), else
// the measured one.
Kernel Current() {
  if (g_forced) return g_forced_kernel;
  static const Kernel chosen = [] {
    const char* env = std::getenv("HNDP_GEMM_KERNEL");
    const std::string name = env ? env : "";
    if (name == "eigen") return Kernel::kEigen;
    if (name == "avx2" && kBest != Kernel::kEigen) return Kernel::kAvx2;
    if (name == "avx512" && kBest == Kernel::kAvx512) return Kernel::kAvx512;
    return Measured();
  }();
  return chosen;
}

}  // namespace

const char* GemmKernelName() {
  switch (Current()) {
    case Kernel::kAvx512:
      return "avx512";
    case Kernel::kAvx2:
      return "avx2";
    case Kernel::kEigen:
      return "eigen";
  }
  return "?";
}

bool UseGemmKernel(const char* name) {
  const std::string n = name ? name : "";
  Kernel k = kBest;
  if (n == "eigen") {
    k = Kernel::kEigen;
  } else if (n == "avx2") {
    if (kBest == Kernel::kEigen) return false;  // AVX-512 CPUs have AVX2 + FMA
    k = Kernel::kAvx2;
  } else if (n == "avx512") {
    if (kBest != Kernel::kAvx512) return false;
    k = Kernel::kAvx512;
  } else if (!n.empty()) {
    return false;
  }
  g_forced = !n.empty();
  g_forced_kernel = k;
  return true;
}

template <typename S>
void Gemm(Op op_a, Op op_b, int m, int n, int k, S alpha, const S* a, int lda, const S* b, int ldb,
          S beta, S* c, int ldc) {
  if (m <= 0 || n <= 0) return;
  if (k <= 0 || alpha == S(0) || std::is_same_v<S, double> || Current() == Kernel::kEigen) {
    if (k <= 0) {
      RowMapMut<S> cm(c, m, n, Eigen::OuterStride<>(ldc));
      if (beta == S(0))
        cm.setZero();
      else
        cm *= beta;
      return;
    }
    EigenGemm(op_a, op_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
    return;
  }
#if defined(HNDP_TRAINER_SGEMM_X86)
  if constexpr (std::is_same_v<S, float>) {
    PackedSgemm(Current(), op_a == Op::kTranspose, op_b == Op::kTranspose, m, n, k, alpha, a, lda,
                nullptr, b, ldb, nullptr, beta, c, ldc);
  }
#endif
}

GemmPackedBLayout PackedBLayout() {
  GemmPackedBLayout l;
#if defined(HNDP_TRAINER_SGEMM_X86)
  const Kernel k = Current();
  if (k == Kernel::kAvx512) avx512::PackedBBlocks(&l.kc, &l.nc, &l.nr);
  if (k == Kernel::kAvx2) avx2::PackedBBlocks(&l.kc, &l.nc, &l.nr);
#endif
  return l;
}

size_t GemmPackedBLayout::Size(int k, int n) const {
  const int full = n / nc * nc, rest = n - full;
  return (size_t(full) + size_t((rest + nr - 1) / nr * nr)) * size_t(k);
}

size_t GemmPackedBLayout::Index(int k, int n, int p, int j) const {
  const int jc = j / nc * nc, pc = p / kc * kc;
  const int ncp = (std::min(nc, n - jc) + nr - 1) / nr * nr, kcb = std::min(kc, k - pc);
  const int jr = (j - jc) / nr * nr;
  return size_t(jc) * k + size_t(pc) * ncp + size_t(jr) * kcb + size_t(p - pc) * nr + (j - jc - jr);
}

void GemmPackedB(Op op_a, int m, int n, int k, float alpha, const float* a, int lda,
                 const float* packed_b, float beta, float* c, int ldc) {
  if (m <= 0 || n <= 0 || k <= 0)
    return Gemm<float>(op_a, Op::kNone, m, n, 0, alpha, a, lda, packed_b, n, beta, c, ldc);
#if defined(HNDP_TRAINER_SGEMM_X86)
  PackedSgemm(Current(), op_a == Op::kTranspose, false, m, n, k, alpha, a, lda, nullptr, nullptr, 0,
              packed_b, beta, c, ldc);
#else
  (void)op_a, (void)alpha, (void)lda, (void)packed_b, (void)beta, (void)ldc;
#endif
}

void GemmRunRows(const GemmRunRowsA& a, Op op_b, int m, int n, int k, float alpha, const float* b,
                 int ldb, float beta, float* c, int ldc) {
  if (m <= 0 || n <= 0 || k <= 0)
    return Gemm<float>(Op::kNone, op_b, m, n, 0, alpha, nullptr, k, b, ldb, beta, c, ldc);
#if defined(HNDP_TRAINER_SGEMM_X86)
  PackedSgemm(Current(), false, op_b == Op::kTranspose, m, n, k, alpha, nullptr, 0, &a, b, ldb,
              nullptr, beta, c, ldc);
#else
  (void)a, (void)op_b, (void)alpha, (void)b, (void)ldb, (void)beta, (void)ldc;
#endif
}

template void Gemm<float>(Op, Op, int, int, int, float, const float*, int, const float*, int, float,
                          float*, int);
template void Gemm<double>(Op, Op, int, int, int, double, const double*, int, const double*, int,
                           double, double*, int);

}  // namespace hndp::trainer::nn
