#include "hndp/trainer/comm.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "comm/comm_mpi.h"
#include "hndp/io/error.h"
#include "hndp/trainer/nn/parallel.h"

namespace hndp::trainer {

namespace {

class LocalComm final : public Comm {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::string host() const override {
    char name[256] = {0};
    if (gethostname(name, sizeof name - 1) != 0) return "localhost";
    return name;
  }
  std::vector<std::vector<uint8_t>> AllGather(const std::vector<uint8_t>& mine) override {
    return {mine};
  }
  void Broadcast(std::vector<uint8_t>*, int) override {}
  void Barrier() override {}
  Traffic traffic() const override { return {}; }
  void FoldInRankOrder(float* acc, size_t n, const SegmentFn<float>& add) override {
    add(0, n, acc);
  }
  void FoldInRankOrder(double* acc, size_t n, const SegmentFn<double>& add) override {
    add(0, n, acc);
  }
  [[noreturn]] void Abort(const std::string& message, int code) override {
    std::fprintf(stderr, "hndp: error: %s\n", message.c_str());
    std::fflush(nullptr);
    std::_Exit(code);
  }
};

LocalComm& Local() {
  static LocalComm local;
  return local;
}

Comm* g_world = nullptr;     // the MPI world inside a JobScope
Comm* g_training = nullptr;  // a ScopedTrainingComm's choice

void PutSize(std::vector<uint8_t>& out, uint64_t v) {
  for (int b = 0; b < 8; ++b) out.push_back(uint8_t(v >> (8 * b)));
}
uint64_t GetSize(const std::vector<uint8_t>& in, size_t* at) {
  if (*at + 8 > in.size()) throw hndp::Error("ShareIndexed: truncated message");
  uint64_t v = 0;
  for (int b = 0; b < 8; ++b) v |= uint64_t(in[*at + b]) << (8 * b);
  *at += 8;
  return v;
}

}  // namespace

Comm& WorldComm() { return g_world ? *g_world : Local(); }
Comm& SelfComm() { return Local(); }
Comm& TrainingComm() { return g_training ? *g_training : WorldComm(); }

ScopedTrainingComm::ScopedTrainingComm(Comm& comm) : previous_(g_training) { g_training = &comm; }
ScopedTrainingComm::~ScopedTrainingComm() { g_training = previous_; }

bool LaunchedByMpi() {
  // Open MPI's mpirun; srun with PMIx or PMI-2; MPICH's hydra.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

JobScope::JobScope() {
#ifdef HNDP_WITH_MPI
  if (!g_world && LaunchedByMpi()) g_world = StartMpiWorld();
#endif
}

JobScope::~JobScope() {
#ifdef HNDP_WITH_MPI
  if (g_world) StopMpiWorld();
  g_world = nullptr;
#endif
}

void JobScope::Fail(const std::string& message, int code) {
  if (distributed()) WorldComm().Abort(message, code);
}

std::vector<std::vector<uint8_t>> ShareIndexed(
    Comm& comm, int n, int threads, const std::function<std::vector<uint8_t>(int)>& work) {
  const int size = comm.size(), rank = comm.rank();
  std::vector<int> mine;
  for (int i = rank; i < n; i += size) mine.push_back(i);
  std::vector<std::vector<uint8_t>> done(mine.size());
  nn::ParallelFor(int(mine.size()), threads > 0 ? threads : nn::DefaultThreadCount(),
                  [&](int k, int) { done[k] = work(mine[k]); });
  std::vector<std::vector<uint8_t>> all(size_t(std::max(n, 0)));
  if (size == 1) {
    for (size_t k = 0; k < mine.size(); ++k) all[mine[k]] = std::move(done[k]);
    return all;
  }
  std::vector<uint8_t> packed;
  for (const auto& d : done) {
    PutSize(packed, d.size());
    packed.insert(packed.end(), d.begin(), d.end());
  }
  const std::vector<std::vector<uint8_t>> gathered = comm.AllGather(packed);
  for (int r = 0; r < size; ++r) {
    size_t at = 0;
    for (int i = r; i < n; i += size) {
      const uint64_t len = GetSize(gathered[r], &at);
      if (at + len > gathered[r].size()) throw hndp::Error("ShareIndexed: truncated message");
      all[i].assign(gathered[r].begin() + long(at), gathered[r].begin() + long(at + len));
      at += len;
    }
  }
  return all;
}

void SumInRankOrder(Comm& comm, std::vector<double>* v) {
  std::vector<double> mine = *v;
  std::fill(v->begin(), v->end(), 0.0);
  comm.FoldInRankOrder(v->data(), v->size(), [&](size_t lo, size_t hi, double* acc) {
    for (size_t k = lo; k < hi; ++k) acc[k] += mine[k];
  });
}

}  // namespace hndp::trainer
