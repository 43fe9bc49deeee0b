// Hostile but realistic input across the CLI (issue 33, docs/FORMATS.md
// "Bad input"): each case is a command on a damaged file or an absurd flag,
// the exit code it must end with and the words its one error line must hold.
// Shared inputs (a model, a dataset, a recording) are made once per suite;
// every case gets a fresh folder.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hndp/model_builder.h"
#include "run_command.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using hndp::test::CommandResult;
using hndp::test::Contains;
using hndp::test::ReadFile;
using nlohmann::json;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

json ReadJson(const std::string& path) { return json::parse(ReadFile(path)); }
void WriteJson(const std::string& path, const json& j) { WriteText(path, j.dump(2)); }

uint32_t Crc32(const std::string& s) {
  uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : s) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

std::string Be32(uint32_t v) { return {char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; }

// A PNG whose header declares w x h RGB pixels (CRCs right, no pixel data).
std::string PngHeaderOnly(uint32_t w, uint32_t h) {
  auto chunk = [](const std::string& type, const std::string& data) {
    return Be32(uint32_t(data.size())) + type + data + Be32(Crc32(type + data));
  };
  return std::string("\x89PNG\r\n\x1a\n", 8) +
         chunk("IHDR", Be32(w) + Be32(h) + std::string("\x08\x02\x00\x00\x00", 5)) +
         chunk("IEND", "");
}

std::string Chunk(const std::string& type, const std::string& data) {
  return Be32(uint32_t(data.size())) + type + data + Be32(Crc32(type + data));
}

// zlib stream of stored (uncompressed) blocks: PNG image data without zlib.
std::string ZlibStored(const std::string& raw) {
  std::string z("\x78\x01", 2);
  size_t at = 0;
  do {
    const size_t n = std::min<size_t>(raw.size() - at, 65535);
    const bool last = at + n == raw.size();
    z += char(last ? 1 : 0);
    z += char(n & 0xFF), z += char(n >> 8), z += char(~n & 0xFF), z += char((~n >> 8) & 0xFF);
    z += raw.substr(at, n);
    at += n;
  } while (at < raw.size());
  uint32_t a = 1, b = 0;
  for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
  return z + Be32(b << 16 | a);
}

// A PNG with the given IHDR fields, chunks before the image data and the
// filtered rows `raw` (CRCs right).
std::string Png(uint32_t w, uint32_t h, int depth, int colour, const std::string& raw,
                const std::string& before_idat = "", int interlace = 0) {
  const std::string ihdr =
      Be32(w) + Be32(h) + char(depth) + char(colour) + '\0' + '\0' + char(interlace);
  return std::string("\x89PNG\r\n\x1a\n", 8) + Chunk("IHDR", ihdr) + before_idat +
         Chunk("IDAT", ZlibStored(raw)) + Chunk("IEND", "");
}

// `rows` rows of filter type `filter` and `bytes` pixel bytes each.
std::string Rows(int rows, int bytes, char filter = 0) {
  std::string out;
  for (int r = 0; r < rows; ++r) out += filter + std::string(size_t(bytes), '\x80');
  return out;
}

class Hostile : public ::testing::Test {
 protected:
  static inline std::unique_ptr<hndp::test::ScratchDir> shared_;
  std::unique_ptr<hndp::test::ScratchDir> dir_;

  static std::string S(const std::string& n) { return *shared_ / n; }
  std::string D(const std::string& n) const { return *dir_ / n; }

  static CommandResult Hndp(const std::string& args) {
    return hndp::test::RunCommand(std::string(HNDP_EXE) + " " + args);
  }

  static void SetUpTestSuite() {
    shared_ = std::make_unique<hndp::test::ScratchDir>("hndp_hostile_test");
    hndp::ModelSpec spec = hndp::SmallModelSpec(hndp::PandaRobotSpec());
    hndp::FillRandomWeights(&spec, 5);
    ASSERT_TRUE(hndp::WriteModelFile(spec, S("m.hndp")).ok());
    cv::Mat scene(48, 64, CV_8UC3);
    cv::randu(scene, 0, 255);
    ASSERT_TRUE(cv::imwrite(S("scene.png"), scene));
    ASSERT_TRUE(cv::imwrite(S("scene.jpg"), scene));
    const CommandResult rec =
        hndp::test::RunCommand(std::string(HNDP_RUN_EXE) + " --quiet --model " + S("m.hndp") +
                               " --image " + S("scene.png") + " --bus sim --record " + S("rec"));
    ASSERT_EQ(rec.code, 0) << rec.out;
    const CommandResult ds =
        Hndp("sim dataset --task scoop --split train --obs-per-region 1 --out " + S("ds"));
    ASSERT_EQ(ds.code, 0) << ds.out;
    const CommandResult demo =
        Hndp("sim demo --task scoop --split train --region 0 --out " + S("demo.csv"));
    ASSERT_EQ(demo.code, 0) << demo.out;
    WriteText(S("tiny.json"), R"({"budget": "tiny"})");
  }
  static void TearDownTestSuite() { shared_.reset(); }
  void SetUp() override { dir_ = std::make_unique<hndp::test::ScratchDir>("hndp_hostile_case"); }

  // A copy of the shared dataset in this case's folder.
  std::string Dataset() const {
    fs::copy(S("ds"), D("ds"), fs::copy_options::recursive);
    return D("ds");
  }
  std::string EditDataset(const std::function<void(json&)>& edit) const {
    const std::string ds = Dataset();
    json j = ReadJson(ds + "/dataset.json");
    edit(j);
    WriteJson(ds + "/dataset.json", j);
    return ds;
  }
  std::string TrainData(const std::string& ds) const {
    return "train --data " + ds + " --config " + S("tiny.json") + " --out " + D("x.hndp");
  }
  std::string TrainConfig(const std::string& text) const {
    WriteText(D("c.json"), text);
    return "train --task scoop --config " + D("c.json") + " --out " + D("x.hndp");
  }
  std::string Recording() const {
    fs::copy(S("rec"), D("rec"), fs::copy_options::recursive);
    return D("rec");
  }
  std::string FirstImage(const std::string& ds) const {
    return ds + "/" +
           ReadJson(ds + "/dataset.json")["regions"][0]["observations"][0]["image"]
               .get<std::string>();
  }
};

struct Case {
  const char* name;
  std::function<std::string(const Hostile&)> command;  // `hndp` arguments, or "!" + a shell line
  int code;
  std::string want;                                     // in the output
  std::string not_want = "";                            // never in the output
  std::function<void(const Hostile&)> after = nullptr;  // checks on files afterwards
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

// The test body lives in the fixture so the cases can use its helpers.
class HostileCase : public Hostile, public ::testing::WithParamInterface<Case> {
 public:
  using Hostile::D;
  using Hostile::Dataset;
  using Hostile::EditDataset;
  using Hostile::FirstImage;
  using Hostile::Recording;
  using Hostile::S;
  using Hostile::TrainConfig;
  using Hostile::TrainData;
};

TEST_P(HostileCase, EndsAsDocumented) {
  const Case& c = GetParam();
  const std::string cmd = c.command(*this);
  const CommandResult r = cmd[0] == '!' ? hndp::test::RunCommand(cmd.substr(1)) : Hndp(cmd);
  EXPECT_EQ(r.code, c.code) << cmd << "\n" << r.out;
  EXPECT_TRUE(Contains(r.out, c.want)) << "want: " << c.want << "\n" << r.out;
  if (!c.not_want.empty()) {
    EXPECT_FALSE(Contains(r.out, c.not_want)) << r.out;
  }
  // One line, ours: no library warnings around it, never "internal error".
  EXPECT_FALSE(Contains(r.out, "internal error")) << r.out;
  EXPECT_FALSE(Contains(r.out, "[ WARN")) << r.out;
  EXPECT_FALSE(Contains(r.out, "libpng")) << r.out;
  if (c.after) c.after(*this);
}

using H = const Hostile&;
const HostileCase& Of(H h) { return static_cast<const HostileCase&>(h); }

// ---------------------------------------------------------------- security

const Case kSecurity[] = {
    {"ReplayPlotsIsNoShell",
     [](H h) {
       return "!cd " + Of(h).D("") + " && " + HNDP_EXE + " replay --model " + Of(h).S("m.hndp") +
              " --recording " + Of(h).S("rec") + " --plots \"pl'; touch INJECTED; echo '\"";
     },
     0, "summary: 1 run: 1 passed", "",
     [](H h) {
       EXPECT_FALSE(fs::exists(Of(h).D("INJECTED")));
       EXPECT_TRUE(fs::is_directory(Of(h).D("pl'; touch INJECTED; echo '")));
     }},
    {"ReplayPlotsOnAFile",
     [](H h) {
       WriteText(Of(h).D("file"), "x");
       return "replay --model " + Of(h).S("m.hndp") + " --recording " + Of(h).S("rec") +
              " --plots " + Of(h).D("file");
     },
     2, "exists and is not a folder", "mkdir"},
    {"DatasetDemoDotDot",
     [](H h) {
       return Of(h).TrainData(Of(h).EditDataset(
           [](json& j) { j["regions"][0]["demo"] = "../../../../../../../../etc/passwd"; }));
     },
     2,
     "regions[0].demo: '../../../../../../../../etc/passwd' must be a path inside the dataset "
     "folder",
     "root:"},
    {"DatasetDemoAbsolute",
     [](H h) {
       return Of(h).TrainData(
           Of(h).EditDataset([](json& j) { j["regions"][0]["demo"] = "/etc/passwd"; }));
     },
     2, "regions[0].demo: '/etc/passwd' must be a path inside the dataset folder", "root:"},
    {"DatasetImageAbsolute",
     [](H h) {
       const std::string ds = Of(h).Dataset();
       fs::copy_file(Of(h).FirstImage(ds), Of(h).D("outside.png"));
       json j = ReadJson(ds + "/dataset.json");
       j["regions"][0]["observations"][0]["image"] = Of(h).D("outside.png");
       WriteJson(ds + "/dataset.json", j);
       return Of(h).TrainData(ds);
     },
     2, "outside.png' must be a path inside the dataset folder"},
    {"DatasetImageSymlinkOutside",
     [](H h) {
       const std::string ds = Of(h).Dataset();
       const std::string img = Of(h).FirstImage(ds);
       fs::rename(img, Of(h).D("outside.png"));
       fs::create_symlink("../../outside.png", img);
       return Of(h).TrainData(ds);
     },
     2, "regions[0].observations[0].image: 'images/r00_round0_000.png' must be a path inside"},
    {"DatasetDemoSymlinkOutside",
     [](H h) {
       const std::string ds = Of(h).Dataset();
       fs::rename(ds + "/demos/region_00.csv", Of(h).D("outside.csv"));
       fs::create_symlink("../../outside.csv", ds + "/demos/region_00.csv");
       return Of(h).TrainData(ds);
     },
     2, "regions[0].demo: 'demos/region_00.csv' must be a path inside the dataset folder"},
    {"RecordingImageSymlinkOutside",
     [](H h) {
       const std::string rec = Of(h).Recording();
       fs::rename(rec + "/run-0001/image.png", Of(h).D("scene.png"));  // same bytes, same hash
       fs::create_symlink("../../scene.png", rec + "/run-0001/image.png");
       return "replay --model " + Of(h).S("m.hndp") + " --recording " + rec;
     },
     2, "runs[0].image.file: 'run-0001/image.png' must be a path inside the recording folder"},
    {"RecordingPathEscapeNamesTheField",
     [](H h) {
       const std::string rec = Of(h).Recording();
       json j = ReadJson(rec + "/recording.json");
       j["runs"][0]["stream"]["file"] = "../x.csv";
       WriteJson(rec + "/recording.json", j);
       return "replay --model " + Of(h).S("m.hndp") + " --recording " + rec;
     },
     2, "runs[0].stream.file: '../x.csv' must be a path inside the recording folder"},
    {"PretrainDigitsSymlinkOutside",
     [](H h) {
       fs::create_directories(Of(h).D("digits/3"));
       cv::Mat digit = cv::Mat::zeros(28, 28, CV_8UC1);
       digit(cv::Rect(12, 4, 4, 20)).setTo(255);  // a "1"
       cv::imwrite(Of(h).D("outside.png"), digit);
       fs::create_symlink("../../outside.png", Of(h).D("digits/3/a.png"));
       return "train --task write --config " + Of(h).S("tiny.json") + " --pretrain-digits " +
              Of(h).D("digits") + " --out " + Of(h).D("x.hndp");
     },
     2, "digits/3/a.png: '3/a.png' must be a path inside the digit folder", "",
     [](H h) { EXPECT_FALSE(fs::exists(Of(h).D("x.hndp"))); }},
    {"ConfigPretrainDigitsOutsideItsFolder",
     [](H h) {
       fs::create_directories(Of(h).D("cfg"));
       WriteText(Of(h).D("cfg/c.json"),
                 R"({"budget": "tiny", "pretrain_digits": ["mnist", "../../digits"]})");
       return "train --task write --config " + Of(h).D("cfg/c.json") + " --out " +
              Of(h).D("x.hndp");
     },
     2,
     "c.json: field 'pretrain_digits[1]': '../../digits' must be a folder inside the config's "
     "folder"},
};
INSTANTIATE_TEST_SUITE_P(Security, HostileCase, ::testing::ValuesIn(kSecurity),
                         [](const auto& i) { return std::string(i.param.name); });

// ------------------------------------------- wrong exit codes, unbounded work

const Case kBounds[] = {
    {"InferImageHeaderBomb",
     [](H h) {
       WriteText(Of(h).D("bomb.png"), PngHeaderOnly(100000, 100000));
       return "infer --model " + Of(h).S("m.hndp") + " --image " + Of(h).D("bomb.png") +
              " --joints 0,-0.785,0,-2.356,0,1.571,0.785 --out " + Of(h).D("o.csv");
     },
     2, "bomb.png: image header says 100000x100000; images must be 1..8192 pixels a side"},
    {"StreamImageHeaderBomb",
     [](H h) {
       WriteText(Of(h).D("bomb.png"), PngHeaderOnly(100000, 100000));
       return "stream --model " + Of(h).S("m.hndp") + " --image " + Of(h).D("bomb.png") +
              " --bus sim --virtual-time";
     },
     2, "bomb.png: image header says 100000x100000"},
    {"DatasetImageHeaderBomb",
     [](H h) {
       const std::string ds = Of(h).Dataset();
       WriteText(Of(h).FirstImage(ds), PngHeaderOnly(100000, 100000));
       return Of(h).TrainData(ds);
     },
     2, "r00_round0_000.png: image header says 100000x100000"},
    {"EvalImagesHeaderBomb",
     [](H h) {
       fs::create_directories(Of(h).D("digits/3"));
       WriteText(Of(h).D("digits/3/a.png"), PngHeaderOnly(100000, 100000));
       hndp::test::RunCommand(std::string(HNDP_EXE) + " model init --task write --seed 3 --out " +
                              Of(h).D("w.hndp"));
       return "eval --task write --model " + Of(h).D("w.hndp") + " --images " + Of(h).D("digits");
     },
     2, "digits/3/a.png: image header says 100000x100000"},
    {"DatasetNoObservations",
     [](H h) {
       return Of(h).TrainData(
           Of(h).EditDataset([](json& j) { j["regions"][0]["observations"] = json::array(); }));
     },
     2, "regions[0].observations: expected a non-empty array"},
    {"ConfigKernelLargerThanCeiling",
     [](H h) { return Of(h).TrainConfig(R"({"convs":[[16,100,1]]})"); }, 2,
     "field 'convs[0]': kernel must be in [1, 31], got 100"},
    {"ConfigImageHuge", [](H h) { return Of(h).TrainConfig(R"({"image":100000})"); }, 2,
     "field 'image': must be in [0, 1024], got 100000"},
    {"ConfigRobustLossScale",
     [](H h) { return Of(h).TrainConfig(R"({"robust_loss":"huber:abc"})"); }, 2,
     "field 'robust_loss': robust loss 'huber:abc': scale must be a number > 0"},
    {"ConfigBasisHuge", [](H h) { return Of(h).TrainConfig(R"({"n_basis":100000})"); }, 2,
     "field 'n_basis': must be in [2, 500], got 100000"},
    {"StreamHoldHuge",
     [](H h) {
       return "stream --trajectory " + Of(h).S("demo.csv") + " --bus sim --virtual-time --hold 1e9";
     },
     2, "--hold: must be in [0, 600], got 1000000000 s"},
    {"StreamPeriodHuge",
     [](H h) {
       WriteText(Of(h).D("k.csv"),
                 "k,q_0,q_1,q_2,q_3,q_4,q_5,q_6\n0,0,-0.785,0,-2.356,0,1.571,0.785\n"
                 "1,0,-0.785,0,-2.356,0,1.571,0.785\n");
       return "stream --trajectory " + Of(h).D("k.csv") + " --bus sim --virtual-time --period 1e9";
     },
     2, "--period: must be in [0.0001, 1], got 1000000000 s"},
    {"StreamPeriodZeroBlamesTheFlag",
     [](H h) {
       WriteText(Of(h).D("k.csv"),
                 "k,q_0,q_1,q_2,q_3,q_4,q_5,q_6\n0,0,-0.785,0,-2.356,0,1.571,0.785\n"
                 "1,0,-0.785,0,-2.356,0,1.571,0.785\n");
       return "stream --trajectory " + Of(h).D("k.csv") + " --bus sim --virtual-time --period 0";
     },
     2, "--period: must be in [0.0001, 1], got 0 s", "k.csv"},
    {"SimDatasetOutIsAFile",
     [](H h) {
       WriteText(Of(h).D("file"), "x");
       return "sim dataset --task scoop --out " + Of(h).D("file");
     },
     2, "file: exists and is not a folder"},
    {"SimDatasetOutIsSomeoneElsesFolder",
     [](H h) {
       fs::create_directories(Of(h).D("mine"));
       WriteText(Of(h).D("mine/notes.txt"), "keep me");
       return "sim dataset --task scoop --out " + Of(h).D("mine");
     },
     2, "a folder that is not a dataset (no dataset.json); not replacing it", "",
     [](H h) { EXPECT_EQ(ReadFile(Of(h).D("mine/notes.txt")), "keep me"); }},
    {"SimDatasetObservationsHuge",
     [](H h) {
       return "sim dataset --task scoop --obs-per-region 1000000000 --out " + Of(h).D("d");
     },
     2, "--obs-per-region: must be in [1, 10000], got 1000000000", "",
     [](H h) { EXPECT_FALSE(fs::exists(Of(h).D("d"))); }},
    {"DmpRolloutBasisHuge",
     [](H h) {
       json w = json::array({std::vector<double>(4097, 0.0)});
       WriteJson(Of(h).D("p.json"), {{"dof", 1},
                                     {"n_basis", 4097},
                                     {"points", 350},
                                     {"substeps", 350},
                                     {"substeps_per_point", 1},
                                     {"a_x", 1},
                                     {"a_z", 25},
                                     {"tau", 1},
                                     {"forcing", "scaled"},
                                     {"w", w},
                                     {"goal", {1}},
                                     {"y0", {0}},
                                     {"dy0", {0}}});
       return "dmp rollout --params " + Of(h).D("p.json") + " --out " + Of(h).D("o.csv");
     },
     2, "n_basis must be in [2, 1000]"},
    {"DmpRolloutTauTiny",
     [](H h) {
       WriteJson(Of(h).D("p.json"), {{"dof", 1},
                                     {"n_basis", 3},
                                     {"points", 350},
                                     {"substeps", 350},
                                     {"substeps_per_point", 1},
                                     {"a_x", 1},
                                     {"a_z", 25},
                                     {"tau", 1e-300},
                                     {"forcing", "scaled"},
                                     {"w", {{1, 2, 3}}},
                                     {"goal", {1}},
                                     {"y0", {0}},
                                     {"dy0", {0}}});
       return "dmp rollout --params " + Of(h).D("p.json") + " --out " + Of(h).D("o.csv");
     },
     2, "tau must be in [0.001, 1000]", "",
     [](H h) { EXPECT_FALSE(fs::exists(Of(h).D("o.csv"))); }},
    {"DmpFitBasisHuge",
     [](H h) {
       return "dmp fit --demo " + Of(h).S("demo.csv") + " --basis 100000 --out " +
              Of(h).D("p.json");
     },
     2, "n_basis must be in [2, 1000]"},
    {"DmpFitIterationsNegative",
     [](H h) {
       return "dmp fit --demo " + Of(h).S("demo.csv") + " --max-iterations -1 --out " +
              Of(h).D("p.json");
     },
     2, "--max-iterations: must be in [1, 100000], got -1", "Invalid configuration"},
    {"ConfigRegionsAboveTheTask",
     [](H h) { return Of(h).TrainConfig(R"({"budget": "tiny", "regions": 1000})"); }, 2,
     "config field 'regions': 1000, but scoop has 18 training regions"},
    {"ConfigRegionsAboveTheDataset",
     [](H h) {
       WriteText(Of(h).D("c.json"), R"({"budget": "tiny", "regions": 19})");
       return "train --data " + Of(h).Dataset() + " --config " + Of(h).D("c.json") + " --out " +
              Of(h).D("x.hndp");
     },
     2, "config field 'regions': 19, but ", "",
     [](H h) { EXPECT_FALSE(fs::exists(Of(h).D("x.hndp"))); }},
    {"ConfigPretrainDigitsTooMany",
     [](H h) {
       json c = {{"pretrain_digits", std::vector<std::string>(17, "mnist")}};
       return Of(h).TrainConfig(c.dump());
     },
     2, "field 'pretrain_digits': expected 1..16 entries"},
    {"ConfigNestedDeepIsNoStackOverflow",
     [](H h) {
       return Of(h).TrainConfig(R"({"rounds": )" + std::string(100000, '[') +
                                std::string(100000, ']') + "}");
     },
     2, "c.json: arrays and objects nested more than 64 deep"},
    {"DatasetNestedDeepIsNoStackOverflow",
     [](H h) {
       const std::string ds = Of(h).Dataset();
       WriteText(ds + "/dataset.json", R"({"schema_version": )" + std::string(100000, '[') +
                                           std::string(100000, ']') + "}");
       return Of(h).TrainData(ds);
     },
     2, "dataset.json: arrays and objects nested more than 64 deep"},
    {"DmpParamsNestedDeepIsNoStackOverflow",
     [](H h) {
       WriteText(Of(h).D("p.json"),
                 R"({"dof": )" + std::string(100000, '[') + std::string(100000, ']') + "}");
       return "dmp rollout --params " + Of(h).D("p.json") + " --out " + Of(h).D("o.csv");
     },
     2, "p.json: arrays and objects nested more than 64 deep"},
    {"ConfigNumberPastDoubleRange",
     [](H h) { return Of(h).TrainConfig(R"({"budget": "tiny", "epochs": 1e400})"); }, 2,
     "c.json: number overflow parsing '1e400'"},
    {"BusConfigNumberPastDoubleRange",
     [](H h) {
       WriteText(Of(h).D("bus.json"), R"({"bitrate": 1e400, "joints": []})");
       return std::string("!") + HNDP_RUN_EXE + " --model " + Of(h).S("m.hndp") + " --image " +
              Of(h).S("scene.png") + " --bus sim --bus-config " + Of(h).D("bus.json");
     },
     2, "bus.json: number overflow parsing '1e400'", "terminate"},
};
INSTANTIATE_TEST_SUITE_P(Bounds, HostileCase, ::testing::ValuesIn(kBounds),
                         [](const auto& i) { return std::string(i.param.name); });

// ---------------------------------------------------------- silent acceptance

std::string Truncated(const std::string& from, const std::string& to) {
  const std::string bytes = ReadFile(from);
  WriteText(to, bytes.substr(0, bytes.size() / 2));
  return to;
}

const Case kSilent[] = {
    {"InferTruncatedJpeg",
     [](H h) {
       return "infer --model " + Of(h).S("m.hndp") + " --image " +
              Truncated(Of(h).S("scene.jpg"), Of(h).D("t.jpg")) +
              " --joints 0,-0.785,0,-2.356,0,1.571,0.785 --out " + Of(h).D("o.csv");
     },
     2, "t.jpg: truncated JPEG (no end-of-image marker)", "",
     [](H h) { EXPECT_FALSE(fs::exists(Of(h).D("o.csv"))); }},
    {"StreamTruncatedJpeg",
     [](H h) {
       return "stream --model " + Of(h).S("m.hndp") + " --image " +
              Truncated(Of(h).S("scene.jpg"), Of(h).D("t.jpg")) + " --bus sim --virtual-time";
     },
     2, "t.jpg: truncated JPEG"},
    {"InferTruncatedPng",
     [](H h) {
       return "infer --model " + Of(h).S("m.hndp") + " --image " +
              Truncated(Of(h).S("scene.png"), Of(h).D("t.png")) +
              " --joints 0,-0.785,0,-2.356,0,1.571,0.785 --out " + Of(h).D("o.csv");
     },
     2, "t.png: truncated PNG"},
    {"EvalImagesTruncatedJpeg",
     [](H h) {
       fs::create_directories(Of(h).D("digits/3"));
       Truncated(Of(h).S("scene.jpg"), Of(h).D("digits/3/a.jpg"));
       hndp::test::RunCommand(std::string(HNDP_EXE) + " model init --task write --seed 3 --out " +
                              Of(h).D("w.hndp"));
       return "eval --task write --model " + Of(h).D("w.hndp") + " --images " + Of(h).D("digits");
     },
     2, "digits/3/a.jpg: truncated JPEG"},
    {"DatasetImageTooSmall",
     [](H h) {
       const std::string ds = Of(h).Dataset();
       cv::imwrite(Of(h).FirstImage(ds), cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3)));
       return Of(h).TrainData(ds);
     },
     2, "regions[0].observations[0].image: images/r00_round0_000.png is 1x1x3, task.image says"},
    {"DatasetImageGray",
     [](H h) {
       const std::string ds = Of(h).Dataset();
       const json j = ReadJson(ds + "/dataset.json");
       const int w = j["task"]["image"]["width"], hh = j["task"]["image"]["height"];
       cv::imwrite(Of(h).FirstImage(ds), cv::Mat(hh, w, CV_8UC1, cv::Scalar(9)));
       return Of(h).TrainData(ds);
     },
     2, "x1, task.image says"},
    {"DatasetImageWidthHuge",
     [](H h) {
       return Of(h).TrainData(
           Of(h).EditDataset([](json& j) { j["task"]["image"]["width"] = 1000000000; }));
     },
     2, "task.image.width: must be in [1, 8192], got 1000000000"},
    {"DatasetDemoOutsideJointLimits",
     [](H h) {
       const std::string ds = Of(h).Dataset();
       std::string csv = ReadFile(ds + "/demos/region_00.csv");
       const size_t row = csv.find('\n') + 1, comma = csv.find(',', row);
       csv.replace(comma + 1, csv.find(',', comma + 1) - comma - 1, "100");
       WriteText(ds + "/demos/region_00.csv", csv);
       return Of(h).TrainData(ds);
     },
     2, "regions[0].demo: demos/region_00.csv:2: j1 = 100 rad is outside the robot's limits ["},
    {"DatasetDemoHugeValueNamedAtLoad",
     [](H h) {
       const std::string ds = Of(h).Dataset();
       std::string csv = ReadFile(ds + "/demos/region_00.csv");
       const size_t row = csv.find('\n', csv.find('\n') + 1) + 1, comma = csv.find(',', row);
       csv.replace(comma + 1, csv.find(',', comma + 1) - comma - 1, "1e308");
       WriteText(ds + "/demos/region_00.csv", csv);
       return Of(h).TrainData(ds);
     },
     2, "demos/region_00.csv:3: j1 = 1e+308 rad is outside the robot's limits", "NaN"},
    {"DatasetJointStateOutsideLimits",
     [](H h) {
       return Of(h).TrainData(Of(h).EditDataset(
           [](json& j) { j["regions"][0]["observations"][0]["joint_state"][0] = 100; }));
     },
     2, "regions[0].observations[0].joint_state[0]: outside the robot's limits: must be in ["},
    {"DatasetDuplicateRegionId",
     [](H h) {
       return Of(h).TrainData(Of(h).EditDataset([](json& j) { j["regions"][1]["id"] = 0; }));
     },
     2, "regions[1].id: 0 is already used by another region"},
    {"DatasetNegativeRegionId",
     [](H h) {
       return Of(h).TrainData(Of(h).EditDataset([](json& j) { j["regions"][0]["id"] = -1; }));
     },
     2, "regions[0].id: must be in [0, 999], got -1"},
    {"DatasetDuplicateRegionName",
     [](H h) {
       return Of(h).TrainData(
           Of(h).EditDataset([](json& j) { j["regions"][1]["name"] = j["regions"][0]["name"]; }));
     },
     2, "regions[1].name: 'train-00' is already used by another region"},
    {"DatasetUnknownFormat",
     [](H h) {
       return Of(h).TrainData(Of(h).EditDataset([](json& j) { j["format"] = "hndp-dataset-v9"; }));
     },
     2, "dataset.json: format: expected \"hndp-dataset\", got \"hndp-dataset-v9\""},
    {"DatasetNegativeRound",
     [](H h) {
       return Of(h).TrainData(
           Of(h).EditDataset([](json& j) { j["regions"][0]["observations"][0]["round"] = -5; }));
     },
     2, "regions[0].observations[0].round: must be >= 0, got -5"},
    {"DatasetDuplicateKey",
     [](H h) {
       const std::string ds = Of(h).Dataset();
       std::string text = ReadFile(ds + "/dataset.json");
       text.insert(text.find('{') + 1, "\"schema_version\": 1,");
       WriteText(ds + "/dataset.json", text);
       return Of(h).TrainData(ds);
     },
     2, "dataset.json: key 'schema_version' given twice in one object"},
    {"ConfigEpochsHugeInteger",
     [](H h) { return Of(h).TrainConfig(R"({"epochs":1000000000000})"); }, 2,
     "field 'epochs': must be in [0, 100000], got 1000000000000"},
    {"ConfigRoundsHuge", [](H h) { return Of(h).TrainConfig(R"({"rounds":1e9})"); }, 2,
     "field 'rounds': expected an integer in [1, 100], got 1000000000.0"},
    {"ConfigDuplicateKey", [](H h) { return Of(h).TrainConfig(R"({"epochs":3,"epochs":4})"); }, 2,
     "c.json: key 'epochs' given twice in one object"},
    {"StreamBusLoadNegative",
     [](H h) {
       return "stream --trajectory " + Of(h).S("demo.csv") +
              " --bus sim --virtual-time --max-bus-load -1";
     },
     2, "--max-bus-load"},
    {"StreamPriorityHuge",
     [](H h) {
       return "stream --trajectory " + Of(h).S("demo.csv") +
              " --bus sim --virtual-time --rt-priority 200";
     },
     2, "--rt-priority", "CAP_SYS_NICE"},
    {"TrainMaxEpochsZero",
     [](H h) { return Of(h).TrainConfig(R"({"budget":"tiny"})") + " --max-epochs 0"; }, 2,
     "--max-epochs"},
    {"TrainMaxEpochsNegative",
     [](H h) { return Of(h).TrainConfig(R"({"budget":"tiny"})") + " --max-epochs -1"; }, 2,
     "--max-epochs"},
    {"TrainResumeWithoutCheckpointDir",
     [](H h) { return Of(h).TrainConfig(R"({"budget":"tiny"})") + " --resume"; }, 2,
     "--resume needs --checkpoint-dir D"},
    {"TrainResumeWithoutCheckpoint",
     [](H h) {
       return Of(h).TrainConfig(R"({"budget":"tiny"})") + " --resume --checkpoint-dir " +
              Of(h).D("none");
     },
     2, "none/train.ckpt: no checkpoint to continue from"},
    {"TrainSeedNegative",
     [](H h) { return Of(h).TrainConfig(R"({"budget":"tiny"})") + " --seed -1"; }, 2, "--seed"},
    {"TrainRoundNegative",
     [](H h) { return Of(h).TrainConfig(R"({"budget":"tiny"})") + " --round -1"; }, 2, "--round",
     "go with --round k"},
    {"BusConfigDuplicateJointName",
     [](H h) {
       json cfg = ReadJson(HNDP_BRIDGE_CONFIG);
       cfg["joints"][1]["name"] = cfg["joints"][0]["name"];
       WriteJson(Of(h).D("bus.json"), cfg);
       return "stream --trajectory " + Of(h).S("demo.csv") + " --bus sim --virtual-time --config " +
              Of(h).D("bus.json");
     },
     2, "joints[1].name: 'j1' is already used by joints[0]"},
    {"BusConfigWrongJointNames",
     [](H h) {
       json cfg = ReadJson(HNDP_BRIDGE_CONFIG);
       cfg["joints"][0]["name"] = "a1";
       WriteJson(Of(h).D("bus.json"), cfg);
       return "stream --model " + Of(h).S("m.hndp") + " --image " + Of(h).S("scene.png") +
              " --bus sim --virtual-time --config " + Of(h).D("bus.json");
     },
     2, "bus.json: joints[0].name: 'a1', the model's joint 0 is 'j1'"},
    {"ReplayNoRuns",
     [](H h) {
       const std::string rec = Of(h).Recording();
       json j = ReadJson(rec + "/recording.json");
       j["runs"] = json::array();
       WriteJson(rec + "/recording.json", j);
       return "replay --model " + Of(h).S("m.hndp") + " --recording " + rec;
     },
     2, "no runs to replay", "-> ok"},
    {"EvalModelFailingScenesExitsOne",
     [](H h) {
       hndp::test::RunCommand(std::string(HNDP_EXE) + " model init --task scoop --seed 3 --out " +
                              Of(h).D("s.hndp"));
       return "eval --task scoop --model " + Of(h).D("s.hndp") + " --split test --trials 1";
     },
     1, "scoop test: 0/10 succeeded"},
    {"InferTiffRefused",
     [](H h) {
       cv::imwrite(Of(h).D("scene.tiff"), cv::imread(Of(h).S("scene.png")));
       return "infer --model " + Of(h).S("m.hndp") + " --image " + Of(h).D("scene.tiff") +
              " --joints 0,-0.785,0,-2.356,0,1.571,0.785 --out " + Of(h).D("o.csv");
     },
     2,
     "scene.tiff: TIFF images are not read (nothing checks them before decoding); convert to PNG",
     "", [](H h) { EXPECT_FALSE(fs::exists(Of(h).D("o.csv"))); }},
    {"DatasetWebpRefused",
     [](H h) {
       const std::string ds = Of(h).Dataset();
       std::vector<uint8_t> webp;
       cv::imencode(".webp", cv::imread(Of(h).FirstImage(ds)), webp);
       WriteText(Of(h).FirstImage(ds), std::string(webp.begin(), webp.end()));
       return Of(h).TrainData(ds);
     },
     2, "r00_round0_000.png: WebP images are not read"},
    {"EvalImagesWebpRefusedBeforeWork",
     [](H h) {
       fs::create_directories(Of(h).D("digits/3"));
       cv::imwrite(Of(h).D("digits/3/a.webp"), cv::Mat(28, 28, CV_8UC1, cv::Scalar(0)));
       hndp::test::RunCommand(std::string(HNDP_EXE) + " model init --task write --seed 3 --out " +
                              Of(h).D("w.hndp"));
       return "eval --task write --model " + Of(h).D("w.hndp") + " --images " + Of(h).D("digits");
     },
     2, "digits/3/a.webp: TIFF and WebP images are not read"},
};
INSTANTIATE_TEST_SUITE_P(Silent, HostileCase, ::testing::ValuesIn(kSilent),
                         [](const auto& i) { return std::string(i.param.name); });

// ------------------------------------------------- half-written output, order

const Case kOrder[] = {
    {"InferPlotFolderMissingWritesNothing",
     [](H h) {
       return "infer --model " + Of(h).S("m.hndp") + " --image " + Of(h).S("scene.png") +
              " --joints 0,-0.785,0,-2.356,0,1.571,0.785 --out " + Of(h).D("o.csv") + " --plot " +
              Of(h).D("nodir/p.png");
     },
     2, "--plot ", "", [](H h) { EXPECT_FALSE(fs::exists(Of(h).D("o.csv"))); }},
    {"TrainOutFolderMissingFailsFirst",
     [](H h) {
       return "train --task scoop --config " + Of(h).S("tiny.json") + " --out " +
              Of(h).D("nodir/x.hndp");
     },
     2, "does not exist", "round 1"},
    {"TrainOutIsAFolder",
     [](H h) {
       return "train --task scoop --config " + Of(h).S("tiny.json") + " --out " + Of(h).D("");
     },
     2, "is a folder, expected a file name", "round 1"},
    {"SimDatasetReplacesWhole",
     [](H h) {
       hndp::test::RunCommand(std::string(HNDP_EXE) +
                              " sim dataset --task scoop --obs-per-region 2 --out " + Of(h).D("d"));
       return "sim dataset --task scoop --obs-per-region 1 --out " + Of(h).D("d");
     },
     0, "18 regions, 18 observations", "",
     [](H h) {
       EXPECT_TRUE(fs::exists(Of(h).D("d/images/r00_round0_000.png")));
       EXPECT_FALSE(fs::exists(Of(h).D("d/images/r00_round0_001.png")));  // nothing old left
       for (const auto& e : fs::directory_iterator(Of(h).D("")))
         EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
     }},
    {"HndpRunRecordIsAFile",
     [](H h) {
       WriteText(Of(h).D("file"), "x");
       return std::string("!") + HNDP_RUN_EXE + " --model " + Of(h).S("m.hndp") + " --image " +
              Of(h).S("scene.png") + " --bus sim --record " + Of(h).D("file");
     },
     2, "--record: ", "drives "},
    {"HndpRunRecordFolderWithoutIndex",
     [](H h) {
       fs::create_directories(Of(h).D("r"));
       return std::string("!") + HNDP_RUN_EXE + " --model " + Of(h).S("m.hndp") + " --image " +
              Of(h).S("scene.png") + " --bus sim --record " + Of(h).D("r");
     },
     2, "recording.json", "drives "},
    {"HndpRunRecordCorrupt",
     [](H h) {
       const std::string rec = Of(h).Recording();
       WriteText(rec + "/recording.json", "{\"format\": ");
       return std::string("!") + HNDP_RUN_EXE + " --model " + Of(h).S("m.hndp") + " --image " +
              Of(h).S("scene.png") + " --bus sim --record " + rec;
     },
     2, "--record: ", "drives "},
    {"HndpRunRecordParentMissing",
     [](H h) {
       return std::string("!") + HNDP_RUN_EXE + " --model " + Of(h).S("m.hndp") + " --image " +
              Of(h).S("scene.png") + " --bus sim --record " + Of(h).D("no/such/rec");
     },
     2, "does not exist", "drives "},
};
INSTANTIATE_TEST_SUITE_P(Order, HostileCase, ::testing::ValuesIn(kOrder),
                         [](const auto& i) { return std::string(i.param.name); });

// ---------------------------------------------------------- unclear messages

const Case kMessages[] = {
    {"DatasetJsonIsAFolder",
     [](H h) {
       fs::create_directories(Of(h).D("ds/dataset.json"));
       return Of(h).TrainData(Of(h).D("ds"));
     },
     2, "dataset.json: is a folder, expected a JSON file", "invalid JSON"},
    {"ConfigIsAFolder",
     [](H h) {
       return "train --task scoop --config " + Of(h).D("") + " --out " + Of(h).D("x.hndp");
     },
     2, "is a folder, expected a JSON file", "JSON ("},
    {"InferMissingImageNoOpenCvWarning",
     [](H h) {
       return "infer --model " + Of(h).S("m.hndp") + " --image " + Of(h).D("missing.png") +
              " --joints 0,-0.785,0,-2.356,0,1.571,0.785 --out " + Of(h).D("o.csv");
     },
     2, "missing.png: missing"},
    {"InferBadCrcPng",
     [](H h) {
       std::string png = ReadFile(Of(h).S("scene.png"));
       png[png.size() / 2] ^= 0x55;  // inside IDAT
       WriteText(Of(h).D("crc.png"), png);
       return "infer --model " + Of(h).S("m.hndp") + " --image " + Of(h).D("crc.png") +
              " --joints 0,-0.785,0,-2.356,0,1.571,0.785 --out " + Of(h).D("o.csv");
     },
     2, "crc.png: corrupt PNG (bad CRC in chunk IDAT)"},
    {"InferZeroSizeImage",
     [](H h) {
       WriteText(Of(h).D("zero.png"), "");
       return "infer --model " + Of(h).S("m.hndp") + " --image " + Of(h).D("zero.png") +
              " --joints 0,-0.785,0,-2.356,0,1.571,0.785 --out " + Of(h).D("o.csv");
     },
     2, "zero.png: empty file"},
    {"InferImageSymlinkLoop",
     [](H h) {
       fs::create_symlink(Of(h).D("loop.png"), Of(h).D("loop.png"));
       return "infer --model " + Of(h).S("m.hndp") + " --image " + Of(h).D("loop.png") +
              " --joints 0,-0.785,0,-2.356,0,1.571,0.785 --out " + Of(h).D("o.csv");
     },
     2, "loop.png: missing (or a broken symlink)"},
};
INSTANTIATE_TEST_SUITE_P(Messages, HostileCase, ::testing::ValuesIn(kMessages),
                         [](const auto& i) { return std::string(i.param.name); });

// ------------------------------------ special files, numbers CLI11 lets by

// A FIFO where a file is expected (made fresh per case).
std::string Fifo(H h, const std::string& name) {
  const std::string path = Of(h).D(name);
  EXPECT_EQ(::mkfifo(path.c_str(), 0644), 0) << path;
  return path;
}

// Still a FIFO afterwards: an atomic write renamed a regular file over it
// (as root, `--out /dev/null` replaced /dev/null).
void StillAFifo(H h) {
  struct stat st;
  ASSERT_EQ(::lstat(Of(h).D("fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

const char* const kFifoRefused = "fifo: not a regular file (a device, FIFO or socket)";
const char* const kFifoKept =
    "fifo: exists and is not a regular file (a device, FIFO or socket): never replaced";

const Case kSpecial[] = {
    {"InferOutIsAFifo",
     [](H h) {
       return "infer --model " + Of(h).S("m.hndp") + " --image " + Of(h).S("scene.png") +
              " --joints 0,-0.785,0,-2.356,0,1.571,0.785 --out " + Fifo(h, "fifo");
     },
     2, kFifoKept, "", StillAFifo},
    {"TrainOutIsAFifoFailsFirst",
     [](H h) {
       return "train --task scoop --config " + Of(h).S("tiny.json") + " --out " + Fifo(h, "fifo");
     },
     2, kFifoKept, "round 1", StillAFifo},
    {"SimRenderOutIsAFifo",  // no check before work: the writer itself refuses, exit 2
     [](H h) { return "sim render --out " + Fifo(h, "fifo"); }, 2, kFifoKept, "", StillAFifo},
    {"StreamBusConfigIsAFifo",
     [](H h) {
       return "stream --trajectory " + Of(h).S("demo.csv") + " --bus sim --virtual-time --config " +
              Fifo(h, "fifo");
     },
     2, kFifoRefused},
    {"TrainConfigIsAFifo",
     [](H h) {
       return "train --task scoop --config " + Fifo(h, "fifo") + " --out " + Of(h).D("x.hndp");
     },
     2, kFifoRefused},
    {"DmpRolloutParamsIsAFifo",
     [](H h) { return "dmp rollout --params " + Fifo(h, "fifo") + " --out " + Of(h).D("r.csv"); },
     2, kFifoRefused},
    {"DmpFitDemoIsAFifo",
     [](H h) { return "dmp fit --demo " + Fifo(h, "fifo") + " --out " + Of(h).D("f.json"); }, 2,
     kFifoRefused},
    {"DmpFitLimitsIsAFifo",
     [](H h) {
       return "dmp fit --demo " + Of(h).S("demo.csv") + " --limits " + Fifo(h, "fifo") + " --out " +
              Of(h).D("f.json");
     },
     2, kFifoRefused},
    {"StreamBusLoadNan",  // CLI11's Range let NaN by: the config's limit was used
     [](H h) {
       return "stream --trajectory " + Of(h).S("demo.csv") +
              " --bus sim --virtual-time --max-bus-load nan";
     },
     2, "hndp: error: --max-bus-load: 'nan' is not a finite decimal number", "bus:"},
    {"DmpFitWeightPenaltyInf",
     [](H h) {
       return "dmp fit --demo " + Of(h).S("demo.csv") + " --weight-penalty inf --out " +
              Of(h).D("f.json");
     },
     2, "hndp: error: --weight-penalty: 'inf' is not a finite decimal number\n"},
    {"DmpFitThreadsAboveTheCoresNoCeresLine",
     [](H h) {
       return "dmp fit --demo " + Of(h).S("demo.csv") + " --threads 256 --max-iterations 2 --out " +
              Of(h).D("f.json");
     },
     0, "wrote ", "InitGoogleLogging"},
    {"InferJointHex",  // strtod read 0x10 as 16 rad
     [](H h) {
       return "infer --model " + Of(h).S("m.hndp") + " --image " + Of(h).S("scene.png") +
              " --joints 0x10,-0.785,0,-2.356,0,1.571,0.785 --out " + Of(h).D("o.csv");
     },
     2, "--joints: item 1 ('0x10') is not a finite number"},
    {"StreamHoldEmpty",  // CLI11 read "" as 0 s
     [](H h) {
       return "stream --trajectory " + Of(h).S("demo.csv") + " --bus sim --virtual-time --hold ''";
     },
     2, "--hold: '' is not a finite decimal number", "bus:"},
    {"SimDemoRegionHex", [](H h) { return "sim demo --region 0x10 --out " + Of(h).D("d.csv"); }, 2,
     "--region: '0x10' is not a finite decimal number"},
    {"ModelInitSeedNegative",  // -1 became 2^64-1
     [](H h) { return "model init --task scoop --seed -1 --out " + Of(h).D("m.hndp"); }, 2,
     "--seed: '-1' is negative"},
    {"EvalTrialsFraction",
     [](H h) { return "eval --task scoop --model " + Of(h).S("m.hndp") + " --trials 1.5"; }, 2,
     "--trials: '1.5' is not a whole number"},
    {"SimDemoRoundNegative", [](H h) { return "sim demo --round -1 --out " + Of(h).D("d.csv"); }, 2,
     "--round: must be in [0, 1000], got -1"},
    {"ExampleDemoSpikesNegative",
     [](H h) { return "dmp example-demo --spikes -1 --out " + Of(h).D("e.csv"); }, 2,
     "--spikes (at most one per row) must be in [0, 701], got -1"},
    {"DemoCsvUtf16IsOnePrintableLine",
     [](H h) {
       WriteText(Of(h).D("u16.csv"), std::string("\xFF\xFEt\0,\0j\0", 8));
       return "dmp fit --demo " + Of(h).D("u16.csv") + " --out " + Of(h).D("f.json");
     },
     2, "found '\xff\xfet\\x00'"},
};
INSTANTIATE_TEST_SUITE_P(Special, HostileCase, ::testing::ValuesIn(kSpecial),
                         [](const auto& i) { return std::string(i.param.name); });

// ------------------------- PNG and JPEG damage libpng/libjpeg printed about

// `infer` on an image file with these bytes.
std::string InferOn(H h, const std::string& name, const std::string& bytes) {
  WriteText(Of(h).D(name), bytes);
  return "infer --model " + Of(h).S("m.hndp") + " --image " + Of(h).D(name) +
         " --joints 0,-0.785,0,-2.356,0,1.571,0.785 --out " + Of(h).D("o.csv");
}

// The header of a real JPEG with its first frame marker and precision changed.
std::string JpegWithFrame(H h, uint8_t marker, uint8_t precision) {
  std::string j = ReadFile(Of(h).S("scene.jpg"));
  const size_t sof = j.find("\xFF\xC0");
  j[sof + 1] = char(marker);
  j[sof + 4] = char(precision);
  return j;
}

void NoOutput(H h) { EXPECT_FALSE(fs::exists(Of(h).D("o.csv"))); }

const Case kImageBytes[] = {
    {"PngValidRgb16AndInterlacedAreRead",  // the checks refuse nothing valid
     [](H h) {
       // Adam7 of 8x8 RGB 8-bit: passes of 1x1, 1x1, 2x1, 2x2, 4x2, 4x4, 8x4 pixels.
       std::string adam7;
       for (auto [w, r] : {std::pair{1, 1}, {1, 1}, {2, 1}, {2, 2}, {4, 2}, {4, 4}, {8, 4}})
         adam7 += Rows(r, 3 * w);
       return std::string("!") + HNDP_EXE + " " +
              InferOn(h, "rgb16.png", Png(16, 8, 16, 2, Rows(8, 6 * 16))) + " && " + HNDP_EXE +
              " " + InferOn(h, "i.png", Png(8, 8, 8, 2, adam7, "", 1));
     },
     0, "(image 8x8"},
    {"PngPaletteWithoutPlte",  // "libpng error: IDAT: Missing PLTE before IDAT"
     [](H h) { return InferOn(h, "p.png", Png(8, 8, 8, 3, Rows(8, 8))); }, 2,
     "p.png: corrupt PNG (a palette image without PLTE before its image data)", "", NoOutput},
    {"PngBadDepthForColourType",
     [](H h) { return InferOn(h, "d.png", Png(8, 8, 3, 0, Rows(8, 3))); }, 2,
     "d.png: corrupt PNG (IHDR: bit depth 3 with colour type 0)", "", NoOutput},
    {"PngTooMuchImageData",  // libpng warned and decoded it: exit 0
     [](H h) { return InferOn(h, "m.png", Png(8, 8, 8, 2, Rows(16, 24))); }, 2,
     "m.png: corrupt PNG (more image data than its header's 8x8 (200 bytes))", "", NoOutput},
    {"PngNotEnoughImageData", [](H h) { return InferOn(h, "s.png", Png(8, 8, 8, 2, Rows(4, 24))); },
     2, "s.png: corrupt PNG (image data ends after 100 of 200 bytes)", "", NoOutput},
    {"PngBadRowFilter",  // "libpng error: bad adaptive filter value"
     [](H h) { return InferOn(h, "f.png", Png(8, 8, 8, 2, Rows(8, 24, 9))); }, 2,
     "f.png: corrupt PNG (bad row filter type 9 at image data byte 0)", "", NoOutput},
    {"PngWidthZero", [](H h) { return InferOn(h, "w.png", Png(0, 8, 8, 2, "")); }, 2,
     "w.png: image header says 0x8", "", NoOutput},
    {"Jpeg12Bit", [](H h) { return InferOn(h, "p12.jpg", JpegWithFrame(h, 0xC1, 12)); }, 2,
     "p12.jpg: 12-bit JPEGs are not read (8-bit only); convert to PNG", "", NoOutput},
    {"JpegArithmeticCoded",  // "Corrupt JPEG data: ... extraneous bytes", then exit 0
     [](H h) { return InferOn(h, "a.jpg", JpegWithFrame(h, 0xC9, 8)); }, 2,
     "a.jpg: arithmetic-coded JPEGs are not read; convert to PNG", "Corrupt JPEG", NoOutput},
    {"JpegLossless", [](H h) { return InferOn(h, "l.jpg", JpegWithFrame(h, 0xC3, 8)); }, 2,
     "l.jpg: lossless JPEGs are not read; convert to PNG", "", NoOutput},
};
INSTANTIATE_TEST_SUITE_P(ImageBytes, HostileCase, ::testing::ValuesIn(kImageBytes),
                         [](const auto& i) { return std::string(i.param.name); });

}  // namespace
