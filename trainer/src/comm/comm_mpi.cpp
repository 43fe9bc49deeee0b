// The MPI world communicator. Only the calling thread talks to MPI; every
// operation is a blocking collective or a fixed send/receive chain, so what a
// rank receives never depends on timing.
#include "comm/comm_mpi.h"

// The C API only: the deprecated C++ bindings would need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstdio>
#include <stdexcept>

#include "hndp/io/error.h"

namespace hndp::trainer {

namespace {

// Elements per pipelined segment of a fold (128 KiB of floats): small enough
// that the chain overlaps, large enough that latency does not dominate.
constexpr size_t kFoldSegment = size_t(1) << 15;

template <typename S>
MPI_Datatype Type();
template <>
MPI_Datatype Type<float>() {
  return MPI_FLOAT;
}
template <>
MPI_Datatype Type<double>() {
  return MPI_DOUBLE;
}

class MpiComm final : public Comm {
 public:
  MpiComm() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    char name[MPI_MAX_PROCESSOR_NAME] = {0};
    int len = 0;
    MPI_Get_processor_name(name, &len);
    host_.assign(name, size_t(std::max(len, 0)));
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::string host() const override { return host_; }

  std::vector<std::vector<uint8_t>> AllGather(const std::vector<uint8_t>& mine) override {
    const unsigned long long n = mine.size();
    std::vector<unsigned long long> sizes(static_cast<size_t>(size_));
    MPI_Allgather(&n, 1, MPI_UNSIGNED_LONG_LONG, sizes.data(), 1, MPI_UNSIGNED_LONG_LONG,
                  MPI_COMM_WORLD);
    std::vector<int> counts(static_cast<size_t>(size_)), displs(static_cast<size_t>(size_));
    unsigned long long total = 0;
    for (int r = 0; r < size_; ++r) {
      if (total + sizes[r] > (unsigned long long)INT_MAX)
        throw hndp::Error("AllGather: more than 2 GiB in one exchange");
      counts[r] = int(sizes[r]);
      displs[r] = int(total);
      total += sizes[r];
    }
    traffic_.sent += sizeof n + n;
    traffic_.received += (sizeof n) * (size_ - 1) + (total - n);
    std::vector<uint8_t> all(size_t(total) + 1);
    MPI_Allgatherv(mine.data(), int(n), MPI_BYTE, all.data(), counts.data(), displs.data(),
                   MPI_BYTE, MPI_COMM_WORLD);
    std::vector<std::vector<uint8_t>> out(static_cast<size_t>(size_));
    for (int r = 0; r < size_; ++r)
      out[r].assign(all.begin() + displs[r], all.begin() + displs[r] + counts[r]);
    return out;
  }

  void Broadcast(std::vector<uint8_t>* bytes, int root) override {
    unsigned long long n = bytes->size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, root, MPI_COMM_WORLD);
    bytes->resize(size_t(n));
    Count(root, sizeof n + n);
    for (unsigned long long at = 0; at < n; at += INT_MAX) {
      const int len = int(std::min<unsigned long long>(INT_MAX, n - at));
      MPI_Bcast(bytes->data() + at, len, MPI_BYTE, root, MPI_COMM_WORLD);
    }
  }

  void Barrier() override { MPI_Barrier(MPI_COMM_WORLD); }
  Traffic traffic() const override { return traffic_; }

  void FoldInRankOrder(float* acc, size_t n, const SegmentFn<float>& add) override {
    Fold(acc, n, add);
  }
  void FoldInRankOrder(double* acc, size_t n, const SegmentFn<double>& add) override {
    Fold(acc, n, add);
  }

  [[noreturn]] void Abort(const std::string& message, int code) override {
    std::fprintf(stderr, "hndp: error: rank %d of %d on %s: %s\n", rank_, size_, host_.c_str(),
                 message.c_str());
    std::fflush(nullptr);
    MPI_Abort(MPI_COMM_WORLD, code);
    std::_Exit(code);  // MPI_Abort does not return; if it did, end anyway
  }

 private:
  // Rank r receives each segment from r-1, adds its part, passes it to r+1;
  // the last rank's result is broadcast.
  template <typename S>
  void Fold(S* acc, size_t n, const SegmentFn<S>& add) {
    for (size_t lo = 0; lo < n; lo += kFoldSegment) {
      const size_t hi = std::min(n, lo + kFoldSegment);
      const int len = int(hi - lo);
      if (rank_ > 0) {
        MPI_Recv(acc + lo, len, Type<S>(), rank_ - 1, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        traffic_.received += sizeof(S) * size_t(len);
      }
      add(lo, hi, acc);
      if (rank_ + 1 < size_) {
        MPI_Send(acc + lo, len, Type<S>(), rank_ + 1, 0, MPI_COMM_WORLD);
        traffic_.sent += sizeof(S) * size_t(len);
      }
    }
    Count(size_ - 1, sizeof(S) * n);
    for (size_t lo = 0; lo < n; lo += size_t(INT_MAX))
      MPI_Bcast(acc + lo, int(std::min(n - lo, size_t(INT_MAX))), Type<S>(), size_ - 1,
                MPI_COMM_WORLD);
  }

  // A broadcast of `bytes` from `root`: sent by the root, received by the rest.
  void Count(int root, uint64_t bytes) {
    (rank_ == root ? traffic_.sent : traffic_.received) += bytes;
  }

  int rank_ = 0, size_ = 1;
  std::string host_;
  Traffic traffic_;
};

MpiComm* g_mpi = nullptr;

}  // namespace

Comm* StartMpiWorld() {
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
    throw hndp::Error("MPI_Init_thread failed");
  g_mpi = new MpiComm();
  return g_mpi;
}

void StopMpiWorld() {
  delete g_mpi;
  g_mpi = nullptr;
  MPI_Finalize();
}

}  // namespace hndp::trainer
