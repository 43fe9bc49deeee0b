#include "hndp/status.h"

#include <cstdio>

namespace hndp {

const char* StatusCodeName(StatusCode code) noexcept {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kIoError:
      return "io_error";
    case StatusCode::kTooSmall:
      return "too_small";
    case StatusCode::kTooLarge:
      return "too_large";
    case StatusCode::kWrongIdentifier:
      return "wrong_identifier";
    case StatusCode::kVerifierFailed:
      return "verifier_failed";
    case StatusCode::kFutureSchemaVersion:
      return "future_schema_version";
    case StatusCode::kOldSchemaVersion:
      return "old_schema_version";
    case StatusCode::kMissingHash:
      return "missing_hash";
    case StatusCode::kHashMismatch:
      return "hash_mismatch";
    case StatusCode::kMissingField:
      return "missing_field";
    case StatusCode::kBadImageSpec:
      return "bad_image_spec";
    case StatusCode::kImageSizeZero:
      return "image_size_zero";
    case StatusCode::kImageSizeAbsurd:
      return "image_size_absurd";
    case StatusCode::kBadLayer:
      return "bad_layer";
    case StatusCode::kShapeMismatch:
      return "shape_mismatch";
    case StatusCode::kWeightCountMismatch:
      return "weight_count_mismatch";
    case StatusCode::kNonFiniteWeight:
      return "non_finite_weight";
    case StatusCode::kMisalignedWeights:
      return "misaligned_weights";
    case StatusCode::kBadHead:
      return "bad_head";
    case StatusCode::kBadRobot:
      return "bad_robot";
    case StatusCode::kArenaOverCap:
      return "arena_over_cap";
    case StatusCode::kTooManyLayers:
      return "too_many_layers";
    case StatusCode::kBadStateInput:
      return "bad_state_input";
    case StatusCode::kInvalidArgument:
      return "invalid_argument";
    case StatusCode::kImageTooLarge:
      return "image_too_large";
    case StatusCode::kImageChannelMismatch:
      return "image_channel_mismatch";
    case StatusCode::kNonFiniteInput:
      return "non_finite_input";
    case StatusCode::kNonFiniteOutput:
      return "non_finite_output";
    case StatusCode::kUnsafeTrajectory:
      return "unsafe_trajectory";
    case StatusCode::kNotLoaded:
      return "not_loaded";
    case StatusCode::kInputKindMismatch:
      return "input_kind_mismatch";
    case StatusCode::kInternal:
      return "internal";
  }
  return "unknown";
}

Status Status::Error(StatusCode code, const char* format, ...) noexcept {
  Status s;
  s.code_ = code;
  va_list args;
  va_start(args, format);
  std::vsnprintf(s.message_, kMessageCapacity, format, args);
  va_end(args);
  return s;
}

}  // namespace hndp
