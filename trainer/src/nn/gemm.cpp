#include "hndp/trainer/nn/gemm.h"

#include <Eigen/Core>

namespace hndp::trainer::nn {

namespace {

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

}  // namespace

template <typename S>
void Gemm(Op op_a, Op op_b, int m, int n, int k, S alpha, const S* a, int lda, const S* b, int ldb,
          S beta, S* c, int ldc) {
  if (m <= 0 || n <= 0) return;
  RowMapMut<S> cm(c, m, n, Eigen::OuterStride<>(ldc));
  if (k <= 0) {
    if (beta == S(0))
      cm.setZero();
    else
      cm *= beta;
    return;
  }
  // Stored shapes: a is m x k (or k x m when transposed), b is k x n (or n x k).
  const bool ta = op_a == Op::kTranspose, tb = op_b == Op::kTranspose;
  RowMap<S> am(a, ta ? k : m, ta ? m : k, Eigen::OuterStride<>(lda));
  RowMap<S> bm(b, tb ? n : k, tb ? k : n, Eigen::OuterStride<>(ldb));
  if (!ta && !tb) Accumulate(am, bm, alpha, beta, cm);
  if (!ta && tb) Accumulate(am, bm.transpose(), alpha, beta, cm);
  if (ta && !tb) Accumulate(am.transpose(), bm, alpha, beta, cm);
  if (ta && tb) Accumulate(am.transpose(), bm.transpose(), alpha, beta, cm);
}

template void Gemm<float>(Op, Op, int, int, int, float, const float*, int, const float*, int, float,
                          float*, int);
template void Gemm<double>(Op, Op, int, int, int, double, const double*, int, const double*, int,
                           double, double*, int);

}  // namespace hndp::trainer::nn
