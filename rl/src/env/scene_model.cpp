#include "scene_model.h"

#include <map>
#include <memory>
#include <mutex>

namespace hndp::rl {

mjModel* CopySceneModel(const std::string& path, char* error, int error_size) {
  struct Delete {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<mjModel, Delete>> parsed;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = parsed.find(path);
  if (it == parsed.end()) {
    mjModel* m = mj_loadXML(path.c_str(), nullptr, error, error_size);
    if (!m) return nullptr;
    it = parsed.emplace(path, std::unique_ptr<mjModel, Delete>(m)).first;
  }
  return mj_copyModel(nullptr, it->second.get());
}

}  // namespace hndp::rl
