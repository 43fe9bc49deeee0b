// libFuzzer target: a training config (`hndp train --config cfg.json`) read
// by ReadTrainConfig from a file. A bad one must end in ConfigError; what it
// accepts must survive the checkpoint's round trip (TrainConfigToJson, then
// ParseTrainConfig again, as `--resume` does) unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_scratch.h"
#include "hndp/trainer/driver/train_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace d = hndp::trainer::driver;
  static const hndp::fuzz::ScratchFolder scratch("config");
  const std::string path = scratch.Write("cfg.json", data, size);
  d::TrainConfig c;
  try {
    c = d::ReadTrainConfig(path);
  } catch (const d::ConfigError&) {
    return 0;
  }
  const nlohmann::json saved = d::TrainConfigToJson(c);
  if (d::TrainConfigToJson(d::ParseTrainConfig(saved, "checkpoint config")) != saved) std::abort();
  return 0;
}
