// JSON of the training state's parts (the checkpoint's state, training_state.h)
// and the bytes a rank sends of its share of a step (comm.h). Internal to the
// trainer.
#ifndef HNDP_TRAINER_DRIVER_STATE_JSON_H_
#define HNDP_TRAINER_DRIVER_STATE_JSON_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "hndp/trainer/driver/training_state.h"

namespace hndp::trainer::driver {

nlohmann::json ExpertToJson(const Expert& e);
Expert ExpertFromJson(const nlohmann::json& j);
nlohmann::json ObservationToJson(const Observation& o);
Observation ObservationFromJson(const nlohmann::json& o);

// What a rank sends of its share (comm.h): CBOR keeps every double's bits.
std::vector<uint8_t> ToBytes(const nlohmann::json& j);
nlohmann::json FromBytes(const std::vector<uint8_t>& b);

}  // namespace hndp::trainer::driver

#endif  // HNDP_TRAINER_DRIVER_STATE_JSON_H_
