#include "hndp/io/read_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace hndp::io {

std::string TryReadFile(const std::string& path, std::size_t max_bytes, std::string* bytes) {
  bytes->clear();
  if (path.empty()) return "empty path, expected a file";
  // O_NONBLOCK: opening a FIFO returns at once instead of waiting for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) return path + ": missing (or a broken symlink)";
    if (err == ELOOP) return path + ": a symlink loop";
    return path + ": cannot open: " + std::strerror(err);
  }
  struct stat st;
  std::string why;
  if (::fstat(fd, &st) != 0) {
    why = std::string("cannot read: ") + std::strerror(errno);
  } else if (S_ISDIR(st.st_mode)) {
    why = "is a folder, expected a file";
  } else if (!S_ISREG(st.st_mode)) {
    why = "not a regular file (a device, FIFO or socket)";
  } else if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    why = std::to_string(st.st_size) + " bytes; at most " + std::to_string(max_bytes) + " are read";
  } else {
    bytes->resize(static_cast<std::size_t>(st.st_size));
    std::size_t got = 0;
    while (got < bytes->size()) {
      const ssize_t n = ::read(fd, bytes->data() + got, bytes->size() - got);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        why = std::string("cannot read: ") + std::strerror(errno);
        break;
      }
      if (n == 0) break;  // shrank while reading: keep what is there
      got += static_cast<std::size_t>(n);
    }
    bytes->resize(got);
  }
  ::close(fd);
  if (!why.empty()) {
    bytes->clear();
    return path + ": " + why;
  }
  return "";
}

}  // namespace hndp::io
