// A synthetic kinesthetic demonstration for trying `hndp dmp fit` without a
// robot (`hndp dmp example-demo`, docs/DMP.md).
#pragma once

#include <string>

#include "hndp/trainer/demo_csv.h"

namespace hndp::trainer {

struct ExampleDemoOptions {
  double rate = 100;    // samples per second
  double duration = 7;  // [s]
  int spikes = 0;       // isolated 0.3 rad glitches (encoder-like), alternating in sign
  unsigned seed = 1;    // where the spikes go
};

// A smooth 7-DoF Panda reach-and-return motion from the home pose, as a
// kinesthetic demo would look: j3 and j5 go out and come back to their start
// angle (what `scaled` forcing cannot represent), the others move to a new
// goal through a via shape. round(rate * duration) + 1 rows at t = i / rate,
// joints j1..j7. Throws std::invalid_argument unless that is 3..1e6 + 1 rows
// (ExampleDemoOptionsError says so first).
Demo ExampleDemo(const ExampleDemoOptions& options);

// Why ExampleDemo would refuse `options` ("--rate and --duration must give at
// least 3 samples"), or "" when it takes them.
std::string ExampleDemoOptionsError(const ExampleDemoOptions& options);

}  // namespace hndp::trainer
