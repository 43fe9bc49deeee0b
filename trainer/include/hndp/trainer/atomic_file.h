// Atomic file writes: an interrupted run never leaves a truncated file under
// the final name (docs/FORMATS.md).
#pragma once

#include <string>

namespace hndp::trainer {

// Writes `contents` to a temp file beside `path` (same directory, so rename is
// atomic), fsyncs it and renames it over `path`. Throws std::runtime_error
// naming the path on failure; the temp file is removed.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace hndp::trainer
