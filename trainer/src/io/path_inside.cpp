#include "hndp/trainer/path_inside.h"

#include <filesystem>

namespace hndp::trainer {

namespace fs = std::filesystem;

std::string ResolveInsideFolder(const std::string& folder, const std::string& relative) {
  if (relative.empty() || fs::path(relative).is_absolute()) return {};
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(fs::absolute(folder.empty() ? "." : folder, ec), ec);
  if (ec) return {};
  const fs::path full = fs::weakly_canonical(root / relative, ec);
  if (ec) return {};
  // Component-wise prefix: "/data/set2" is not inside "/data/set".
  auto r = root.begin(), f = full.begin();
  for (; r != root.end(); ++r, ++f) {
    if (r->empty()) continue;  // trailing separator
    if (f == full.end() || *r != *f) return {};
  }
  if (f == full.end()) return {};  // the folder itself is not a file inside it
  return full.string();
}

}  // namespace hndp::trainer
