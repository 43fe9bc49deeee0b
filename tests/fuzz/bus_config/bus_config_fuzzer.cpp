// libFuzzer target: the CAN bus layout (`hndp-run --bus-config bus.json`,
// `hndp stream`) parsed by ParseBusConfig (what LoadBusConfig calls on the
// file's bytes). A bad file must return false with a one-line error naming
// the file; a layout accepted has
// 1..kMaxNodes joints with distinct node ids in 1..127, NUL-terminated names,
// positive counts_per_rad and a direction of +-1.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "hndp/bridge/bus_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace b = hndp::bridge;
  const std::string path = "bus.json";
  b::BusConfig c;
  std::string error;
  if (!b::ParseBusConfig(std::string(reinterpret_cast<const char*>(data), size), path, &c,
                         &error)) {
    if (error.rfind(path, 0) != 0 || error.find('\n') != std::string::npos) std::abort();
    return 0;
  }
  if (c.joints < 1 || c.joints > b::kMaxNodes) std::abort();
  if (std::memchr(c.interface, 0, sizeof c.interface) == nullptr) std::abort();
  bool used[128] = {};
  for (int i = 0; i < c.joints; ++i) {
    const b::JointMapping& j = c.joint[i];
    if (j.node_id < 1 || j.node_id > 127 || used[j.node_id]) std::abort();
    used[j.node_id] = true;
    if (std::memchr(j.name, 0, sizeof j.name) == nullptr) std::abort();
    if (!(j.counts_per_rad > 0) || (j.direction != 1 && j.direction != -1)) std::abort();
    (void)b::RadToCounts(j, 1.0);
  }
  return 0;
}
