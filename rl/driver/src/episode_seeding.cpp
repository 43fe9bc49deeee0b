#include "hndp/rl/episode_seeding.h"

#include <cstring>

#include "hndp/rl/regions.h"

namespace hndp::rl {

uint64_t EpisodeSeed(uint64_t seed, std::span<const double> context) {
  uint64_t h = 0xcbf29ce484222325ull ^ seed;
  for (double v : context) {
    unsigned char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);
    for (unsigned char b : bytes) h = (h ^ b) * 0x100000001b3ull;
  }
  return trainer::SplitMix64(h);
}

ContextSeededEnv::ContextSeededEnv(const std::string& task, uint64_t seed)
    : env_(MakeJacoEnv(task, seed)), seed_(seed) {}

void ContextSeededEnv::Reset(std::span<const double> context, std::span<double> observation) {
  env_->Reseed(EpisodeSeed(seed_, context));
  env_->Reset(context, observation);
}

std::vector<std::vector<double>> EvaluationContexts(const EnvSpec& spec, int count, uint64_t seed) {
  trainer::Rng rng(seed);
  std::vector<std::vector<double>> contexts(size_t(count), std::vector<double>(spec.context_size));
  for (auto& c : contexts) SampleContext(spec, rng, c);
  return contexts;
}

}  // namespace hndp::rl
