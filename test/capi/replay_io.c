/* replay_io: reproduces a cheetah-run run tick for tick through the C API controller.
 *
 *   cheetah-run --gait trot --vx 1 --duration 2.5 --rpc-latency-ms 10 --record-io run.io
 *   replay_io run.io [--latency-s X] [--tolerance T]
 *
 * The file (apps/run/io_record.h) holds, per tick, the sensors as cheetah-run's controller saw them, the
 * operator command in force and the joint commands it wrote.  This program builds a controller in the
 * simulated-latency mode with the run's robot, controller file, forced latency, solve rate and model scale,
 * feeds it the same sensors and commands, and compares every joint command (exactly by default: the same
 * library code on the same inputs must give the same doubles).  --latency-s replaces the recorded latency
 * (a replay that should fail).  A robot or controller path "-" in the file means the library's default (NULL:
 * looked up in the working directory, then in the installed share folder).  Exit 0: all equal; 1: a difference; 2: bad usage or file.  Strict C99. */
#include <cheetahrpc.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NJ 12
#define NL 4
#define PATH_MAX_LEN 1024

typedef struct io_header {
  char robot[PATH_MAX_LEN], controller[PATH_MAX_LEN];
  double latency_s, rate_hz, model_scale;
  int num_legs;
} io_header;

typedef struct io_tick {
  cheetah_sensors sensors;
  cheetah_command command;
  double out[5][NJ]; /* q_des, qd_des, kp, kd, tau_ff */
} io_tick;

static const char* const kFields[5] = {"q_des", "qd_des", "kp", "kd", "tau_ff"};

static int read_doubles(FILE* f, double* v, int n) {
  int i;
  for (i = 0; i < n; ++i)
    if (fscanf(f, "%lf", &v[i]) != 1) return 0;
  return 1;
}

static int read_header(FILE* f, io_header* h) {
  char key[64];
  int version = 0;
  memset(h, 0, sizeof *h);
  h->latency_s = -1.0;
  h->model_scale = 1.0;
  if (fscanf(f, "%63s %d", key, &version) != 2 || strcmp(key, "cheetah-io") != 0 || version != 1) {
    fprintf(stderr, "replay_io: not a cheetah-io 1 file\n");
    return 0;
  }
  for (;;) {
    int ok = 1;
    if (fscanf(f, "%63s", key) != 1) break;
    if (strcmp(key, "end_header") == 0) return h->robot[0] && h->controller[0] && h->num_legs == NL;
    if (strcmp(key, "robot") == 0) ok = fscanf(f, "%1023s", h->robot) == 1;
    else if (strcmp(key, "controller") == 0) ok = fscanf(f, "%1023s", h->controller) == 1;
    else if (strcmp(key, "latency_s") == 0) ok = fscanf(f, "%lf", &h->latency_s) == 1;
    else if (strcmp(key, "rate_hz") == 0) ok = fscanf(f, "%lf", &h->rate_hz) == 1;
    else if (strcmp(key, "model_scale") == 0) ok = fscanf(f, "%lf", &h->model_scale) == 1;
    else if (strcmp(key, "num_legs") == 0) ok = fscanf(f, "%d", &h->num_legs) == 1;
    else ok = 0;
    if (!ok) {
      fprintf(stderr, "replay_io: bad header entry '%s'\n", key);
      return 0;
    }
  }
  fprintf(stderr, "replay_io: header without end_header\n");
  return 0;
}

/* 1: a tick read; 0: end of file; -1: malformed. */
static int read_tick(FILE* f, io_tick* k) {
  char word[16], gait[32];
  int valid[NL], mode = 0, estop = 0, i;
  if (fscanf(f, "%15s", word) != 1) return 0;
  if (strcmp(word, "tick") != 0) return -1;
  cheetah_sensors_default(&k->sensors);
  cheetah_command_default(&k->command);
  if (!read_doubles(f, &k->sensors.t, 1) || !read_doubles(f, k->sensors.accel_B, 3) ||
      !read_doubles(f, k->sensors.gyro_B, 3) || !read_doubles(f, k->sensors.quat_WB, 4) ||
      !read_doubles(f, k->sensors.q, NJ) || !read_doubles(f, k->sensors.qd, NJ) ||
      !read_doubles(f, k->sensors.tau, NJ))
    return -1;
  for (i = 0; i < NL; ++i)
    if (fscanf(f, "%d", &valid[i]) != 1) return -1;
  if (!read_doubles(f, k->command.v_des_B, 2) || !read_doubles(f, &k->command.yaw_rate_des, 1) ||
      !read_doubles(f, &k->command.body_height, 1) || fscanf(f, "%31s %d %d", gait, &mode, &estop) != 3)
    return -1;
  for (i = 0; i < 5; ++i)
    if (!read_doubles(f, k->out[i], NJ)) return -1;
  k->sensors.num_legs = NL;
  k->sensors.imu_valid = 1; /* cheetah-run's IMU is fresh every tick */
  for (i = 0; i < NL; ++i) k->sensors.leg_valid[i] = valid[i];
  if (cheetah_rpc_gait_index(gait, &k->command.gait) != CHEETAH_OK) return -1;
  k->command.mode = mode;
  k->command.estop = estop;
  return 1;
}

int main(int argc, char** argv) {
  const char* path = NULL;
  double latency_override = -2.0, tolerance = 0.0, max_diff = 0.0;
  io_header h;
  io_tick k;
  cheetah_controller_options opt;
  cheetah_controller* c = NULL;
  cheetah_controller_status st;
  cheetah_joint_commands jc;
  char err[512];
  long ticks = 0, bad_ticks = 0, first_bad = -1;
  int i, j, r, rc;
  FILE* f;

  for (i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--latency-s") == 0 && i + 1 < argc) latency_override = atof(argv[++i]);
    else if (strcmp(argv[i], "--tolerance") == 0 && i + 1 < argc) tolerance = atof(argv[++i]);
    else if (!path && argv[i][0] != '-') path = argv[i];
    else {
      fprintf(stderr, "usage: replay_io FILE [--latency-s X] [--tolerance T]\n");
      return 2;
    }
  }
  if (!path) {
    fprintf(stderr, "usage: replay_io FILE [--latency-s X] [--tolerance T]\n");
    return 2;
  }
  f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "replay_io: cannot open %s\n", path);
    return 2;
  }
  if (!read_header(f, &h)) {
    fclose(f);
    return 2;
  }
  if (h.latency_s < 0.0 && latency_override < -1.0) {
    fprintf(stderr, "replay_io: the run had no forced latency (--rpc-latency-ms): it cannot be reproduced\n");
    fclose(f);
    return 2;
  }

  cheetah_controller_options_default(&opt);
  opt.robot_file = strcmp(h.robot, "-") == 0 ? NULL : h.robot;
  opt.controller_file = strcmp(h.controller, "-") == 0 ? NULL : h.controller;
  opt.solver_mode = CHEETAH_SOLVER_SIMULATED_LATENCY;
  opt.forced_latency_s = latency_override >= -1.0 ? latency_override : h.latency_s;
  opt.solve_rate_hz = h.rate_hz;
  opt.model_scale = h.model_scale;
  if (cheetah_controller_create_ex(&opt, &c, err, sizeof err) != CHEETAH_OK) {
    fprintf(stderr, "replay_io: %s\n", err);
    fclose(f);
    return 2;
  }

  while ((r = read_tick(f, &k)) == 1) {
    int differs = 0;
    cheetah_status s = cheetah_controller_set_command(c, &k.command);
    if (s != CHEETAH_OK) {
      fprintf(stderr, "replay_io: tick %ld: command refused: %s\n", ticks, cheetah_controller_last_error(c));
      break;
    }
    s = cheetah_controller_step(c, &k.sensors, &jc);
    if (s != CHEETAH_OK)
      fprintf(stderr, "replay_io: tick %ld: step: %s: %s\n", ticks, cheetah_status_string(s),
              cheetah_controller_last_error(c));
    for (i = 0; i < 5; ++i) {
      const double* got = i == 0 ? jc.q_des : i == 1 ? jc.qd_des : i == 2 ? jc.kp : i == 3 ? jc.kd : jc.tau_ff;
      for (j = 0; j < NJ; ++j) {
        const double d = fabs(got[j] - k.out[i][j]);
        if (!(d <= tolerance)) {
          if (!differs && first_bad < 0)
            printf("first difference: tick %ld t=%.6f %s[%d] recorded %.17g replayed %.17g\n", ticks, k.sensors.t,
                   kFields[i], j, k.out[i][j], got[j]);
          differs = 1;
        }
        if (d > max_diff) max_diff = d;
      }
    }
    if (differs) {
      ++bad_ticks;
      if (first_bad < 0) first_bad = ticks;
    }
    ++ticks;
  }
  fclose(f);
  cheetah_controller_get_status(c, &st);
  cheetah_controller_destroy(c);
  if (r < 0) {
    fprintf(stderr, "replay_io: malformed tick record after %ld ticks\n", ticks);
    return 2;
  }
  printf("replayed %ld ticks (latency %.4g s, %lu plans, final mode %d): %ld ticks differ, max |diff| %.3g\n",
         ticks, opt.forced_latency_s, (unsigned long)st.plans, st.mode, bad_ticks, max_diff);
  rc = ticks > 0 && bad_ticks == 0 ? 0 : 1;
  return rc;
}
