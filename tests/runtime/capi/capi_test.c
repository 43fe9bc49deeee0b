/* The C API from C11: load (good and bad models), infer, errors. Uses the
 * checked-in schema-v1 model (tests/data/model/v1_small.hndp) and the schema-v2
 * state-input model (v2_state.hndp: 30 values, q at 3..9, dq at 12..18). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hndp/hndp_runtime.h"

static int failures = 0;
#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

static unsigned char* read_file(const char* path, size_t* size) {
  FILE* f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  rewind(f);
  unsigned char* data = malloc((size_t)n);
  if (data && fread(data, 1, (size_t)n, f) != (size_t)n) {
    free(data);
    data = NULL;
  }
  fclose(f);
  *size = (size_t)n;
  return data;
}

static const double kHome[7] = {0.0,
                                -0.78539816339744831,
                                0.0,
                                -2.3561944901923448,
                                0.0,
                                1.5707963267948966,
                                0.78539816339744831};

int main(void) {
  const char* path = HNDP_TEST_DATA_DIR "/model/v1_small.hndp";
  char err[256];
  hndp_model* model = NULL;

  CHECK(strcmp(hndp_status_name(HNDP_HASH_MISMATCH), "hash_mismatch") == 0);
  CHECK(strcmp(hndp_status_name(HNDP_OK), "ok") == 0);

  /* missing file: named error, NULL handle */
  CHECK(hndp_model_load("/nonexistent/x.hndp", &model, err, sizeof err) == HNDP_IO_ERROR);
  CHECK(model == NULL);
  CHECK(strstr(err, "/nonexistent/x.hndp") != NULL);

  /* good model */
  hndp_status s = hndp_model_load(path, &model, err, sizeof err);
  if (s != HNDP_OK) fprintf(stderr, "load: %s\n", err);
  CHECK(s == HNDP_OK);
  if (model == NULL) return 1;
  CHECK(hndp_model_dof(model) == 7);
  CHECK(hndp_model_points(model) == 100);
  CHECK(fabs(hndp_model_control_period(model) - 0.02) < 1e-12);
  int w = 0, h = 0, c = 0;
  hndp_model_input_size(model, &w, &h, &c);
  CHECK(w == 16 && h == 16 && c == 3);
  CHECK(hndp_model_arena_bytes(model) > 0);
  CHECK(hndp_model_content_hash(model) != 0);

  /* bad models from bytes */
  size_t size = 0;
  unsigned char* bytes = read_file(path, &size);
  CHECK(bytes != NULL && size > 100);
  if (bytes) {
    hndp_model* m2 = NULL;
    CHECK(hndp_model_load_bytes(bytes, size, &m2, err, sizeof err) == HNDP_OK);
    hndp_model_free(m2);
    m2 = NULL;
    for (size_t n = 0; n < size; n += 61) {
      s = hndp_model_load_bytes(bytes, n, &m2, err, sizeof err);
      CHECK(s != HNDP_OK);
      CHECK(m2 == NULL);
      CHECK(err[0] != '\0');
    }
    unsigned char* bad = malloc(size);
    memcpy(bad, bytes, size);
    memcpy(bad + 4, "XXXX", 4);
    CHECK(hndp_model_load_bytes(bad, size, &m2, err, sizeof err) == HNDP_WRONG_IDENTIFIER);
    memcpy(bad, bytes, size);
    bad[size / 2] ^= 0x01;
    s = hndp_model_load_bytes(bad, size, &m2, err, sizeof err);
    CHECK(s == HNDP_HASH_MISMATCH || s == HNDP_VERIFIER_FAILED);
    free(bad);
    free(bytes);
  }
  {
    hndp_model* m3 = NULL;
    CHECK(hndp_model_load_capped(path, 1024, &m3, err, sizeof err) == HNDP_ARENA_OVER_CAP);
    CHECK(strstr(err, "arena") != NULL);
    CHECK(m3 == NULL);
  }

  /* policy: keeps the model alive after the model handle is freed */
  hndp_policy* policy = NULL;
  CHECK(hndp_policy_create(model, &policy, err, sizeof err) == HNDP_OK);
  hndp_model_free(model);
  if (policy == NULL) return 1;

  enum { W = 40, H = 30 };
  static uint8_t pixels[W * H * 3];
  for (int i = 0; i < W * H * 3; ++i) pixels[i] = (uint8_t)((i * 37) % 256);
  hndp_image image = {pixels, W, H, 3, 0};
  hndp_trajectory traj;
  s = hndp_policy_infer(policy, &image, kHome, NULL, &traj);
  if (s != HNDP_OK) fprintf(stderr, "infer: %s\n", hndp_policy_last_error(policy));
  CHECK(s == HNDP_OK);
  CHECK(traj.points == 100 && traj.dof == 7);
  CHECK(fabs(traj.period - 0.02) < 1e-12);
  CHECK(traj.velocity != NULL);
  /* explicit Euler from rest: the first point is the measured state */
  for (int d = 0; d < 7; ++d) CHECK(fabs(traj.position[d] - kHome[d]) < 1e-6);
  for (int i = 0; i < traj.points * traj.dof; ++i) CHECK(isfinite(traj.position[i]));
  CHECK(hndp_policy_violations(policy, NULL, 0) == 0);
  CHECK(strcmp(hndp_policy_last_error(policy), "") == 0);

  /* errors */
  hndp_image gray = {pixels, W, H, 1, 0};
  CHECK(hndp_policy_infer(policy, &gray, kHome, NULL, &traj) == HNDP_IMAGE_CHANNEL_MISMATCH);
  CHECK(strstr(hndp_policy_last_error(policy), "channels") != NULL);
  double q[7];
  memcpy(q, kHome, sizeof q);
  q[4] = NAN;
  CHECK(hndp_policy_infer(policy, &image, q, NULL, &traj) == HNDP_NON_FINITE_INPUT);
  const double moving[7] = {0.5, 0, 0, 0, 0, 0, 0};
  CHECK(hndp_policy_infer(policy, &image, kHome, moving, &traj) == HNDP_UNSAFE_TRAJECTORY);
  hndp_violation v[4];
  CHECK(hndp_policy_violations(policy, v, 4) >= 1);
  CHECK(v[0].kind == 7 && v[0].joint == 0); /* start not at rest */
  CHECK(hndp_policy_infer(policy, NULL, kHome, NULL, &traj) == HNDP_INVALID_ARGUMENT);
  CHECK(hndp_policy_infer(NULL, &image, kHome, NULL, &traj) == HNDP_INVALID_ARGUMENT);

  /* a state-input model */
  hndp_model* state_model = NULL;
  s = hndp_model_load(HNDP_TEST_DATA_DIR "/model/v2_state.hndp", &state_model, err, sizeof err);
  if (s != HNDP_OK) fprintf(stderr, "load v2_state: %s\n", err);
  CHECK(s == HNDP_OK);
  if (state_model == NULL) return 1;
  CHECK(hndp_model_state_size(state_model) == 30);
  CHECK(hndp_model_dof(state_model) == 7);
  CHECK(hndp_model_points(state_model) == 5);
  CHECK(fabs(hndp_model_control_period(state_model) - 0.05) < 1e-12);
  hndp_model_input_size(state_model, &w, &h, &c);
  CHECK(w == 0 && h == 0 && c == 0);
  hndp_policy* state_policy = NULL;
  CHECK(hndp_policy_create(state_model, &state_policy, err, sizeof err) == HNDP_OK);
  hndp_model_free(state_model);
  if (state_policy == NULL) return 1;
  double obs[30];
  for (int i = 0; i < 30; ++i) obs[i] = 0.05 * (i % 7) - 0.1;
  for (int d = 0; d < 7; ++d) {
    obs[3 + d] = kHome[d];
    obs[12 + d] = 0.1; /* moving: fine for a chunk of a continuing motion */
  }
  hndp_trajectory plan;
  s = hndp_policy_infer_state(state_policy, obs, 30, &plan);
  if (s != HNDP_OK) fprintf(stderr, "infer_state: %s\n", hndp_policy_last_error(state_policy));
  CHECK(s == HNDP_OK);
  CHECK(plan.points == 5 && plan.dof == 7);
  CHECK(fabs(plan.period - 0.05) < 1e-12);
  CHECK(plan.velocity != NULL && plan.acceleration != NULL);
  for (int i = 0; i < plan.points * plan.dof; ++i) CHECK(isfinite(plan.position[i]));
  /* the plan starts at the observation's joint positions and moves on */
  for (int d = 0; d < 7; ++d) CHECK(fabs(plan.position[d] - kHome[d]) < 0.05);
  CHECK(strcmp(hndp_policy_last_error(state_policy), "") == 0);
  /* errors: wrong size, non-finite value, the other kind of infer both ways */
  CHECK(hndp_policy_infer_state(state_policy, obs, 29, &plan) == HNDP_INVALID_ARGUMENT);
  CHECK(strcmp(hndp_policy_last_error(state_policy),
               "infer_state: the state has 29 values, the model takes 30") == 0);
  obs[20] = INFINITY;
  CHECK(hndp_policy_infer_state(state_policy, obs, 30, &plan) == HNDP_NON_FINITE_INPUT);
  CHECK(hndp_policy_infer_state(state_policy, obs, 30, NULL) == HNDP_INVALID_ARGUMENT);
  CHECK(hndp_policy_infer_state(NULL, obs, 30, &plan) == HNDP_INVALID_ARGUMENT);
  CHECK(hndp_policy_infer(state_policy, &image, kHome, NULL, &traj) == HNDP_INPUT_KIND_MISMATCH);
  CHECK(strstr(hndp_policy_last_error(state_policy), "use InferState") != NULL);
  CHECK(hndp_policy_infer_state(policy, obs, 30, &plan) == HNDP_INPUT_KIND_MISMATCH);
  CHECK(strstr(hndp_policy_last_error(policy), "16x16x3 image") != NULL);
  CHECK(strcmp(hndp_status_name(HNDP_INPUT_KIND_MISMATCH), "input_kind_mismatch") == 0);
  CHECK(strcmp(hndp_status_name(HNDP_BAD_STATE_INPUT), "bad_state_input") == 0);
  hndp_policy_free(state_policy);

  hndp_policy_free(policy);
  hndp_policy_free(NULL);
  hndp_model_free(NULL);
  if (failures)
    fprintf(stderr, "%d check(s) failed\n", failures);
  else
    printf("capi_test: all checks passed\n");
  return failures ? 1 : 0;
}
