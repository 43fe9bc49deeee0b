// Wall-clock time as ISO 8601 UTC text, the form every file of the project
// stores (model created_utc, recording created_utc, Table I cells).
#pragma once

#include <cstdint>
#include <string>

namespace hndp::io {

// "2026-12-22T09:25:00Z". Honours SOURCE_DATE_EPOCH (seconds since the
// epoch), so that a model written twice from the same inputs has the same
// bytes (reproducible builds; docs/MODEL.md).
std::string UtcNow();

// "2026-12-22T09:25:00.123Z": the wall clock with milliseconds, for
// recordings (when a run happened matters there; SOURCE_DATE_EPOCH is not
// read).
std::string UtcNowMilliseconds();

// The text for a time: `ms` < 0 leaves the milliseconds out.
std::string FormatUtc(std::int64_t seconds_since_epoch, int ms = -1);

}  // namespace hndp::io
