// libFuzzer target: a recording folder (`hndp replay --recording R`,
// `hndp-run --record R` on an existing R, `hndp train --recordings`) read by
// ReadRecording. The input is recording.json, then each file of the folder
// after a line "--- <path> ---" (run-0001/image.png, .../trajectory.csv,
// .../stream.csv); the folder is rebuilt from it for every input. A bad one
// must end in a RecordingError whose message is ours (no "std::" or
// nlohmann exception text leaking out of a catch-all); a recording read has
// the sizes its runs promise.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "fuzz_scratch.h"
#include "hndp/recording.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const hndp::fuzz::ScratchFolder scratch("recording");
  const std::string rec = scratch / "rec";
  std::filesystem::remove_all(rec);
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string mark = "\n--- ";
  size_t at = input.find(mark);
  scratch.Write("rec/recording.json", input.substr(0, at));
  while (at != std::string::npos) {
    const size_t name_end = input.find(" ---\n", at + mark.size());
    if (name_end == std::string::npos) break;
    const std::string name = input.substr(at + mark.size(), name_end - at - mark.size());
    const size_t next = input.find(mark, name_end);
    const std::string body = input.substr(
        name_end + 5, next == std::string::npos ? std::string::npos : next - name_end - 5);
    // Only short plain relative names: the target itself never writes outside
    // its folder. A name it cannot create (a file where a folder is wanted) is
    // skipped: that is the harness, not the reader.
    const bool plain = !name.empty() && name.size() <= 64 && name[0] != '/' &&
                       name.find("..") == std::string::npos &&
                       name.find_first_not_of(
                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                           "0123456789._-/") == std::string::npos;
    if (plain) {
      try {
        scratch.Write("rec/" + name, body);
      } catch (const std::filesystem::filesystem_error&) {
      }
    }
    at = next;
  }
  hndp::Recording r;
  const hndp::RecordingError e = hndp::ReadRecording(rec, &r);
  if (!e.ok()) {
    if (e.message.find("std::") != std::string::npos ||
        e.message.find("json.exception") != std::string::npos)
      std::abort();  // an exception's text, not a message naming the field
    return 0;
  }
  for (const hndp::RecordedRun& run : r.runs) {
    if (run.dof < 1 || size_t(run.dof) != r.header.joint_names.size() ||
        run.trajectory.size() != size_t(run.points) * size_t(run.dof) ||
        run.stream_target.size() != run.stream_actual.size() ||
        run.stream_target.size() != run.stream_time.size() * size_t(run.dof))
      std::abort();
  }
  return 0;
}
