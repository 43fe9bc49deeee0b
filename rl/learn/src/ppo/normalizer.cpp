#include "hndp/rl/normalizer.h"

#include <algorithm>
#include <cmath>

namespace hndp::rl {

void RunningMeanStd::Update(const double* x, int batch) {
  const size_t dim = mean.size();
  for (size_t d = 0; d < dim; ++d) {
    double m = 0;
    for (int i = 0; i < batch; ++i) m += x[size_t(i) * dim + d];
    m /= batch;
    double v = 0;
    for (int i = 0; i < batch; ++i) {
      const double e = x[size_t(i) * dim + d] - m;
      v += e * e;
    }
    v /= batch;
    const double delta = m - mean[d], total = count + batch;
    const double m2 = var[d] * count + v * batch + delta * delta * count * batch / total;
    mean[d] += delta * batch / total;
    var[d] = m2 / total;
  }
  count += batch;
}

ObservationNormalizer::ObservationNormalizer(int dim, double clip, double epsilon)
    : stats_(dim), clip_(clip), epsilon_(epsilon) {}

template <typename S>
void ObservationNormalizer::UpdateAndNormalize(const double* x, int batch, S* out) {
  stats_.Update(x, batch);
  Normalize(x, batch, out);
}

template <typename S>
void ObservationNormalizer::Normalize(const double* x, int batch, S* out) const {
  const size_t dim = stats_.mean.size();
  for (int i = 0; i < batch; ++i)
    for (size_t d = 0; d < dim; ++d) {
      const double z = (x[i * dim + d] - stats_.mean[d]) / std::sqrt(stats_.var[d] + epsilon_);
      out[i * dim + d] = S(std::clamp(z, -clip_, clip_));
    }
}

template void ObservationNormalizer::Normalize<float>(const double*, int, float*) const;
template void ObservationNormalizer::Normalize<double>(const double*, int, double*) const;
template void ObservationNormalizer::UpdateAndNormalize<float>(const double*, int, float*);
template void ObservationNormalizer::UpdateAndNormalize<double>(const double*, int, double*);

ReturnNormalizer::ReturnNormalizer(int envs, double gamma, double clip, double epsilon)
    : stats_(1), ret_(envs, 0.0), gamma_(gamma), clip_(clip), epsilon_(epsilon) {}

void ReturnNormalizer::Scale(const double* reward, const unsigned char* done, double* scaled) {
  const int n = int(ret_.size());
  for (int e = 0; e < n; ++e) ret_[e] = ret_[e] * gamma_ + reward[e];
  stats_.Update(ret_.data(), n);
  const double s = std::sqrt(stats_.var[0] + epsilon_);
  for (int e = 0; e < n; ++e) {
    scaled[e] = std::clamp(reward[e] / s, -clip_, clip_);
    if (done[e]) ret_[e] = 0;
  }
}

}  // namespace hndp::rl
