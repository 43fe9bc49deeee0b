#include "hndp/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hndp/io/error.h"

namespace hndp::io {
namespace {

std::string FolderOf(const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

bool SyncFolder(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

bool AtomicFile::Open(const std::string& path, std::string* error) {
  Discard();
  path_ = path;
  // rename(2) would put a regular file where a device or FIFO was: run as
  // root, `--out /dev/null` would replace /dev/null for the whole machine.
  struct stat st;
  if (::lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode) &&
      !S_ISDIR(st.st_mode)) {
    *error = path + ": " + kNotARegularFile;
    return false;
  }
  tmp_ = path + ".tmp.XXXXXX";
  const int fd = ::mkostemp(tmp_.data(), O_CLOEXEC);
  if (fd < 0) {
    *error = path + ": cannot create a temporary file beside it: " + std::strerror(errno);
    return false;
  }
  file_ = ::fdopen(fd, "w");
  if (file_ == nullptr) {
    *error = path + ": cannot open the temporary file: " + std::strerror(errno);
    ::close(fd);
    ::unlink(tmp_.c_str());
    return false;
  }
  failed_ = false;
  errno_ = 0;
  return true;
}

void AtomicFile::Write(const void* data, std::size_t size) {
  if (file_ == nullptr || failed_ || size == 0) return;
  if (std::fwrite(data, 1, size, file_) != size) {
    failed_ = true;
    errno_ = errno;
  }
}

bool AtomicFile::Commit(std::string* error) {
  if (file_ == nullptr) {
    *error = path_ + ": not open";
    return false;
  }
  const char* what = nullptr;
  int err = errno_;
  if (failed_) {
    what = "write failed";
  } else if (std::fflush(file_) != 0) {
    what = "write failed";
    err = errno;
  } else if (::fchmod(::fileno(file_), 0644) != 0) {
    what = "chmod failed";
    err = errno;
  } else if (::fsync(::fileno(file_)) != 0) {
    what = "fsync failed";
    err = errno;
  }
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (what == nullptr && !closed) {
    what = "close failed";
    err = errno;
  }
  if (what == nullptr && ::rename(tmp_.c_str(), path_.c_str()) != 0) {
    what = "rename failed";
    err = errno;
  }
  if (what != nullptr) {
    ::unlink(tmp_.c_str());
    *error = path_ + ": " + what + ": " + std::strerror(err);
    return false;
  }
  // A folder that cannot be synced leaves the rename done, only less durable.
  SyncFolder(FolderOf(path_));
  return true;
}

void AtomicFile::Discard() {
  if (file_ == nullptr) return;
  std::fclose(file_);
  file_ = nullptr;
  ::unlink(tmp_.c_str());
}

std::string TryWriteFileAtomic(const std::string& path, std::string_view bytes) {
  AtomicFile f;
  std::string error;
  if (!f.Open(path, &error)) return error;
  f.Write(bytes.data(), bytes.size());
  if (!f.Commit(&error)) return error;
  return "";
}

void WriteFileAtomic(const std::string& path, std::string_view bytes) {
  const std::string error = TryWriteFileAtomic(path, bytes);
  if (error.empty()) return;
  // A device or FIFO as the output is the user's path, not a failed write.
  if (error.find(kNotARegularFile) != std::string::npos) throw InputError(error);
  throw Error(error);
}

}  // namespace hndp::io
