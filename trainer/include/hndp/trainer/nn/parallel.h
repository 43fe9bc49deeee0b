// Work over the samples of a minibatch on all cores. Each index is processed
// by exactly one thread and writes only its own output slot, so results never
// depend on the number of threads or on scheduling.
#ifndef HNDP_TRAINER_NN_PARALLEL_H_
#define HNDP_TRAINER_NN_PARALLEL_H_

#include <functional>

namespace hndp::trainer::nn {

// Default thread count: std::thread::hardware_concurrency() divided among the
// MPI ranks on this machine (at least 1), or HNDP_THREADS from the
// environment when set to a positive integer.
int DefaultThreadCount();

// Calls fn(index, thread) for index in [0, n) on `threads` threads
// (thread in [0, threads)). The first exception thrown by fn is rethrown here
// after all threads have stopped.
void ParallelFor(int n, int threads, const std::function<void(int index, int thread)>& fn);

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_PARALLEL_H_
