// The precomputed linear response map of the DMP rollout (see hndp/dmp.h).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "hndp/dmp.h"

namespace hndp {

const char* DmpSettingsError(const DmpSettings& s) noexcept {
  // The ceilings (docs/DMP.md) keep a typed number from meaning hours of work
  // or a rollout that overflows to NaN.
  if (s.dof < 1 || s.dof > kMaxDmpDof) return "DMP settings: dof must be in [1, 64]";
  if (s.n_basis < 2) return "DMP settings: n_basis must be >= 2 (basis centres c_i use N-1)";
  if (s.n_basis > kMaxDmpBasis) return "DMP settings: n_basis must be in [2, 1000]";
  if (s.points < 1 || s.points > kMaxDmpPoints)
    return "DMP settings: points (T) must be in [1, 100000]";
  if (s.substeps_per_point < 1) return "DMP settings: substeps_per_point (l) must be >= 1";
  if (static_cast<long long>(s.points) * s.substeps_per_point > kMaxDmpSubsteps)
    return "DMP settings: points * substeps_per_point must be in [1, 1000000]";
  if (!(std::isfinite(s.a_x) && s.a_x > 0 && s.a_x <= 1000))
    return "DMP settings: a_x must be in (0, 1000]";
  if (!(std::isfinite(s.a_z) && s.a_z > 0 && s.a_z <= 10000))
    return "DMP settings: a_z must be in (0, 10000]";
  if (!(std::isfinite(s.tau) && s.tau >= kMinDmpTau && s.tau <= kMaxDmpTau))
    return "DMP settings: tau must be in [0.001, 1000]";
  if (s.forcing != ForcingMode::kScaled && s.forcing != ForcingMode::kUnscaled)
    return "DMP settings: forcing must be scaled or unscaled";
  return nullptr;
}

namespace {

// Output lanes computed together: one 8-wide chunk of DoFs per row. The
// fixed-size inner loops compile to SIMD multiply-adds.
constexpr int kChunk = 8;

// out[r][d] = sum_k Rb[r][k] * P[k][d] for r < T, d < D. P is K x lanes.
template <typename S>
void Product(const S* __restrict Rb, int T, int K, const S* __restrict P, int lanes, int D,
             S* __restrict out) {
  const long total = static_cast<long>(T) * D;
  for (int r = 0; r < T; ++r) {
    const S* row = Rb + static_cast<long>(r) * K;
    S* o = out + static_cast<long>(r) * D;
    for (int c = 0; c < lanes; c += kChunk) {
      S acc[kChunk] = {};
      for (int k = 0; k < K; ++k) {
        const S a = row[k];
        const S* p = P + k * lanes + c;
        for (int i = 0; i < kChunk; ++i) acc[i] += a * p[i];
      }
      const long at = static_cast<long>(r) * D + c;
      if (at + kChunk <= total) {
        // Full-width store; lanes past D spill into the next row, which is
        // written after this one.
        for (int i = 0; i < kChunk; ++i) o[c + i] = acc[i];
      } else {
        for (int i = 0; i < D - c; ++i) o[c + i] = acc[i];
      }
    }
  }
}

// G[k][d] += sum_r Rb[r][k] * dL[r][d]. G is K x lanes.
template <typename S>
void TransposedProduct(const S* __restrict Rb, int T, int K, const S* __restrict dL, int D,
                       int lanes, S* __restrict G) {
  S g[kChunk];
  for (int r = 0; r < T; ++r) {
    const S* row = Rb + static_cast<long>(r) * K;
    const S* e = dL + static_cast<long>(r) * D;
    for (int c = 0; c < lanes; c += kChunk) {
      const int n = std::min(kChunk, D - c);
      for (int i = 0; i < kChunk; ++i) g[i] = i < n ? e[c + i] : S(0);
      for (int k = 0; k < K; ++k) {
        const S a = row[k];
        S* gk = G + k * lanes + c;
        for (int i = 0; i < kChunk; ++i) gk[i] += a * g[i];
      }
    }
  }
}

}  // namespace

template <typename Scalar>
DmpResponseMap<Scalar>::DmpResponseMap(const DmpSettings& s) {
  if (const char* e = DmpSettingsError(s)) throw std::invalid_argument(e);
  const int T = s.points, N = s.n_basis, K = N + 3;
  // Columns by integrating a single DoF with unit inputs, in double. Scaling is
  // applied by the caller's parameters, so the map is built unscaled.
  DmpSettings one = s;
  one.dof = 1;
  std::vector<double> R(static_cast<size_t>(3) * T * K);
  std::vector<double> phi(N), u(N), y(T), dy(T), ddy(T);
  for (int k = 0; k < K; ++k) {
    std::fill(u.begin(), u.end(), 0.0);
    double g = 0, y0 = 0, dy0 = 0;
    if (k < N) u[k] = 1;
    if (k == N) g = 1;
    if (k == N + 1) y0 = 1;
    if (k == N + 2) dy0 = 1;
    dmp_detail::IntegrateDof<double>(one, u.data(), g, y0, dy0, 1, phi.data(), y.data(), dy.data(),
                                     ddy.data());
    for (int j = 0; j < T; ++j) {
      R[(0 * T + j) * K + k] = y[j];
      R[(1 * T + j) * K + k] = dy[j];
      R[(2 * T + j) * K + k] = ddy[j];
    }
  }
  s_ = s;
  lanes_ = (s.dof + kChunk - 1) / kChunk * kChunk;
  R_.assign(R.begin(), R.end());
  work_.assign(static_cast<size_t>(K) * lanes_, Scalar(0));
}

template <typename Scalar>
void DmpResponseMap<Scalar>::Rollout(const Scalar* w, const Scalar* goal, const Scalar* y0,
                                     const Scalar* dy0, Scalar* y, Scalar* dy,
                                     Scalar* ddy) noexcept {
  const int T = s_.points, N = s_.n_basis, K = N + 3, D = s_.dof, L = lanes_;
  Scalar* P = work_.data();  // K x L, lanes >= D stay zero
  for (int d = 0; d < D; ++d) {
    const Scalar scale = s_.forcing == ForcingMode::kScaled ? goal[d] - y0[d] : Scalar(1);
    for (int i = 0; i < N; ++i) P[i * L + d] = w[d * N + i] * scale;
    P[N * L + d] = goal[d];
    P[(N + 1) * L + d] = y0[d];
    P[(N + 2) * L + d] = dy0[d];
  }
  Scalar* outs[3] = {y, dy, ddy};
  for (int b = 0; b < 3; ++b) {
    if (outs[b]) Product(R_.data() + static_cast<long>(b) * T * K, T, K, P, L, D, outs[b]);
  }
}

template <typename Scalar>
void DmpResponseMap<Scalar>::Backward(const Scalar* dL_dy, const Scalar* dL_ddy,
                                      const Scalar* dL_dddy, const Scalar* w, const Scalar* goal,
                                      const Scalar* y0, Scalar* dL_dw, Scalar* dL_dgoal,
                                      Scalar* dL_dy0, Scalar* dL_ddy0) noexcept {
  const int T = s_.points, N = s_.n_basis, K = N + 3, D = s_.dof, L = lanes_;
  Scalar* G = work_.data();  // K x L: dL/dp
  std::fill(work_.begin(), work_.end(), Scalar(0));
  const Scalar* in[3] = {dL_dy, dL_ddy, dL_dddy};
  for (int b = 0; b < 3; ++b) {
    if (in[b]) TransposedProduct(R_.data() + static_cast<long>(b) * T * K, T, K, in[b], D, L, G);
  }
  const bool scaled = s_.forcing == ForcingMode::kScaled;
  for (int d = 0; d < D; ++d) {
    const Scalar scale = scaled ? goal[d] - y0[d] : Scalar(1);
    Scalar gw = 0;  // sum_i dL/du_i * w_i = dL/d(scale)
    for (int i = 0; i < N; ++i) {
      const Scalar gu = G[i * L + d];
      if (dL_dw) dL_dw[d * N + i] = gu * scale;
      gw += gu * w[d * N + i];
    }
    if (!scaled) gw = 0;
    if (dL_dgoal) dL_dgoal[d] = G[N * L + d] + gw;
    if (dL_dy0) dL_dy0[d] = G[(N + 1) * L + d] - gw;
    if (dL_ddy0) dL_ddy0[d] = G[(N + 2) * L + d];
  }
}

template class DmpResponseMap<float>;
template class DmpResponseMap<double>;

}  // namespace hndp
