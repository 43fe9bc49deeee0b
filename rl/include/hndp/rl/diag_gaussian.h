// The diagonal Gaussian policy distribution N(mean, diag(exp(log_std))^2) with
// a learned state-independent log_std (docs/RL.md, "Learning"): log-density,
// entropy and the KL divergence of the paper's H-NDP loss, each with its
// gradient. One sample is a vector of `dim` values; sums run over the dims.
#ifndef HNDP_RL_DIAG_GAUSSIAN_H_
#define HNDP_RL_DIAG_GAUSSIAN_H_

namespace hndp::rl {

// log p(x) = sum_d -(x_d - mean_d)^2 / (2 sigma_d^2) - log sigma_d - log sqrt(2 pi).
template <typename S>
S GaussianLogProb(int dim, const S* mean, const S* log_std, const S* x);

// Adds g * d log p(x) / d mean to dmean and g * d log p(x) / d log_std to
// dlog_std (either may be null).
template <typename S>
void GaussianLogProbBackward(int dim, const S* mean, const S* log_std, const S* x, S g, S* dmean,
                             S* dlog_std);

// Entropy sum_d (1/2 + log sqrt(2 pi) + log_std_d); d/dlog_std_d = 1.
template <typename S>
S GaussianEntropy(int dim, const S* log_std);

// KL(p || q) = sum_d log(sigma_q/sigma_p) + (sigma_p^2 + (mu_p - mu_q)^2) / (2 sigma_q^2) - 1/2,
// the paper's D_KL(pi_i || pi_g) with p = the local policy, q = the global.
template <typename S>
S GaussianKl(int dim, const S* mean_p, const S* log_std_p, const S* mean_q, const S* log_std_q);

// Adds g * dKL/d(each argument) to the non-null outputs.
template <typename S>
void GaussianKlBackward(int dim, const S* mean_p, const S* log_std_p, const S* mean_q,
                        const S* log_std_q, S g, S* dmean_p, S* dlog_std_p, S* dmean_q,
                        S* dlog_std_q);

}  // namespace hndp::rl

#endif  // HNDP_RL_DIAG_GAUSSIAN_H_
