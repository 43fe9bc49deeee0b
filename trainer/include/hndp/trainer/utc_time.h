// The wall clock as ISO 8601 UTC ("2026-12-13T07:40:00Z") for provenance
// fields (model files, kept Table I cells). SOURCE_DATE_EPOCH (the
// reproducible-builds convention) overrides the clock.
#pragma once

#include <string>

namespace hndp::trainer {

std::string UtcNow();

}  // namespace hndp::trainer
