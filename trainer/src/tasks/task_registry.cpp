// Task factory by name. A task whose <name>_task.cpp is not in the tree yet
// is reported as unknown instead of breaking the link (see module.cmake).
#include <stdexcept>
#include <string>

#include "hndp/trainer/task.h"

namespace hndp::trainer {

const char* SplitName(Split split) { return split == Split::kTrain ? "train" : "test"; }

Split ParseSplit(std::string_view text) {
  if (text == "train") return Split::kTrain;
  if (text == "test") return Split::kTest;
  throw std::invalid_argument("split '" + std::string(text) + "' is not one of: train, test");
}

std::vector<std::string> TaskNames() {
  std::vector<std::string> names;
#ifdef HNDP_HAVE_POUR_TASK
  names.push_back("pour");
#endif
#ifdef HNDP_HAVE_SCOOP_TASK
  names.push_back("scoop");
#endif
#ifdef HNDP_HAVE_WRITE_TASK
  names.push_back("write");
#endif
  return names;
}

std::unique_ptr<Task> MakeTask(std::string_view name) {
#ifdef HNDP_HAVE_POUR_TASK
  if (name == "pour") return MakePourTask();
#endif
#ifdef HNDP_HAVE_SCOOP_TASK
  if (name == "scoop") return MakeScoopTask();
#endif
#ifdef HNDP_HAVE_WRITE_TASK
  if (name == "write") return MakeWriteTask();
#endif
  std::string known;
  for (const auto& n : TaskNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown task '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace hndp::trainer
