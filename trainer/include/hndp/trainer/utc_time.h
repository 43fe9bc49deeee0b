// The wall clock as ISO 8601 UTC ("2026-12-13T07:40:00Z") for provenance
// fields (model files, kept Table I cells). SOURCE_DATE_EPOCH (the
// reproducible-builds convention) overrides the clock. The clock is
// hndp::io's (deploy/io); this name stays for the trainer's callers.
#pragma once

#include <string>

#include "hndp/io/utc_clock.h"

namespace hndp::trainer {

using io::UtcNow;

}  // namespace hndp::trainer
