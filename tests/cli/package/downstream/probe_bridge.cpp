// Links hndp::firmware_bridge from the installed package and reads the
// shipped Panda bus layout from the package's data dir.
#include <cstdio>
#include <string>

#include "hndp/bridge/bus_config.h"

int main() {
  hndp::bridge::BusConfig config;
  std::string error;
  const std::string path = std::string(HNDP_DATA_DIR) + "/panda_bus.json";
  if (!hndp::bridge::LoadBusConfig(path, &config, &error)) {
    std::fprintf(stderr, "probe_bridge: %s\n", error.c_str());
    return 1;
  }
  std::printf("bus %s joints %d node1 %d counts(1 rad) %d\n", config.interface, config.joints,
              int(config.joint[0].node_id), int(hndp::bridge::RadToCounts(config.joint[0], 1.0)));
  return config.joints == 7 ? 0 : 1;
}
