#include "hndp/recording.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scratch_dir.h"

namespace hndp {
namespace {

using Code = RecordingErrorCode;

// Not yet created; every test asks for its own name.
std::string FreshDir(const std::string& name) {
  static const hndp::test::ScratchDir base("hndp_recording");  // removed at exit
  return base / name;
}

std::set<std::string> List(const std::string& dir) {
  std::set<std::string> out;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d))
      if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") out.insert(e->d_name);
    ::closedir(d);
  }
  return out;
}

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

// Replaces the first occurrence of `from` (which must exist) in the file.
void Edit(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = Read(path);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << path;
  text.replace(at, from.size(), to);
  Write(path, text);
}

RecordingHeader Header() {
  RecordingHeader h;
  h.robot_name = "panda";
  h.joint_names = {"j1", "j2", "j3"};
  h.host = "test";
  return h;
}

RecordedRun MakeRun(float offset) {
  RecordedRun r;
  r.started_utc = "2026-12-12T22:05:00.123Z";
  r.source = "scene.png";
  r.image_width = 4;
  r.image_height = 2;
  r.image_channels = 3;
  r.q = {0.1, -0.2, 0.3};
  r.model_name = "small";
  r.model_hash = 0xfedcba9876543210ull;
  r.model_path = "m.hndp";
  r.points = 5;
  r.dof = 3;
  r.period = 0.02;
  for (int p = 0; p < r.points; ++p)
    for (int j = 0; j < r.dof; ++j)
      r.trajectory.push_back(offset + 0.1f * float(p) + 1e-7f * float(j) + 1.0f / 3);
  r.bus = "sim";
  for (int c = 0; c < 4; ++c) {
    r.stream_time.push_back(0.02 * (c + 1) + 3e-6 * c + 1e-9);  // bus time: jitter, ns
    for (int j = 0; j < r.dof; ++j) {
      r.stream_target.push_back(0.5 + 0.01 * c + j);
      r.stream_actual.push_back(0.49 + 0.01 * c + j);
    }
  }
  r.infer_ms = 1.25;
  r.stream_ms = 120;
  r.safety_ok = true;
  r.stream_state = "done";
  r.approved = true;
  return r;
}

const std::vector<uint8_t> kPng = {0x89, 'P', 'N', 'G', 1, 2, 3, 4};

TEST(Recording, RoundTripKeepsEveryValueExactly) {
  const std::string dir = FreshDir("roundtrip");
  std::string id;
  RecordingError e = AppendRun(dir, Header(), MakeRun(0), kPng, &id);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_EQ(id, "run-0001");

  Recording rec;
  e = ReadRecording(dir, &rec);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_EQ(rec.schema_version, kRecordingSchemaVersion);
  EXPECT_EQ(rec.header.joint_names, Header().joint_names);
  ASSERT_EQ(rec.runs.size(), 1u);
  const RecordedRun& r = rec.runs[0];
  const RecordedRun want = MakeRun(0);
  EXPECT_EQ(r.id, "run-0001");
  EXPECT_EQ(r.model_hash, want.model_hash);
  EXPECT_EQ(r.q, want.q);
  EXPECT_TRUE(r.dq.empty());
  EXPECT_EQ(r.trajectory, want.trajectory);  // floats survive the CSV bit for bit
  EXPECT_EQ(r.stream_target, want.stream_target);
  EXPECT_EQ(r.stream_actual, want.stream_actual);
  ASSERT_EQ(r.stream_time.size(), want.stream_time.size());
  for (size_t c = 0; c < want.stream_time.size(); ++c)  // kept to 1 us (RECORDING.md)
    EXPECT_NEAR(r.stream_time[c], want.stream_time[c], 0.5e-6) << "cycle " << c;
  EXPECT_EQ(r.stream_cycles(), 4);
  EXPECT_DOUBLE_EQ(r.period, 0.02);
  EXPECT_TRUE(r.approved);
  EXPECT_EQ(r.stream_state, "done");
  EXPECT_EQ(Read(rec.ImagePath(r)), std::string(kPng.begin(), kPng.end()));
  // t columns: 6 decimals, not 17 significant digits of 0.02 * i.
  const std::string traj = Read(dir + "/run-0001/trajectory.csv");
  EXPECT_EQ(traj.substr(0, traj.find(',', 11) + 1), "t,j1,j2,j3\n0.020000,") << traj;
  EXPECT_NE(traj.find("\n0.060000,"), std::string::npos)
      << traj;  // 3 * 0.02: 0.06000000000000000472
  const std::string stream = Read(dir + "/run-0001/stream.csv");
  EXPECT_NE(stream.find("\n0,0.020000,0.5,"), std::string::npos) << stream;
  EXPECT_NE(stream.find("\n2,0.060006,"), std::string::npos) << stream;
}

TEST(Recording, AppendAddsRunsAndLeavesNoTemporaries) {
  const std::string dir = FreshDir("append");
  ASSERT_TRUE(AppendRun(dir, Header(), MakeRun(0), kPng).ok());
  RecordedRun second = MakeRun(1);
  second.approved = false;
  second.safety_ok = false;
  second.violations = {"joint 1 (j2) point 3: velocity 2.41 > 2.175 rad/s"};
  second.stream_state = "not_streamed";
  second.stream_time.clear();
  second.stream_target.clear();
  second.stream_actual.clear();
  std::string id;
  RecordingError e = AppendRun(dir, Header(), second, kPng, &id);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_EQ(id, "run-0002");
  EXPECT_EQ(List(dir), (std::set<std::string>{"recording.json", "run-0001", "run-0002"}));
  const std::string parent = dir.substr(0, dir.rfind('/'));
  for (const std::string& name : List(parent))
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
  for (const std::string& name : List(dir + "/run-0002")) EXPECT_EQ(name[0] == '.', false) << name;

  Recording rec;
  e = ReadRecording(dir, &rec);
  ASSERT_TRUE(e.ok()) << e.message;
  ASSERT_EQ(rec.runs.size(), 2u);
  EXPECT_EQ(rec.runs[1].violations, second.violations);
  EXPECT_FALSE(rec.runs[1].safety_ok);
  EXPECT_EQ(rec.runs[1].stream_cycles(), 0);
  EXPECT_EQ(rec.runs[1].trajectory, second.trajectory);
}

TEST(Recording, RefusesRunsThatDoNotFitTheRecording) {
  const std::string dir = FreshDir("mismatch");
  ASSERT_TRUE(AppendRun(dir, Header(), MakeRun(0), kPng).ok());
  RecordingHeader other = Header();
  other.joint_names = {"a", "b", "c"};
  RecordingError e = AppendRun(dir, other, MakeRun(0), kPng);
  EXPECT_EQ(e.code, Code::kBadField);
  RecordedRun bad = MakeRun(0);
  bad.trajectory.pop_back();
  e = AppendRun(dir, Header(), bad, kPng);
  EXPECT_EQ(e.code, Code::kBadField) << e.message;
  EXPECT_NE(e.message.find("trajectory"), std::string::npos);
  Recording rec;
  ASSERT_TRUE(ReadRecording(dir, &rec).ok());
  EXPECT_EQ(rec.runs.size(), 1u);
}

TEST(Recording, FailedCreateLeavesNothingBehind) {
  const std::string parent = FreshDir("no_such_parent");
  RecordingError e = AppendRun(parent + "/rec", Header(), MakeRun(0), kPng);
  EXPECT_EQ(e.code, Code::kIoError);
  EXPECT_NE(e.message.find("cannot create"), std::string::npos) << e.message;
  struct stat st;
  EXPECT_NE(::stat(parent.c_str(), &st), 0);
}

// ---- corrupted recordings: each is one named error naming the file

struct Corrupted : ::testing::Test {
  std::string dir;
  void SetUp() override {
    dir = FreshDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    ASSERT_TRUE(AppendRun(dir, Header(), MakeRun(0), kPng).ok());
  }
  RecordingError ReadBack() {
    Recording rec;
    return ReadRecording(dir, &rec);
  }
};

TEST_F(Corrupted, MissingFolderOrIndex) {
  Recording rec;
  RecordingError e = ReadRecording(dir + "-nope", &rec);
  EXPECT_EQ(e.code, Code::kMissingFile);
  EXPECT_STREQ(RecordingErrorName(e.code), "missing_file");
  ::unlink((dir + "/recording.json").c_str());
  e = ReadBack();
  EXPECT_EQ(e.code, Code::kMissingFile);
  EXPECT_NE(e.message.find("recording.json: missing"), std::string::npos) << e.message;
}

TEST_F(Corrupted, TruncatedJson) {
  const std::string text = Read(dir + "/recording.json");
  Write(dir + "/recording.json", text.substr(0, text.size() / 2));
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kBadJson);
  EXPECT_NE(e.message.find("recording.json: parse error"), std::string::npos) << e.message;
}

TEST_F(Corrupted, MissingField) {
  Edit(dir + "/recording.json", "\"content_hash\"", "\"contenthash\"");
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kMissingField);
  EXPECT_NE(e.message.find("runs[0].model.content_hash: missing"), std::string::npos) << e.message;
}

TEST_F(Corrupted, WrongType) {
  Edit(dir + "/recording.json", "\"points\": 5", "\"points\": \"5\"");
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kBadField);
  EXPECT_NE(e.message.find("runs[0].trajectory.points: not an integer"), std::string::npos)
      << e.message;
}

TEST_F(Corrupted, FutureSchemaVersion) {
  Edit(dir + "/recording.json", "\"schema_version\": 1", "\"schema_version\": 7");
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kFutureVersion);
  EXPECT_NE(e.message.find("upgrade hndp"), std::string::npos) << e.message;
}

TEST_F(Corrupted, MissingTrajectoryFile) {
  ::unlink((dir + "/run-0001/trajectory.csv").c_str());
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kMissingFile);
  EXPECT_NE(e.message.find("run-0001/trajectory.csv: missing"), std::string::npos) << e.message;
}

TEST_F(Corrupted, MissingImage) {
  ::unlink((dir + "/run-0001/image.png").c_str());
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kMissingFile);
  EXPECT_NE(e.message.find("run-0001/image.png: missing"), std::string::npos) << e.message;
}

TEST_F(Corrupted, WrongColumnCountNamesTheLine) {
  // Line 3 is the second data row: drop its last cell.
  std::string text = Read(dir + "/run-0001/trajectory.csv");
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  lines[2] = lines[2].substr(0, lines[2].rfind(','));
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  Write(dir + "/run-0001/trajectory.csv", out);
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kWrongColumnCount);
  EXPECT_NE(e.message.find("trajectory.csv:3: 3 columns, expected 4 (t,j1,j2,j3)"),
            std::string::npos)
      << e.message;
}

TEST_F(Corrupted, BadNumber) {
  Edit(dir + "/run-0001/stream.csv", "\n1,", "\n1x,");
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kBadNumber);
  EXPECT_NE(e.message.find("stream.csv:3: column 1 'cycle': '1x' is not a finite number"),
            std::string::npos)
      << e.message;
}

TEST_F(Corrupted, WrongHeader) {
  Edit(dir + "/run-0001/trajectory.csv", "t,j1,j2,j3", "t,j1,j3,j2");
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kBadCsvHeader);
  EXPECT_NE(e.message.find("header 't,j1,j3,j2', expected 't,j1,j2,j3'"), std::string::npos)
      << e.message;
}

TEST_F(Corrupted, TruncatedCsvIsARowCountMismatch) {
  std::string text = Read(dir + "/run-0001/trajectory.csv");
  text.erase(text.rfind('\n', text.size() - 2) + 1);  // drop the last row
  Write(dir + "/run-0001/trajectory.csv", text);
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kRowCountMismatch);
  EXPECT_NE(e.message.find("4 data rows, recording.json says 5"), std::string::npos) << e.message;
}

TEST_F(Corrupted, EditedValueIsAHashMismatch) {
  // A plausible-looking edit of one value: only the hash catches it.
  std::string text = Read(dir + "/run-0001/trajectory.csv");
  const size_t at = text.find("0.333333343");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 11, "0.333333344");
  Write(dir + "/run-0001/trajectory.csv", text);
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kHashMismatch);
  EXPECT_STREQ(RecordingErrorName(e.code), "hash_mismatch");
  EXPECT_NE(e.message.find("trajectory.csv: content changed since it was recorded"),
            std::string::npos)
      << e.message;
}

TEST_F(Corrupted, ReplacedImageIsAHashMismatch) {
  Write(dir + "/run-0001/image.png", "not the same image");
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kHashMismatch);
  EXPECT_NE(e.message.find("image.png"), std::string::npos) << e.message;
}

TEST_F(Corrupted, HugePointCountIsRefusedBeforeAnyAllocation) {
  // 2^30 points once made ReadRecording reserve tens of GB and fail as bad_alloc.
  Edit(dir + "/recording.json", "\"points\": 5", "\"points\": 1073741824");
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kBadField);
  EXPECT_EQ(e.message, dir +
                           "/recording.json: runs[0].trajectory.points: must be in [1, 1000000], "
                           "got 1073741824");
  Edit(dir + "/recording.json", "\"points\": 1073741824", "\"points\": 5");
  Edit(dir + "/recording.json", "\"cycles\": 4", "\"cycles\": 1073741824");
  e = ReadBack();
  EXPECT_EQ(e.code, Code::kBadField);
  EXPECT_EQ(e.message, dir +
                           "/recording.json: runs[0].stream.cycles: must be in [0, 2000000], "
                           "got 1073741824");
}

TEST_F(Corrupted, CountWithinTheCeilingButPastTheFileIsARowCountMismatch) {
  Edit(dir + "/recording.json", "\"points\": 5", "\"points\": 1000000");
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kRowCountMismatch);
  EXPECT_NE(e.message.find("5 data rows, recording.json says 1000000"), std::string::npos)
      << e.message;
}

TEST_F(Corrupted, NumberPastDoubleRangeIsOneLineNamingTheFileAndLine) {
  // nlohmann reports 1e400 as out_of_range (not a parse_error); its text must not leak.
  const std::string text = Read(dir + "/recording.json");
  const size_t at = text.find("\"period\": 0.02");
  ASSERT_NE(at, std::string::npos);
  const int line = 1 + int(std::count(text.begin(), text.begin() + long(at), '\n'));
  Edit(dir + "/recording.json", "\"period\": 0.02", "\"period\": 1e400");
  RecordingError e = ReadBack();
  EXPECT_EQ(e.code, Code::kBadJson);
  EXPECT_EQ(e.message, dir + "/recording.json:" + std::to_string(line) +
                           ": a number past the range of a double");
}

TEST_F(Corrupted, AppendRefusesACorruptedRecordingAndLeavesItAlone) {
  ::unlink((dir + "/run-0001/stream.csv").c_str());
  const std::string before = Read(dir + "/recording.json");
  RecordingError e = AppendRun(dir, Header(), MakeRun(1), kPng);
  EXPECT_EQ(e.code, Code::kMissingFile);
  EXPECT_EQ(Read(dir + "/recording.json"), before);
  EXPECT_EQ(List(dir), (std::set<std::string>{"recording.json", "run-0001"}));
}

TEST(Recording, FileHashIsFnv1a64) {
  // Reference values of FNV-1a 64 (offset basis for "", and "a").
  EXPECT_EQ(RecordingFileHash("", 0), 0xcbf29ce484222325ull);
  EXPECT_EQ(RecordingFileHash("a", 1), 0xaf63dc4c8601ec8cull);
}

}  // namespace
}  // namespace hndp
