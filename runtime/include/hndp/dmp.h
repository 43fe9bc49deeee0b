// Discrete Dynamic Movement Primitives with the NDP conventions (docs/DMP.md,
// "Conventions"). Per DoF, explicit Euler, S = points * substeps_per_point
// sub-steps of dt = tau / S, each in this order:
//   x <- x + (-a_x x / tau) dt                     (phase, x0 = 1)
//   f  = (sum_i psi_i(x) w_i / sum_i psi_i(x)) * x * s,  s = g - y0 (kScaled) | 1 (kUnscaled)
//   dz = a_z (a_z/4 (g - y) - z) + f               (from the old y, z)
//   y <- y + (z / tau) dt;   z <- z + (dz / tau) dt;     z0 = dy0 * tau
// with psi_i(x) = exp(-h_i (x - c_i)^2), c_i = exp(-a_x i / (N-1)), h_i = N^1.5 / c_i / a_x.
//
// Outputs at point j = 1..T (the state after j*l sub-steps), all at that same
// instant and in DMP time (t in [0, tau] over the T points):
//   y[j]   = y                                       position
//   dy[j]  = z / tau                                 velocity dy/dt
//   ddy[j] = (a_z (a_z/4 (g - y) - z) + f(x)) / tau^2  acceleration: the ODE's
//            right-hand side at (x, y, z) of point j (not the Euler increment
//            of the next sub-step, whose forcing is taken at the next phase).
// Physical derivatives at control period P: multiply dy by k = DmpTimeScale(s, P)
// and ddy by k^2.
//
// Arrays are row-major: w [dof][n_basis], goal/y0/dy0 [dof], y/dy/ddy [points][dof].
// C++17, no dependencies beyond the standard library.
#ifndef HNDP_DMP_H_
#define HNDP_DMP_H_

#include <cmath>
#include <stdexcept>
#include <vector>

namespace hndp {

enum class ForcingMode {
  kScaled,    // f multiplied by (g - y0): paper Eq. 2, the NDP reference
  kUnscaled,  // no (g - y0) factor: shapes joints that start and end at the same angle
};

struct DmpSettings {
  int dof = 0;
  int n_basis = 0;
  int points = 0;              // T output points
  int substeps_per_point = 1;  // l Euler sub-steps per output point
  double a_x = 1, a_z = 25, tau = 1;
  ForcingMode forcing = ForcingMode::kScaled;
};

// Ceilings DmpSettingsError checks (docs/DMP.md, "Ceilings").
inline constexpr int kMaxDmpDof = 64;
inline constexpr int kMaxDmpBasis = 1000;
inline constexpr int kMaxDmpPoints = 100000;
inline constexpr long long kMaxDmpSubsteps = 1000000;  // points * substeps_per_point
inline constexpr double kMinDmpTau = 1e-3, kMaxDmpTau = 1e3;

// nullptr when `s` is usable, else a static one-line explanation (no allocation).
const char* DmpSettingsError(const DmpSettings& s) noexcept;

// Total Euler sub-steps S = points * substeps_per_point.
inline int DmpSubsteps(const DmpSettings& s) { return s.points * s.substeps_per_point; }

// d/dt_physical = k * d/dt_dmp when the T points are streamed every `period` s:
// k = tau / (points * period).
inline double DmpTimeScale(const DmpSettings& s, double period) {
  return s.tau / (s.points * period);
}

namespace dmp_detail {

inline double Centre(const DmpSettings& s, int i) { return std::exp(-s.a_x * i / (s.n_basis - 1)); }
inline double Width(const DmpSettings& s, int i) {
  return std::pow(static_cast<double>(s.n_basis), 1.5) / Centre(s, i) / s.a_x;
}

// Normalised, phase-gated basis at phase x: out[i] = psi_i(x) x / sum_k psi_k(x).
inline void GatedBasis(const DmpSettings& s, double x, double* out) {
  double sum = 0;
  for (int i = 0; i < s.n_basis; ++i) {
    const double c = Centre(s, i), d = x - c;
    out[i] = std::exp(-Width(s, i) * d * d);
    sum += out[i];
  }
  for (int i = 0; i < s.n_basis; ++i) out[i] = out[i] * x / sum;
}

// One DoF with pre-scaled forcing weights u (= w * s). Writes point j's values
// to y[j*stride] etc. `phi` is caller scratch of n_basis doubles.
template <typename T>
void IntegrateDof(const DmpSettings& s, const T* u, const T& g, const T& y0, const T& dy0,
                  int stride, double* phi, T* y, T* dy, T* ddy) {
  const int S = DmpSubsteps(s), l = s.substeps_per_point, N = s.n_basis;
  const double dt = s.tau / S, b_z = s.a_z / 4, tau = s.tau;
  double x = 1;
  T yy = y0, z = dy0 * tau;
  for (int k = 1; k <= S; ++k) {
    x = x + (-s.a_x * x / tau) * dt;
    GatedBasis(s, x, phi);
    T f = T(0);
    for (int i = 0; i < N; ++i) f += phi[i] * u[i];
    const T dz = s.a_z * (b_z * (g - yy) - z) + f;
    yy = yy + (z / tau) * dt;
    z = z + (dz / tau) * dt;
    if (k % l == 0) {
      const int j = k / l - 1;
      if (y) y[j * stride] = yy;
      if (dy) dy[j * stride] = z / tau;
      // f was evaluated at this sub-step's new phase, i.e. at the point's instant.
      if (ddy) ddy[j * stride] = (s.a_z * (b_z * (g - yy) - z) + f) / (tau * tau);
    }
  }
}

}  // namespace dmp_detail

// The step-by-step integrator: the test oracle, and the path for ceres::Jet.
// Allocates one scratch vector of n_basis doubles. Throws std::invalid_argument
// on bad settings. dy and ddy may be null.
template <typename T>
void DmpIntegrate(const DmpSettings& s, const T* w, const T* goal, const T* y0, const T* dy0, T* y,
                  T* dy, T* ddy) {
  if (const char* e = DmpSettingsError(s)) throw std::invalid_argument(e);
  const int N = s.n_basis;
  std::vector<double> phi(N);
  std::vector<T> u(N);
  for (int d = 0; d < s.dof; ++d) {
    const T scale = s.forcing == ForcingMode::kScaled ? T(goal[d] - y0[d]) : T(1);
    for (int i = 0; i < N; ++i) u[i] = w[d * N + i] * scale;
    dmp_detail::IntegrateDof<T>(s, u.data(), goal[d], y0[d], dy0[d], s.dof, phi.data(),
                                y ? y + d : nullptr, dy ? dy + d : nullptr,
                                ddy ? ddy + d : nullptr);
  }
}

// What a row block of the response map produces.
enum class DmpOutput { kPosition = 0, kVelocity = 1, kAcceleration = 2 };

// The fast path. The Euler rollout is linear in p = (u_0..u_{N-1}, g, y0, dy0)
// with u = w * s, and the map from p to outputs depends only on the settings:
//   out[block][j][d] = sum_k R[block*T + j][k] * p_k(d),   k = 0..N+2.
// Built once (allocates); Rollout and Backward are allocation-free, noexcept,
// and not reentrant on one object (they share a small scratch): one map per thread.
template <typename Scalar>
class DmpResponseMap {
 public:
  DmpResponseMap() = default;
  // Throws std::invalid_argument (message from DmpSettingsError) on bad settings.
  explicit DmpResponseMap(const DmpSettings& s);

  const DmpSettings& settings() const { return s_; }
  bool valid() const { return s_.dof > 0; }
  int rows() const { return 3 * s_.points; }   // blocks: positions, velocities, accelerations
  int cols() const { return s_.n_basis + 3; }  // u_0..u_{N-1}, goal, y0, dy0
  // R[(block*T + j) * cols() + k] for point j (0-based, i.e. point j+1).
  const Scalar* matrix() const { return R_.data(); }
  Scalar at(DmpOutput block, int j, int k) const {
    return R_[(static_cast<int>(block) * s_.points + j) * cols() + k];
  }

  // Positions/velocities/accelerations of all T points; any output may be null.
  void Rollout(const Scalar* w, const Scalar* goal, const Scalar* y0, const Scalar* dy0, Scalar* y,
               Scalar* dy, Scalar* ddy) noexcept;

  // Vector-Jacobian product: given dL/d(y, dy, ddy) (each [T][dof], nullable =
  // zero), writes dL/dw [dof][n_basis] and dL/dgoal [dof] (and, if non-null,
  // dL/dy0 and dL/ddy0). w, goal, y0 are the rollout's inputs.
  void Backward(const Scalar* dL_dy, const Scalar* dL_ddy, const Scalar* dL_dddy, const Scalar* w,
                const Scalar* goal, const Scalar* y0, Scalar* dL_dw, Scalar* dL_dgoal,
                Scalar* dL_dy0 = nullptr, Scalar* dL_ddy0 = nullptr) noexcept;

 private:
  DmpSettings s_{};
  int lanes_ = 0;             // dof rounded up to the SIMD chunk
  std::vector<Scalar> R_;     // rows() x cols(), row-major
  std::vector<Scalar> work_;  // cols() x lanes_: parameters (Rollout) / gradients (Backward)
};

extern template class DmpResponseMap<float>;
extern template class DmpResponseMap<double>;

}  // namespace hndp

#endif  // HNDP_DMP_H_
