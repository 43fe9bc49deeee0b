// libFuzzer target: a training config (`hndp train --config cfg.json`):
// ParseJsonText and ParseTrainConfig on the bytes, and for a text they accept
// ReadTrainConfig on the file (which adds the pretrain_digits folder checks;
// a text refused there is refused by it the same way, and writing only those
// keeps the target fast). A bad one must end in JsonFileError/ConfigError;
// what it accepts must survive the checkpoint's round trip
// (TrainConfigToJson, then ParseTrainConfig again, as `--resume` does)
// unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_scratch.h"
#include "hndp/trainer/driver/train_config.h"
#include "hndp/trainer/json_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace d = hndp::trainer::driver;
  static const hndp::fuzz::ScratchFolder scratch("config");
  try {
    (void)d::ParseTrainConfig(
        hndp::trainer::ParseJsonText(std::string(reinterpret_cast<const char*>(data), size),
                                     "cfg.json"),
        "cfg.json");
  } catch (const hndp::trainer::JsonFileError&) {
    return 0;
  } catch (const d::ConfigError&) {
    return 0;
  }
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
