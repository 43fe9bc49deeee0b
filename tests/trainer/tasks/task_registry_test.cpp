// The task registry as the CLI looks user text up in it (no exceptions as
// control flow): names, splits and the messages for unknown ones.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "hndp/trainer/task.h"

namespace hndp::trainer {
namespace {

TEST(TaskRegistry, LooksUpTheRegisteredTasksAndNamesThemWhenUnknown) {
  EXPECT_EQ(TaskNames(), (std::vector<std::string>{"pour", "scoop", "write"}));
  for (const std::string& name : TaskNames()) {
    EXPECT_TRUE(HasTask(name));
    EXPECT_EQ(MakeTask(name)->Name(), name);
  }
  EXPECT_FALSE(HasTask("fly"));
  EXPECT_FALSE(HasTask(""));
  EXPECT_EQ(UnknownTaskMessage("fly"), "unknown task 'fly' (known: pour, scoop, write)");
  EXPECT_THROW(MakeTask("fly"), std::invalid_argument);
}

TEST(TaskRegistry, FindsTheTwoSplitsAndNothingElse) {
  EXPECT_EQ(FindSplit("train"), Split::kTrain);
  EXPECT_EQ(FindSplit("test"), Split::kTest);
  EXPECT_FALSE(FindSplit("Train").has_value());
  EXPECT_FALSE(FindSplit("").has_value());
  EXPECT_EQ(UnknownSplitMessage("val"), "split 'val' is not one of: train, test");
}

}  // namespace
}  // namespace hndp::trainer
