// Pretrained trunks kept between training runs (RunOptions::pretrained_dir).
//
// Pretraining depends on the trunk, the seed, its own settings and the
// images, states and targets it sees, not on the method's head or the
// rounds, so Table I's cells of one task can share it (20 epochs over 1000
// scenes at the paper budget: up to 30 min per cell on 2 cores). A kept trunk is
// named by a hash of all of that and of the trainer's source fingerprint:
// another build or another input is another file, never a wrong trunk.
#ifndef HNDP_TRAINER_DRIVER_PRETRAIN_CACHE_H_
#define HNDP_TRAINER_DRIVER_PRETRAIN_CACHE_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hndp/trainer/nn/network_spec.h"

namespace hndp::trainer::driver {

// FNV-1a 64 over pretraining's inputs, started from the trainer's source
// fingerprint.
class PretrainKey {
 public:
  PretrainKey();
  void Add(const void* data, size_t bytes);
  template <typename T>  // trivially copyable T
  void Add(const std::vector<T>& v) {
    const uint64_t n = v.size();
    Add(&n, sizeof n);
    Add(v.data(), v.size() * sizeof(T));
  }
  void Add(const std::string& s) { Add(s.data(), s.size()); }
  std::string Hex() const;  // 16 hex digits

 private:
  uint64_t hash_;
};

// The part of a network spec pretraining depends on: the spec without the
// fields only trajectory heads read (DMP settings, scales, knots).
nn::NetworkSpec PretrainedPart(nn::NetworkSpec spec);

// "<dir>/pretrain-<key>.ckpt": a checkpoint of the pretrained network
// (trunk, features unit-scaled, and pretraining's head), its meta
// {"summary": pretraining's log line, "trainer_source": ...}.
std::string PretrainedTrunkPath(const std::string& dir, const PretrainKey& key);

}  // namespace hndp::trainer::driver

#endif  // HNDP_TRAINER_DRIVER_PRETRAIN_CACHE_H_
