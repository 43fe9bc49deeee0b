// The project's one atomic file writer. A reader (or the next run after a
// crash or power loss) sees the old file or the complete new one, never a
// truncated one under the final name (docs/FORMATS.md, "Bad input").
//
// How: a temp file made with mkstemp in the same folder (so rename is
// atomic and two writers never share a temp name), written, fsync'ed,
// chmod 0644, renamed over the final name, then the folder is fsync'ed so
// the rename itself survives a power loss.
//
// Non-throwing (AtomicFile, TryWriteFileAtomic) for the runtime and the
// bridge, whose errors are Status values; WriteFileAtomic throws hndp::Error.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace hndp::io {

// Why a device, FIFO or socket is never written over (AtomicFile::Open and
// the command lines' output checks say the same).
inline constexpr const char* kNotARegularFile =
    "exists and is not a regular file (a device, FIFO or socket): never replaced";

// A file written in pieces (e.g. a CAN log during streaming) and put in
// place by Commit(). Destroying it without Commit() removes the temp file.
class AtomicFile {
 public:
  AtomicFile() = default;
  ~AtomicFile() { Discard(); }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Creates "<path>.tmp.XXXXXX". False and *error ("<path>: ...") on failure,
  // also when `path` is a device, FIFO or socket (kNotARegularFile).
  bool Open(const std::string& path, std::string* error);
  // Buffered (stdio); a failure is reported by Commit().
  void Write(const void* data, std::size_t size);
  // Flush, fsync, rename over the path, fsync the folder. False and *error
  // ("<path>: ...") on failure; the temp file is removed either way.
  bool Commit(std::string* error);
  // Removes the temp file; the final path is left as it was.
  void Discard();
  bool is_open() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_, tmp_;
  bool failed_ = false;
  int errno_ = 0;
};

// fsync of a folder: makes a rename into it (a file, or a folder built
// elsewhere and renamed in) survive a power loss. False if the folder cannot
// be opened or synced (some FUSE and network file systems).
bool SyncFolder(const std::string& dir);

// Writes `bytes` to `path` atomically. Returns "" on success, else a message
// naming the path and the reason.
std::string TryWriteFileAtomic(const std::string& path, std::string_view bytes);

// The same; throws hndp::Error with that message (hndp::InputError when the
// path is a device, FIFO or socket).
void WriteFileAtomic(const std::string& path, std::string_view bytes);

}  // namespace hndp::io
