// Ceilings on every size a user types: hndp::io's (deploy/io,
// hndp/io/input_range.h); these names stay for the trainer's callers.
#pragma once

#include "hndp/io/input_range.h"

namespace hndp::trainer {

using io::OutOfRange;
using io::ShortNumber;

}  // namespace hndp::trainer
