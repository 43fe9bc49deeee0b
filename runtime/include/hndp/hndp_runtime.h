/* hndp runtime, C API: load a model, run the policy, get a checked trajectory.
 *
 *   char err[256];
 *   hndp_model* model = NULL;
 *   if (hndp_model_load("scoop.hndp", &model, err, sizeof err) != HNDP_OK) { puts(err); ... }
 *   hndp_policy* policy = NULL;
 *   hndp_policy_create(model, &policy, err, sizeof err);
 *   hndp_image img = {pixels, 640, 480, 3, 0};
 *   hndp_trajectory traj;
 *   hndp_status s = hndp_policy_infer(policy, &img, q, NULL, &traj);   // real-time safe
 *
 * A state-input model (the RL policies; hndp_model_state_size() > 0) takes one
 * observation vector instead of an image and the joint state:
 *   hndp_policy_infer_state(policy, obs, hndp_model_state_size(model), &plan);
 *
 * Opaque handles, status codes (the same numbers as hndp::StatusCode), no
 * exception ever crosses this boundary. hndp_policy_infer allocates nothing,
 * takes no lock and does no I/O; the trajectory points into the policy and is
 * valid until its next infer. A policy keeps its model alive: the model handle
 * may be freed first. One policy per thread. C11 / C++.
 */
#ifndef HNDP_RUNTIME_H_
#define HNDP_RUNTIME_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum hndp_status {
  HNDP_OK = 0,
  HNDP_IO_ERROR = 1,
  HNDP_TOO_SMALL = 2,
  HNDP_TOO_LARGE = 3,
  HNDP_WRONG_IDENTIFIER = 4,
  HNDP_VERIFIER_FAILED = 5,
  HNDP_FUTURE_SCHEMA_VERSION = 6,
  HNDP_OLD_SCHEMA_VERSION = 7,
  HNDP_MISSING_HASH = 8,
  HNDP_HASH_MISMATCH = 9,
  HNDP_MISSING_FIELD = 10,
  HNDP_BAD_IMAGE_SPEC = 20,
  HNDP_IMAGE_SIZE_ZERO = 21,
  HNDP_IMAGE_SIZE_ABSURD = 22,
  HNDP_BAD_LAYER = 23,
  HNDP_SHAPE_MISMATCH = 24,
  HNDP_WEIGHT_COUNT_MISMATCH = 25,
  HNDP_NON_FINITE_WEIGHT = 26,
  HNDP_MISALIGNED_WEIGHTS = 27,
  HNDP_BAD_HEAD = 28,
  HNDP_BAD_ROBOT = 29,
  HNDP_ARENA_OVER_CAP = 30,
  HNDP_TOO_MANY_LAYERS = 31,
  HNDP_BAD_STATE_INPUT = 32,
  HNDP_INVALID_ARGUMENT = 40,
  HNDP_IMAGE_TOO_LARGE = 41,
  HNDP_IMAGE_CHANNEL_MISMATCH = 42,
  HNDP_NON_FINITE_INPUT = 43,
  HNDP_NON_FINITE_OUTPUT = 44,
  HNDP_UNSAFE_TRAJECTORY = 45,
  HNDP_NOT_LOADED = 46,
  HNDP_INPUT_KIND_MISMATCH = 47,
  HNDP_INTERNAL = 99
} hndp_status;

typedef struct hndp_model hndp_model;
typedef struct hndp_policy hndp_policy;

/* 8-bit image, gray (channels 1) or RGB (3), rows row_bytes apart (0 = packed). */
typedef struct hndp_image {
  const uint8_t* data;
  int width, height, channels;
  size_t row_bytes;
} hndp_image;

/* Row-major [point][joint]; point j is at time (j + 1) * period. */
typedef struct hndp_trajectory {
  int points, dof;
  double period;             /* s */
  const float* position;     /* rad */
  const float* velocity;     /* rad/s, may be NULL (vanilla head) */
  const float* acceleration; /* rad/s^2, may be NULL */
} hndp_trajectory;

typedef struct hndp_violation {
  int kind;  /* hndp::ViolationKind: 0 non-finite, 1 below q_min, 2 above q_max,
                3 velocity, 4 acceleration, 5 jerk, 6 start jump,
                7 start not at rest, 8 end not at rest */
  int joint; /* 0-based */
  int point; /* 0-based */
  double value, limit;
} hndp_violation;

/* "hash_mismatch", ... (static strings). */
const char* hndp_status_name(hndp_status status);

/* Load + verify. On failure *model is NULL and, if error is non-NULL, a
 * one-line message naming the field is written there (NUL-terminated). */
hndp_status hndp_model_load(const char* path, hndp_model** model, char* error, size_t error_size);
hndp_status hndp_model_load_bytes(const void* data, size_t size, hndp_model** model, char* error,
                                  size_t error_size);
/* Same with a cap on the planned arena (bytes; 0 = default). */
hndp_status hndp_model_load_capped(const char* path, size_t max_arena_bytes, hndp_model** model,
                                   char* error, size_t error_size);
void hndp_model_free(hndp_model* model); /* NULL is fine */

int hndp_model_dof(const hndp_model* model);
int hndp_model_points(const hndp_model* model);
double hndp_model_control_period(const hndp_model* model);
/* Image models: the network input; all 0 for a state-input model. */
void hndp_model_input_size(const hndp_model* model, int* width, int* height, int* channels);
/* State-input models: values in one observation; 0 for an image model. */
int hndp_model_state_size(const hndp_model* model);
size_t hndp_model_arena_bytes(const hndp_model* model);
uint64_t hndp_model_content_hash(const hndp_model* model);

hndp_status hndp_policy_create(const hndp_model* model, hndp_policy** policy, char* error,
                               size_t error_size);
void hndp_policy_free(hndp_policy* policy); /* NULL is fine */

/* q: dof joint positions [rad]; dq: velocities [rad/s] or NULL (at rest).
 * HNDP_UNSAFE_TRAJECTORY: *trajectory is filled but must not be streamed. */
hndp_status hndp_policy_infer(hndp_policy* policy, const hndp_image* image, const double* q,
                              const double* dq, hndp_trajectory* trajectory);
/* State-input models: the next plan from one observation of `size` values
 * (hndp_model_state_size). The plan starts at the joint positions and
 * velocities inside the observation and is checked as one chunk of a
 * continuing motion (finite, position and velocity limits).
 * HNDP_UNSAFE_TRAJECTORY: *plan is filled but must not be sent.
 * HNDP_INPUT_KIND_MISMATCH: an image model (and hndp_policy_infer on a state model). */
hndp_status hndp_policy_infer_state(hndp_policy* policy, const double* state, int size,
                                    hndp_trajectory* plan);
/* Message of the policy's last infer ("" after success). */
const char* hndp_policy_last_error(const hndp_policy* policy);
/* Violations of the last infer: total count; the first min(count, capacity)
 * copied into out (out may be NULL). */
int hndp_policy_violations(const hndp_policy* policy, hndp_violation* out, int capacity);

#ifdef __cplusplus
}
#endif

#endif /* HNDP_RUNTIME_H_ */
