/* cheetah-rpc C API: leg control (thesis 2.20-2.24) and swing-foot trajectories.  C99.
 *
 * Swing legs track a body-frame foot reference with operational-space feed-forward plus PD whose Cartesian
 * gains scale with the leg's operational-space inertia (2.23): Kp_jj = omega^2 Lambda_jj, Kd_jj =
 * 2 zeta omega Lambda_jj.  Stance legs produce a ground reaction force f_grf on the robot: tau = J^T (-f_grf)
 * (2.24).  The output per joint is the motor-board command (q_des, qd_des, kp, kd, tau_ff); the board applies
 * tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff.  tau_ff is clamped to the joint's torque limit, q_des to its
 * range, qd_des to its speed limit; a command is never NaN.
 *
 * Legs are indexed as in the robot file (FR, FL, BR, BL), q[3] = (abad, hip, knee).  3x3 matrices row-major.
 * One thread per handle. */
#ifndef CHEETAHRPC_LEGCTL_H
#define CHEETAHRPC_LEGCTL_H

#include "cheetahrpc/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- swing trajectory (no handle) ----
 * Horizontal: cubic Bezier p0 -> pf (zero velocity at both ends); vertical: p0.z -> apex -> pf.z in two cubic
 * halves with apex = max(p0.z, pf.z) + apex_height_m.  s = t / duration in [0, 1] (clamped).  Writes position
 * [m], velocity [m/s] and acceleration [m/s^2]; any output may be NULL.  CHEETAH_ERR_NOT_FINITE for a
 * non-finite input, CHEETAH_ERR_INVALID_ARGUMENT for apex_height_m < 0 or duration_s <= 0. */
CHEETAH_API cheetah_status cheetah_swing_sample(const double p0[3], const double pf[3], double apex_height_m,
                                                double duration_s, double s, double out_p[3], double out_v[3],
                                                double out_a[3]);

/* ---- leg controller ---- */
typedef struct cheetah_legctl_params {
  const char* robot_file;        /* default config/robots/mini_cheetah.yaml, search path */
  double omega_swing;            /* swing natural frequency [rad/s], default 60 */
  double zeta_swing;             /* swing damping ratio, default 0.8 */
  double kp_joint_swing;         /* joint gains sent to the board in swing [N m/rad], default 0 */
  double kd_joint_swing;         /* [N m s/rad], default 0 */
  double kd_joint_stance;        /* joint damping in stance [N m s/rad], default 0 */
  double kd_safe;                /* damping of the passive / fault command [N m s/rad], default 1 */
  double kp_max, kd_max;         /* board ranges, defaults 500 and 5 */
  double lambda_max_kg;          /* cap of the operational-space inertia (straight knee), > 0, default 5 */
  double friction_speed_rad_s;   /* swing friction feed-forward smoothing, 0: off, default 0.1 */
  int feedforward;               /* 1: include (2.20) in swing (default) */
  double gravity_W[3];           /* default (0, 0, -9.81) */
} cheetah_legctl_params;

/* Writes the defaults (CHEETAH_ERR_NULL_ARGUMENT for NULL). */
CHEETAH_API cheetah_status cheetah_legctl_params_default(cheetah_legctl_params* params);

typedef enum cheetah_leg_mode {
  CHEETAH_LEG_MODE_PASSIVE = 0,  /* damping only */
  CHEETAH_LEG_MODE_SWING = 1,    /* track p_ref_B, v_ref_B, a_ref_B */
  CHEETAH_LEG_MODE_STANCE = 2    /* produce f_grf_B */
} cheetah_leg_mode;

typedef struct cheetah_leg_reference {
  int mode;              /* cheetah_leg_mode */
  double p_ref_B[3];     /* swing: foot position in the body frame [m] */
  double v_ref_B[3];     /* foot velocity relative to the body [m/s] (stance: qd_des = J^-1 v_ref_B) */
  double a_ref_B[3];     /* [m/s^2] */
  double f_grf_B[3];     /* stance: ground reaction force on the robot, body frame [N] */
} cheetah_leg_reference;

typedef struct cheetah_joint_command {
  double q_des, qd_des, kp, kd, tau_ff;
} cheetah_joint_command;

typedef struct cheetah_leg_command {
  cheetah_joint_command joint[3];  /* abad, hip, knee */
  double tau_unclamped[3];         /* the torque before clamping [N m] */
  int saturated;                   /* 1 when some tau_ff was clamped */
  int fault;                       /* 1 when the passive damping command was sent instead (bad input) */
} cheetah_leg_command;

typedef struct cheetah_legctl cheetah_legctl;

/* Loads the robot and builds the controller (params NULL: the defaults).  CHEETAH_ERR_FILE / _PARSE for the
 * robot file, CHEETAH_ERR_INVALID_ARGUMENT / _NOT_FINITE for parameters (message in err[errlen] when err is not
 * NULL).  *out is NULL on failure. */
CHEETAH_API cheetah_status cheetah_legctl_create(const cheetah_legctl_params* params, cheetah_legctl** out,
                                                 char* err, size_t errlen);
/* Frees a handle; NULL is a no-op. */
CHEETAH_API void cheetah_legctl_destroy(cheetah_legctl* legctl);
/* The message of the last failed call on this handle ("" after a success); never NULL. */
CHEETAH_API const char* cheetah_legctl_last_error(const cheetah_legctl* legctl);
/* Number of legs of the robot. */
CHEETAH_API cheetah_status cheetah_legctl_num_legs(cheetah_legctl* legctl, int* out_num_legs);

/* The command of one leg for its joint state q, qd and the body orientation R_WB (NULL: identity; used for
 * gravity).  When out is not NULL it is always written with a safe command: on CHEETAH_ERR_NOT_FINITE (a NaN
 * or infinite input) and CHEETAH_ERR_INVALID_ARGUMENT (leg out of range, unknown mode) it is the passive
 * damping command with fault = 1 (q_des = q where finite). */
CHEETAH_API cheetah_status cheetah_legctl_update_leg(cheetah_legctl* legctl, int leg,
                                                     const cheetah_leg_reference* ref, const double q[3],
                                                     const double qd[3], const double R_WB[9],
                                                     cheetah_leg_command* out);

#ifdef __cplusplus
}
#endif

#endif /* CHEETAHRPC_LEGCTL_H */
