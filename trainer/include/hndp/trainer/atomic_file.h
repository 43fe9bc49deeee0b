// Atomic file writes: an interrupted run never leaves a truncated file under
// the final name (docs/FORMATS.md). The writer is hndp::io's (deploy/io);
// this name stays for the trainer's callers.
#pragma once

#include <string>

#include "hndp/io/atomic_file.h"

namespace hndp::trainer {

// mkstemp beside `path`, write, fsync, rename, folder fsync. Throws
// hndp::Error (a std::runtime_error) naming the path on failure; the temp
// file is removed.
inline void WriteFileAtomically(const std::string& path, const std::string& contents) {
  io::WriteFileAtomic(path, contents);
}

}  // namespace hndp::trainer
