// Status codes of the runtime: loading a model, running a policy, checking a
// trajectory. A Status is a code plus a fixed-size message (no allocation, so
// it can be returned from the real-time path). C++17.
#ifndef HNDP_STATUS_H_
#define HNDP_STATUS_H_

#include <cstdarg>
#include <cstddef>

namespace hndp {

// Stable numbers: the C API (hndp_runtime.h) exposes the same values.
enum class StatusCode : int {
  kOk = 0,
  // ---- reading the file
  kIoError = 1,              // cannot open / read the file
  kTooSmall = 2,             // shorter than a FlatBuffer header
  kTooLarge = 3,             // over LoadOptions::max_file_bytes
  kWrongIdentifier = 4,      // not "HNDP" at bytes 4..7
  kVerifierFailed = 5,       // FlatBuffers Verifier rejected the buffer (truncated/corrupt)
  kFutureSchemaVersion = 6,  // written by a newer hndp than this runtime understands
  kOldSchemaVersion = 7,     // schema_version 0 / older than supported
  kMissingHash = 8,          // content_hash absent
  kHashMismatch = 9,         // content_hash does not match the bytes
  kMissingField = 10,        // a required table/vector is absent
  // ---- semantic checks
  kBadImageSpec = 20,         // channels/format/mean/std inconsistent
  kImageSizeZero = 21,        // width/height/max input size 0
  kImageSizeAbsurd = 22,      // over kMaxImageSide
  kBadLayer = 23,             // layer parameters invalid (kernel 0, stride 0, ...)
  kShapeMismatch = 24,        // a layer's input does not match the previous output
  kWeightCountMismatch = 25,  // weights/bias arrays of the wrong length
  kNonFiniteWeight = 26,      // NaN/Inf in weights, biases, scales, temperature
  kMisalignedWeights = 27,    // a float array not 64-byte aligned in the file
  kBadHead = 28,              // head/DMP settings invalid or head size mismatch
  kBadRobot = 29,             // dof, chain, names or limits invalid
  kArenaOverCap = 30,         // planned arena over LoadOptions::max_arena_bytes
  kTooManyLayers = 31,
  kBadStateInput = 32,  // state input: sizes, normalisation or joint offsets invalid
  // ---- infer
  kInvalidArgument = 40,  // null pointer, wrong joint count, bad stride
  kImageTooLarge = 41,    // input over the model's max input size
  kImageChannelMismatch = 42,
  kNonFiniteInput = 43,     // NaN/Inf in the joint state or the observation
  kNonFiniteOutput = 44,    // the network produced NaN/Inf
  kUnsafeTrajectory = 45,   // the safety check rejected the trajectory (see SafetyReport)
  kNotLoaded = 46,          // using an empty Model
  kInputKindMismatch = 47,  // Infer on a state-input model, InferState on an image model
  kInternal = 99,
};

// "kHashMismatch" -> "hash_mismatch": a stable, greppable name.
const char* StatusCodeName(StatusCode code) noexcept;

class Status {
 public:
  static constexpr size_t kMessageCapacity = 256;

  Status() noexcept { message_[0] = '\0'; }
  static Status Ok() noexcept { return Status(); }
  // printf-style message, truncated to kMessageCapacity - 1 characters.
  static Status Error(StatusCode code, const char* format, ...) noexcept
#if defined(__GNUC__)
      __attribute__((format(printf, 2, 3)))
#endif
      ;

  bool ok() const noexcept { return code_ == StatusCode::kOk; }
  StatusCode code() const noexcept { return code_; }
  // Human-readable, names the field/layer/joint; empty when ok.
  const char* message() const noexcept { return message_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  char message_[kMessageCapacity];
};

}  // namespace hndp

#endif  // HNDP_STATUS_H_
