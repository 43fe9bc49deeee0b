#include "hndp/trainer/source_fingerprint.h"
#include "hndp_trainer_source.h"  // generated at build time

namespace hndp::trainer {
const char* TrainerSourceFingerprint() { return HNDP_TRAINER_SOURCE; }
}  // namespace hndp::trainer
