// The --bus argument of hndp-run and `hndp stream` (one parser for both):
//
//   sim               simulated CiA 402 drives on an in-process bus
//   socketcan:IFACE   the SocketCAN interface IFACE (socketcan:can0)
//   IFACE             the same, without the scheme (can0)
//
// Anything else with a ':' is an unknown scheme and an error.
#pragma once

#include <string>

namespace hndp::deploy {

struct BusSpec {
  enum class Kind { kSim, kSocketCan };
  Kind kind = Kind::kSim;
  std::string interface;  // kSocketCan: the interface name ("can0"); kSim: "sim"
};

// False and a one-line reason in *error (without the "--bus NAME: " prefix)
// when `text` is not one of the forms above.
bool ParseBusSpec(const std::string& text, BusSpec* out, std::string* error);

}  // namespace hndp::deploy
