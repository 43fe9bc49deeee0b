#include "hndp/trainer/driver/pretrain_cache.h"

#include <cstdio>

#include "hndp/trainer/source_fingerprint.h"

namespace hndp::trainer::driver {

PretrainKey::PretrainKey() : hash_(0xcbf29ce484222325ull) { Add(TrainerSourceFingerprint()); }

void PretrainKey::Add(const void* data, size_t bytes) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; ++i) hash_ = (hash_ ^ p[i]) * 0x100000001b3ull;
}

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
