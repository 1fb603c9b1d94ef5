/* cheetah-rpc C API: the whole locomotion controller (thesis Figs. 2-5 / 3-1), ticked at 1 kHz.  C99.
 *
 * A cheetah_controller handle owns the robot model, the controller, RPC and heuristics parameters (the
 * controller file names the other two), the state estimator, the gait scheduler, the RPC solver, the leg
 * controller and the safety layer that the robot's controller process runs too (a leg or the IMU silent ->
 * damping; never a NaN command).  One thread ticks a handle; the solver runs in its own thread (threaded
 * mode) or inside the tick with a simulated latency (reproducible runs, as cheetah-run).
 *
 *   cheetah_controller_options opt;  cheetah_controller_options_default(&opt);
 *   cheetah_controller* c;  cheetah_controller_create(&opt, &c);
 *   every 1 ms: fill a cheetah_sensors, cheetah_controller_step(c, &sensors, &joint_commands);
 *   cheetah_controller_set_command(c, &command) whenever the operator's command changes.
 *
 * cheetah_controller_step never allocates and always writes finite, clamped joint commands (damping when
 * the input cannot be used).  Units SI; legs FR, FL, BR, BL; joints abad, hip, knee, indexed 3*leg + joint. */
#ifndef CHEETAHRPC_CONTROLLER_H
#define CHEETAHRPC_CONTROLLER_H

#include "cheetahrpc/common.h"
#include "cheetahrpc/rpc.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CHEETAH_NUM_JOINTS_MAX (3 * CHEETAH_NUM_LEGS_MAX)
#define CHEETAH_MESSAGE_MAX 160

typedef struct cheetah_controller cheetah_controller;

typedef enum cheetah_mode {
  CHEETAH_MODE_PASSIVE = 0,    /* zero gains: the robot is not touched */
  CHEETAH_MODE_STAND_UP = 1,   /* joint blend to the stand pose */
  CHEETAH_MODE_STAND = 2,      /* balancing on four feet (RPC, stand gait; push recovery steps) */
  CHEETAH_MODE_LOCOMOTION = 3, /* the commanded gait */
  CHEETAH_MODE_DAMPING = 4     /* safe stop: joint damping only; left only by an explicit stand-up */
} cheetah_mode;

typedef enum cheetah_solver_mode {
  CHEETAH_SOLVER_THREADED = 0,          /* real time: a solver thread on the wall clock */
  CHEETAH_SOLVER_SIMULATED_LATENCY = 1  /* solves in the tick; a plan is visible latency later, in the
                                           sensors' time (the solve's CPU time or a forced latency) */
} cheetah_solver_mode;

typedef struct cheetah_controller_options {
  const char* robot_file;       /* NULL: the Mini Cheetah (found in the installed or source config folder) */
  const char* controller_file;  /* NULL: the robot's own controller file; it names the RPC and heuristics files */
  int solver_mode;              /* cheetah_solver_mode, default CHEETAH_SOLVER_THREADED */
  double forced_latency_s;      /* simulated mode: in [0, 1] every plan arrives this late; < 0 (default) = each
                                   solve's CPU time; the delay compensation predicts by the same amount */
  double solve_rate_hz;         /* simulated mode: in (0, 1000] spaces the requests; 0 (default) = as fast as
                                   possible */
  double model_scale;           /* the RPC's model hip positions scaled in x, y, in [0.01, 10]; default 1 */
  double leg_silent_s;          /* a leg without fresh data this long -> damping, in (0, 0.05]; default 0.02 */
  double imu_timeout_s;         /* no fresh IMU sample this long -> damping, in (0, 1]; default 0.05 */
  const char* heuristics;       /* the locomotion heuristics on, as cheetah_rpc_options.heuristics: "none", "all"
                                   or "NAME[,NAME...]"; NULL (default): the heuristics file's `enabled` list */
  /* Out-of-range or non-finite options: CHEETAH_ERR_INVALID_ARGUMENT / _NOT_FINITE from create; the robot
     must have four legs.  Threaded mode ignores forced_latency_s and solve_rate_hz. */
} cheetah_controller_options;

/* One tick's sensor data. */
typedef struct cheetah_sensors {
  double t;                                 /* controller clock [s], non-decreasing */
  double accel_B[3];                        /* IMU specific force, body frame [m/s^2] */
  double gyro_B[3];                         /* IMU rate, body frame [rad/s] */
  double quat_WB[4];                        /* IMU orientation (w, x, y, z) */
  int imu_valid;                            /* 1: this sample is fresh */
  int num_legs;                             /* the model's legs */
  double q[CHEETAH_NUM_JOINTS_MAX];         /* joint positions [rad] */
  double qd[CHEETAH_NUM_JOINTS_MAX];        /* joint velocities [rad/s] */
  double tau[CHEETAH_NUM_JOINTS_MAX];       /* measured joint torques [N m] */
  int leg_valid[CHEETAH_NUM_LEGS_MAX];      /* 1: fresh data from all of this leg's motors this tick */
} cheetah_sensors;

/* Per joint: tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff, as the motor boards run it. */
typedef struct cheetah_joint_commands {
  int num_joints;
  double q_des[CHEETAH_NUM_JOINTS_MAX], qd_des[CHEETAH_NUM_JOINTS_MAX];
  double kp[CHEETAH_NUM_JOINTS_MAX], kd[CHEETAH_NUM_JOINTS_MAX], tau_ff[CHEETAH_NUM_JOINTS_MAX];
} cheetah_joint_commands;

/* The operator's command. */
typedef struct cheetah_command {
  double v_des_B[2];    /* forward, left [m/s] (clamped at the controller file's limits) */
  double yaw_rate_des;  /* [rad/s] */
  double body_height;   /* [m] in [0, 2]; 0 = the robot's nominal (clamped to the RPC's height limits) */
  int gait;             /* index from cheetah_rpc_gait_index; -1 = trot */
  int mode;             /* cheetah_mode wanted */
  int estop;            /* 0, or 1: damping */
} cheetah_command;

typedef struct cheetah_controller_status {
  int mode;                                   /* cheetah_mode in force */
  int gait;                                   /* gait index in force */
  int fallback;                               /* a stance leg ran on the heuristics this tick */
  int recovering;                             /* push-recovery stepping */
  int tracking;                               /* the plan tracker corrected the forces this tick */
  int new_plan;                               /* a plan arrived this tick */
  uint32_t safety_holds;                      /* bit 0: a leg silent, bit 1: the IMU silent */
  double v_cmd_B[2], yaw_rate_cmd;            /* the ramped command in force */
  int num_legs;
  int scheduled_stance[CHEETAH_NUM_LEGS_MAX];
  double f_W[CHEETAH_NUM_LEGS_MAX][3];        /* ground force chosen per leg [N] */
  double footstep_W[CHEETAH_NUM_LEGS_MAX][3]; /* next footstep per leg [m] */
  uint64_t ticks, fallback_ticks, nonfinite_inputs, nonfinite_outputs, stale_leg_events;
  uint64_t plans, solve_failures;             /* plans that reached the controller; solves that failed */
  double last_solve_time_s;
  char message[CHEETAH_MESSAGE_MAX];          /* the last notable event */
} cheetah_controller_status;

/* Model-parameter adaptation (thesis 4.33-4.34; the controller file's `adaptation:` block, docs/controller.md
 * "Adaptation"): the heuristic parameters in force.  A law that is off reports the heuristics file's values.
 * A struct and a call of their own, so that cheetah_controller_status keeps its size and layout. */
typedef struct cheetah_controller_adaptation {
  int pitch;                    /* 1: the orientation compensation's pitch a1, a0 are being learned */
  int stepping;                 /* 1: translational stepping's a1, a0 (x, y) are being learned */
  double pitch_a1, pitch_a0;    /* pitch = a1 pdot_x + a0 [rad s/m], [rad] */
  double step_a1[2], step_a0[2];/* footstep offset x, y = a1 .* pdot + a0 [s], [m] */
  uint64_t cycles;              /* full gait cycles of locomotion seen (one update each while a law is on) */
} cheetah_controller_adaptation;

CHEETAH_API cheetah_status cheetah_controller_options_default(cheetah_controller_options* out);
CHEETAH_API cheetah_status cheetah_sensors_default(cheetah_sensors* out);
CHEETAH_API cheetah_status cheetah_command_default(cheetah_command* out);

/* Loads the files and builds the controller.  Errors: CHEETAH_ERR_FILE, CHEETAH_ERR_PARSE (file, line and key
 * in the message), CHEETAH_ERR_INVALID_ARGUMENT.  _ex writes the message to err[errlen]. */
CHEETAH_API cheetah_status cheetah_controller_create(const cheetah_controller_options* options,
                                                     cheetah_controller** out);
CHEETAH_API cheetah_status cheetah_controller_create_ex(const cheetah_controller_options* options,
                                                        cheetah_controller** out, char* err, size_t errlen);
/* Stops the solver (after the solve in progress) and frees the handle; NULL is a no-op. */
CHEETAH_API void cheetah_controller_destroy(cheetah_controller* controller);
CHEETAH_API const char* cheetah_controller_last_error(const cheetah_controller* controller);

/* The command in force from the next step on (CHEETAH_ERR_NOT_FINITE / _INVALID_ARGUMENT: refused, the old
 * one stays). */
CHEETAH_API cheetah_status cheetah_controller_set_command(cheetah_controller* controller,
                                                          const cheetah_command* command);
/* Shorthand: the command in force with another wanted mode. */
CHEETAH_API cheetah_status cheetah_controller_set_mode(cheetah_controller* controller, int mode);
/* One tick.  Always writes safe commands to out (when out is not NULL).  When the sensors cannot be used the
 * tick goes to damping (left only by an explicit stand-up) and returns CHEETAH_ERR_NOT_FINITE (a NaN or
 * infinite value) or CHEETAH_ERR_INVALID_ARGUMENT (num_legs not the model's, t going back, quat_WB not a unit
 * quaternion); CHEETAH_ERR_NULL_ARGUMENT for NULL sensors.  Until the IMU and every leg have been valid once
 * the commands are passive (zero gains) and the controller is not stepped. */
CHEETAH_API cheetah_status cheetah_controller_step(cheetah_controller* controller, const cheetah_sensors* sensors,
                                                   cheetah_joint_commands* out);
CHEETAH_API cheetah_status cheetah_controller_get_status(cheetah_controller* controller,
                                                         cheetah_controller_status* out);
/* The adaptation's parameters in force (allocates nothing; callable every tick). */
CHEETAH_API cheetah_status cheetah_controller_get_adaptation(cheetah_controller* controller,
                                                             cheetah_controller_adaptation* out);
/* The controller's state estimate (cheetahrpc/estimation.h). */
struct cheetah_estimate;
CHEETAH_API cheetah_status cheetah_controller_get_estimate(cheetah_controller* controller,
                                                           struct cheetah_estimate* out);
/* The newest plan the controller has (CHEETAH_ERR_NOT_READY before the first). */
CHEETAH_API cheetah_status cheetah_controller_get_plan(cheetah_controller* controller, cheetah_rpc_plan* out);

#ifdef __cplusplus
}
#endif

#endif /* CHEETAHRPC_CONTROLLER_H */
