// The project's one whole-file reader for the files a user names (CSVs,
// JSON, checkpoints, bus configs; docs/FORMATS.md "Bad input"). Only a
// regular file is read: opening a FIFO would wait for a writer forever and
// /dev/zero never ends, so both are refused, as is a file over the caller's
// ceiling (checked on its size before reading).
#pragma once

#include <cstddef>
#include <string>

namespace hndp::io {

// The ceiling for the text files users write (CSV, JSON): 256 MiB.
inline constexpr std::size_t kMaxTextFileBytes = std::size_t(256) << 20;

// Reads `path` whole into *bytes. Returns "" on success, else a message
// "<path>: <why>" (missing, a folder, not a regular file, too large, ...).
// Non-throwing, for the runtime and the bridge.
std::string TryReadFile(const std::string& path, std::size_t max_bytes, std::string* bytes);

}  // namespace hndp::io
