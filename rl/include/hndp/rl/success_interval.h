// A success rate with its 95 % confidence interval (Wilson score interval),
// for evaluations of a few tens of episodes where the normal approximation
// would reach below 0 or above 1 (docs/RL.md, "Evaluation").
#ifndef HNDP_RL_SUCCESS_INTERVAL_H_
#define HNDP_RL_SUCCESS_INTERVAL_H_

namespace hndp::rl {

struct SuccessInterval {
  double rate = 0, low = 0, high = 0;
};

// successes of trials (trials >= 1), z = 1.96: the centre
// (p + z^2/2n) / (1 + z^2/n), half-width z sqrt(p(1-p)/n + z^2/4n^2) / (1 + z^2/n).
SuccessInterval WilsonInterval(int successes, int trials, double z = 1.959963984540054);

}  // namespace hndp::rl

#endif  // HNDP_RL_SUCCESS_INTERVAL_H_
