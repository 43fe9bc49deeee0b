// The task registry: each <name>_task.cpp adds itself (HNDP_REGISTER_TASK).
#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

#include "hndp/trainer/task.h"

namespace hndp::trainer {

const char* SplitName(Split split) { return split == Split::kTrain ? "train" : "test"; }

std::optional<Split> FindSplit(std::string_view text) {
  if (text == "train") return Split::kTrain;
  if (text == "test") return Split::kTest;
  return std::nullopt;
}

std::string UnknownSplitMessage(std::string_view text) {
  return "split '" + std::string(text) + "' is not one of: train, test";
}

namespace {

// By name, so TaskNames() is sorted whatever order the files registered in.
std::map<std::string, TaskRegistration, std::less<>>& Registry() {
  static std::map<std::string, TaskRegistration, std::less<>> tasks;
  return tasks;
}

}  // namespace

TaskRegistrar::TaskRegistrar(const TaskRegistration& task) { Registry().emplace(task.name, task); }

std::vector<std::string> TaskNames() {
  std::vector<std::string> names;
  for (const auto& [name, task] : Registry()) names.push_back(name);
  return names;
}

bool HasTask(std::string_view name) { return Registry().count(name) > 0; }

std::unique_ptr<Task> MakeTask(std::string_view name) {
  const auto it = Registry().find(name);
  if (it != Registry().end()) return it->second.make();
  throw std::invalid_argument(UnknownTaskMessage(name));
}

std::string UnknownTaskMessage(std::string_view name) {
  std::string known;
  for (const auto& n : TaskNames()) known += (known.empty() ? "" : ", ") + n;
  return "unknown task '" + std::string(name) + "' (known: " + known + ")";
}

nlohmann::json TaskTrainingDefaults(const std::string& name, bool digit_labels,
                                    const std::string& budget) {
  const TaskRegistration* task = nullptr;
  if (const auto it = Registry().find(name);
      it != Registry().end() && it->second.digit_labels == digit_labels) {
    task = &it->second;
  } else if (digit_labels) {
    for (const auto& [n, t] : Registry())
      if (t.digit_labels) task = &t;
  }
  if (!task || !task->training_defaults) return nlohmann::json::object();
  return task->training_defaults(budget);
}

}  // namespace hndp::trainer
