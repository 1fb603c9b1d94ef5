/* Loads a robot file and prints each foot position in the body frame at the nominal stance.
 * Usage: print_feet ROBOT.yaml        (e.g. config/robots/mini_cheetah.yaml)
 * A small user of the C API: load, query, destroy, with every status checked. */
#include <stdio.h>
#include <string.h>

#include "cheetahrpc.h"

static const char* const kUsage =
    "usage: print_feet ROBOT.yaml\n"
    "  ROBOT.yaml   robot parameter file (e.g. config/robots/mini_cheetah.yaml)\n"
    "  -h, --help   print this help and exit\n"
    "Prints each foot position in the body frame at the nominal stance.\n";

static int fail(const char* what, cheetah_model* model, cheetah_status status) {
  fprintf(stderr, "print_feet: %s: %s: %s\n", what, cheetah_status_string(status), cheetah_model_last_error(model));
  cheetah_model_destroy(model);
  return 1;
}

int main(int argc, char** argv) {
  cheetah_model* model = NULL;
  char err[512];
  cheetah_status status;
  const char* name = NULL;
  double height = 0.0;
  int num_legs = 0;
  int leg;

  if (argc == 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
    fputs(kUsage, stdout);
    return 0;
  }
  if (argc != 2 || argv[1][0] == '-') {
    if (argc == 2) fprintf(stderr, "print_feet: unknown argument '%s' (see --help)\n", argv[1]);
    else fprintf(stderr, "print_feet: expected one robot file, got %d arguments\n", argc - 1);
    fputs(kUsage, stderr);
    return 2;
  }
  status = cheetah_model_load_ex(argv[1], &model, err, sizeof err);
  if (status != CHEETAH_OK) {
    fprintf(stderr, "print_feet: %s\n", err);
    return 1;
  }
  if ((status = cheetah_model_name(model, &name)) != CHEETAH_OK) return fail("name", model, status);
  if ((status = cheetah_model_num_legs(model, &num_legs)) != CHEETAH_OK) return fail("legs", model, status);
  if ((status = cheetah_model_nominal_height(model, &height)) != CHEETAH_OK) return fail("height", model, status);
  printf("%s: %d legs, nominal body height %.3f m; feet at the nominal stance, body frame [m]:\n", name, num_legs,
         height);
  for (leg = 0; leg < num_legs; ++leg) {
    const char* leg_name = NULL;
    double q[3], p_B[3];
    if ((status = cheetah_model_leg_name(model, leg, &leg_name)) != CHEETAH_OK) return fail("leg", model, status);
    if ((status = cheetah_model_stand_angles(model, leg, q)) != CHEETAH_OK) return fail("stance", model, status);
    if ((status = cheetah_model_foot_position_body(model, leg, q, p_B)) != CHEETAH_OK)
      return fail("foot position", model, status);
    printf("  %-3s q = (%+.3f, %+.3f, %+.3f) rad   p_B = (%+.4f, %+.4f, %+.4f)\n", leg_name, q[0], q[1], q[2],
           p_B[0], p_B[1], p_B[2]);
  }
  cheetah_model_destroy(model);
  return 0;
}
