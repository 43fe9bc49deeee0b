// The processes a training job runs on (docs/SCALE.md). Built with MPI and
// launched by mpirun or srun, they are the MPI ranks; otherwise one process,
// so the same binary runs both ways. Every operation is deterministic: what a
// rank receives never depends on timing, and the fold below adds in a fixed
// order, so a model trained on N ranks has the bytes of one trained on one.
#ifndef HNDP_TRAINER_COMM_H_
#define HNDP_TRAINER_COMM_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hndp::trainer {

class Comm {
 public:
  // Adds this rank's part to acc[lo, hi) (a segment of the folded vector).
  template <typename S>
  using SegmentFn = std::function<void(size_t lo, size_t hi, S* acc)>;

  // Payload this rank handed to and got from the other ranks through the
  // operations below, counted at this interface (MPI's own forwarding inside
  // a collective, e.g. a broadcast tree, is not counted).
  struct Traffic {
    uint64_t sent = 0, received = 0;
    uint64_t total() const { return sent + received; }
    Traffic& operator+=(const Traffic& o) {
      sent += o.sent, received += o.received;
      return *this;
    }
    Traffic operator-(const Traffic& o) const { return {sent - o.sent, received - o.received}; }
  };

  virtual ~Comm() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual std::string host() const = 0;  // this rank's machine
  bool lead() const { return rank() == 0; }

  // Every rank's bytes, in rank order, on every rank.
  virtual std::vector<std::vector<uint8_t>> AllGather(const std::vector<uint8_t>& mine) = 0;
  // `root`'s bytes on every rank.
  virtual void Broadcast(std::vector<uint8_t>* bytes, int root) = 0;
  virtual void Barrier() = 0;
  // Since the start of the job (one process: nothing).
  virtual Traffic traffic() const = 0;

  // A left fold through the ranks: rank 0 starts from its acc[0, n), rank r
  // calls add(lo, hi, acc) on each segment after ranks 0..r-1 did, and every
  // rank ends with the result. So each element sees the same sequence of
  // additions whatever the rank count (segments are pipelined).
  virtual void FoldInRankOrder(float* acc, size_t n, const SegmentFn<float>& add) = 0;
  virtual void FoldInRankOrder(double* acc, size_t n, const SegmentFn<double>& add) = 0;

  // Ends the whole job: "hndp: error: rank R of N on HOST: message" on
  // stderr, exit `code`. Never returns.
  [[noreturn]] virtual void Abort(const std::string& message, int code) = 0;
};

// All ranks of the job: MPI_COMM_WORLD inside a JobScope under mpirun/srun,
// else this process alone.
Comm& WorldComm();
// This process alone.
Comm& SelfComm();
// What the trainer distributes its work over: WorldComm() unless a
// ScopedTrainingComm says otherwise (Table I runs one cell per rank on SelfComm()).
Comm& TrainingComm();

class ScopedTrainingComm {
 public:
  explicit ScopedTrainingComm(Comm& comm);
  ~ScopedTrainingComm();
  ScopedTrainingComm(const ScopedTrainingComm&) = delete;
  ScopedTrainingComm& operator=(const ScopedTrainingComm&) = delete;

 private:
  Comm* previous_;
};

// MPI for the lifetime of a command: started when the process was launched
// by mpirun or srun (and the build has MPI), finalised at the end. On an
// error in a job of several ranks call Fail: a rank that only returned would
// leave the others waiting.
class JobScope {
 public:
  JobScope();
  ~JobScope();
  JobScope(const JobScope&) = delete;
  JobScope& operator=(const JobScope&) = delete;
  bool distributed() const { return WorldComm().size() > 1; }
  // Several ranks: WorldComm().Abort(message, code). One: returns.
  void Fail(const std::string& message, int code);
};

// True when this process was started by an MPI launcher (mpirun, srun).
bool LaunchedByMpi();

// Runs work(i) for the indices i < n this rank owns (i % size == rank) on
// `threads` threads, and returns every index's bytes in index order on every
// rank. work must depend on i only (the embarrassingly parallel steps: fits,
// rollouts, renders).
std::vector<std::vector<uint8_t>> ShareIndexed(
    Comm& comm, int n, int threads, const std::function<std::vector<uint8_t>(int)>& work);

// v = v_rank0 + v_rank1 + ... (in that order) on every rank.
void SumInRankOrder(Comm& comm, std::vector<double>* v);

}  // namespace hndp::trainer

#endif  // HNDP_TRAINER_COMM_H_
