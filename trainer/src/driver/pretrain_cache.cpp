#include "hndp/trainer/driver/pretrain_cache.h"

#include <cstdio>

#include "hndp/fnv1a.h"
#include "hndp/trainer/source_fingerprint.h"

namespace hndp::trainer::driver {

PretrainKey::PretrainKey() : hash_(kFnv1a64OffsetBasis) { Add(TrainerSourceFingerprint()); }

void PretrainKey::Add(const void* data, size_t bytes) { hash_ = Fnv1a64(data, bytes, hash_); }

std::string PretrainKey::Hex() const {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(hash_));
  return b;
}

nn::NetworkSpec PretrainedPart(nn::NetworkSpec spec) {
  const nn::NetworkSpec defaults;
  spec.dmp = defaults.dmp;
  spec.control_period = defaults.control_period;
  spec.goal_scale.clear();
  spec.weight_scale.clear();
  spec.vanilla_knots = 0;
  spec.traj_scale.clear();
  return spec;
}

std::string PretrainedTrunkPath(const std::string& dir, const PretrainKey& key) {
  return dir + "/pretrain-" + key.Hex() + ".ckpt";
}

}  // namespace hndp::trainer::driver
