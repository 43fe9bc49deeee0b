// Recordings: what the runtime did on the robot, kept for replay tests and
// round-based training (docs/RECORDING.md).
//
// A recording is a folder:
//   recording.json          schema version, robot, one entry per run (the index)
//   run-0001/image.png      the exact pixels the policy saw (lossless)
//   run-0001/trajectory.csv t,j1..jD   the trajectory the policy produced
//   run-0001/stream.csv     cycle,t,target_j1..,actual_j1..   streamed targets + feedback
//
//   hndp::RecordedRun run;  ... fill in ...
//   hndp::RecordingError e = hndp::AppendRun("recordings/scoop", header, run, png_bytes);
//   hndp::Recording rec;
//   e = hndp::ReadRecording("recordings/scoop", &rec);   // every file checked
//
// Writes are atomic: a new recording is written into a temporary folder that
// is renamed into place; a run added to an existing recording is written into
// a temporary run folder, renamed, and recording.json is replaced last (temp
// file + rename). A crash leaves either the old or the new recording, never a
// half-written one. One writer per recording at a time.
//
// Not on the real-time path: allocates, does I/O, never throws. C++17.
#ifndef HNDP_RECORDING_H_
#define HNDP_RECORDING_H_

#include <cstdint>
#include <string>
#include <vector>

namespace hndp {

// The recording format version this code writes and the newest it reads.
inline constexpr int kRecordingSchemaVersion = 1;

// Ceilings ReadRecording checks before it reads a run's CSVs (a typed
// "points": 1073741824 is a kBadField naming the field, not an allocation):
// as many points as a streamed trajectory CSV may have (docs/BRIDGE.md), and
// that many bus cycles again for the final hold at any rate.
inline constexpr int kMaxRecordedPoints = 1000000;
inline constexpr int kMaxRecordedCycles = 2 * kMaxRecordedPoints;

enum class RecordingErrorCode : int {
  kOk = 0,
  kIoError,           // cannot create/read/write/rename
  kMissingFile,       // recording.json or a file a run refers to is absent
  kBadJson,           // recording.json is not valid JSON
  kMissingField,      // a required field is absent
  kBadField,          // a field has the wrong type or an invalid value
  kFutureVersion,     // written by a newer hndp (schema_version > kRecordingSchemaVersion)
  kBadCsvHeader,      // CSV header is not the expected columns
  kWrongColumnCount,  // a CSV row has a different number of columns than the header
  kBadNumber,         // a CSV cell is not a finite number
  kRowCountMismatch,  // CSV rows differ from the count recording.json declares
  kHashMismatch,      // a file's bytes do not match the hash in recording.json
};
// kHashMismatch -> "hash_mismatch": stable, greppable.
const char* RecordingErrorName(RecordingErrorCode code) noexcept;

struct RecordingError {
  RecordingErrorCode code = RecordingErrorCode::kOk;
  std::string message;  // one line naming the file, line and field
  bool ok() const { return code == RecordingErrorCode::kOk; }
};

// Everything about one inference on the robot.
struct RecordedRun {
  std::string id;           // "run-0001" (assigned by AppendRun when empty)
  std::string started_utc;  // ISO 8601, e.g. "2026-12-12T22:05:00.123Z"
  std::string source;       // where the image came from: a file path or "camera:/dev/video0"

  // image.png: exactly the pixels passed to Policy::Infer.
  int image_width = 0, image_height = 0, image_channels = 0;

  // Measured joint state at inference time (the model's joint order).
  std::vector<double> q;   // [rad]
  std::vector<double> dq;  // [rad/s]; empty = at rest

  // The model that produced the trajectory.
  std::string model_name;
  uint64_t model_hash = 0;  // Model::content_hash()
  std::string model_path;   // as given on the command line (informational)

  // Produced trajectory: points x dof positions, row-major; point j at (j+1)*period.
  int points = 0;
  int dof = 0;
  double period = 0;
  std::vector<float> trajectory;

  // Streamed targets and drive feedback, one row per bus cycle (may be empty
  // when nothing was streamed). target/actual: cycles x dof [rad].
  std::string bus;                  // "sim", "can0", "none"
  std::vector<double> stream_time;  // [s] since the first cycle
  std::vector<double> stream_target;
  std::vector<double> stream_actual;

  // Timing [ms]: Policy::Infer, and the whole streaming phase (bring-up included).
  double infer_ms = 0;
  double stream_ms = 0;

  // Verdicts.
  bool safety_ok = false;
  std::vector<std::string> violations;  // FormatViolation lines, when unsafe
  std::string stream_state;             // "done", "faulted", "not_streamed"
  std::string fault;                    // bridge fault message, empty if none
  // A run is approved when its trajectory passed the safety check and was
  // streamed to the end without a fault: replay compares new models with it.
  bool approved = false;

  int stream_cycles() const { return dof > 0 ? int(stream_target.size()) / dof : 0; }
};

// Recording-wide facts (written when the recording is created).
struct RecordingHeader {
  std::string robot_name;
  std::vector<std::string> joint_names;  // column names j1..jD of the CSVs
  std::string hndp_version;              // filled in by AppendRun when empty
  std::string host;                      // controller's hostname (informational)
};

struct Recording {
  std::string dir;
  int schema_version = 0;
  std::string created_utc;
  RecordingHeader header;
  std::vector<RecordedRun> runs;
  // Absolute-or-relative path of a run's image file (dir + "/" + run.id + "/image.png").
  std::string ImagePath(const RecordedRun& run) const;
};

// Adds `run` (with its image already encoded as PNG) to the recording in
// `dir`, creating the recording if the folder does not exist. The run's id is
// assigned (next free run-NNNN) when empty. On success `assigned_id` (if not
// null) receives it.
RecordingError AppendRun(const std::string& dir, const RecordingHeader& header,
                         const RecordedRun& run, const std::vector<uint8_t>& image_png,
                         std::string* assigned_id = nullptr);

// Reads recording.json and every run's CSVs, checking the schema, columns,
// row counts and file hashes. Images are checked (exist, hash) but not decoded.
RecordingError ReadRecording(const std::string& dir, Recording* out);

// FNV-1a 64 of a byte string: the per-file hash stored in recording.json.
uint64_t RecordingFileHash(const void* data, size_t size) noexcept;

}  // namespace hndp

#endif  // HNDP_RECORDING_H_
