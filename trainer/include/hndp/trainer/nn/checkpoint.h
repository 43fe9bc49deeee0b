// Training checkpoints: the network spec, its parameters, the Adam state and
// free-form progress metadata (epoch, round, seed, ...), so that a run can
// stop anywhere and `--resume` bit-exactly. Written atomically (temp + fsync
// + rename), checked on read (magic, version, sizes, checksum).
//
// File layout (little-endian):
//   "HNDPCKPT" | u32 version (1) | u32 0 | u64 json bytes | json
//   | u64 n | f32 parameters[n] | u8 has_adam | i64 steps | f32 m[n] | f32 v[n]
//   | u64 FNV-1a 64 of everything before it
// json = {"spec": NetworkSpec, "meta": {...}}.
#ifndef HNDP_TRAINER_NN_CHECKPOINT_H_
#define HNDP_TRAINER_NN_CHECKPOINT_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hndp/trainer/nn/adam.h"
#include "hndp/trainer/nn/network.h"

namespace hndp::trainer::nn {

struct Checkpoint {
  NetworkSpec spec;
  std::vector<float> parameters;
  bool has_adam = false;
  int64_t adam_steps = 0;
  std::vector<float> adam_m, adam_v;
  nlohmann::json meta = nlohmann::json::object();
};

// Snapshot of a network (and optionally its optimiser).
Checkpoint MakeCheckpoint(const Network<float>& network, const Adam* adam,
                          nlohmann::json meta = nlohmann::json::object());

// Atomic write. Throws std::runtime_error naming the path.
void SaveCheckpoint(const std::string& path, const Checkpoint& checkpoint);
// Throws std::runtime_error "<path>: <what is wrong>" for missing, truncated,
// corrupted or foreign files.
Checkpoint LoadCheckpoint(const std::string& path);

// Rebuilds the network from the checkpoint; restores `adam` when given (it
// must have been created for the same parameter count).
Network<float> NetworkFromCheckpoint(const Checkpoint& checkpoint, Adam* adam = nullptr);

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_CHECKPOINT_H_
