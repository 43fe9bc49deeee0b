/* A C program on the installed C API (hndp_runtime.h): loads the model given
 * as argv[1], infers from a synthetic image at the Panda home pose and prints
 * the result. Built against the build tree and against the installed package;
 * both outputs must be identical. */
#include <stdio.h>
#include <stdlib.h>

#include "hndp/hndp_runtime.h"
#include "hndp/version.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: probe_c MODEL.hndp\n");
    return 2;
  }
  char err[256];
  hndp_model* model = NULL;
  if (hndp_model_load(argv[1], &model, err, sizeof err) != HNDP_OK) {
    fprintf(stderr, "probe_c: %s\n", err);
    return 1;
  }
  hndp_policy* policy = NULL;
  if (hndp_policy_create(model, &policy, err, sizeof err) != HNDP_OK) {
    fprintf(stderr, "probe_c: %s\n", err);
    return 1;
  }
  int w = 0, h = 0, c = 0;
  hndp_model_input_size(model, &w, &h, &c);
  hndp_model_free(model); /* the policy keeps it alive */

  enum { W = 48, H = 36 };
  static uint8_t pixels[W * H * 3];
  for (int i = 0; i < W * H * 3; ++i) pixels[i] = (uint8_t)((i * 7) & 255);
  hndp_image image = {pixels, W, H, c, 0};
  double q[16] = {0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398};
  hndp_trajectory traj;
  hndp_status s = hndp_policy_infer(policy, &image, q, NULL, &traj);
  printf("hndp %s C API: %s, %d points x %d joints\n", HNDP_VERSION_STRING, hndp_status_name(s),
         traj.points, traj.dof);
  if (s != HNDP_OK && s != HNDP_UNSAFE_TRAJECTORY) {
    fprintf(stderr, "probe_c: %s\n", hndp_policy_last_error(policy));
    return 1;
  }
  for (int j = 0; j < traj.dof; ++j)
    printf(" %.9g", (double)traj.position[(traj.points - 1) * traj.dof + j]);
  printf("\n");
  hndp_policy_free(policy);
  return 0;
}
