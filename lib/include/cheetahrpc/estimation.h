/* cheetah-rpc C API: state estimation of a quadruped (thesis 2.11-2.19), probabilistic contact estimation
 * (2.28-2.38) and the event-based gait FSM (Fig. 2-9).  C99.  docs/estimation.md has the equations.
 *
 * One cheetah_estimator update per control tick (1 kHz): orientation filter (gyro integration de-drifted by
 * the accelerometer, with a gyro-bias integrator) or the IMU's own quaternion -> foot forces from the joint
 * torques through the leg dynamics -> contact fusion of the schedule's phase prior with the foot height and
 * force models -> early / late contact events per leg -> linear Kalman filter for body position, velocity and
 * the four foot positions, swing feet ignored.
 *
 * Four legs (FR, FL, BR, BL); joint arrays are indexed 3*leg + joint (abad, hip, knee).  World frame z up;
 * quaternions (w, x, y, z); 3x3 matrices row-major.  One thread per handle.  Every double input must be
 * finite (CHEETAH_ERR_NOT_FINITE otherwise; the estimate is then unchanged). */
#ifndef CHEETAHRPC_ESTIMATION_H
#define CHEETAHRPC_ESTIMATION_H

#include "cheetahrpc/common.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CHEETAH_ESTIMATOR_LEGS 4

typedef struct cheetah_estimator_params {
  const char* robot_file;           /* default config/robots/mini_cheetah.yaml on the data search path (docs/api.md) */
  /* Orientation filter (2.11-2.13). */
  int use_imu_quaternion;           /* 1: take the IMU's quaternion instead, default 0 */
  double kappa_ref;                 /* correction gain at rest [1/s], > 0, default 2 (thesis 0.1) */
  double bias_gain;                 /* gyro-bias integrator gain [1/s^2], >= 0 (0: the thesis' filter), default 1 */
  double max_gyro_bias;             /* bias estimate clamp per axis [rad/s], default 0.1 */
  double accel_compensation_tau_s;  /* low-pass of the body acceleration removed before (2.12), 0: off, default 0.01 */
  /* Kalman filter (2.14-2.19), standard deviations. */
  double accel_noise;               /* [m/s^2], default 0.5 */
  double position_process_noise;    /* [m/sqrt(s)], default 1e-4 */
  double foot_process_noise;        /* planted-foot slip [m/sqrt(s)], default 2e-3 */
  double foot_position_noise;       /* kinematic foot position [m], default 2e-3 */
  double foot_velocity_noise;       /* kinematic foot velocity [m/s], default 0.05 */
  double foot_height_noise;         /* contact height [m], default 5e-3 */
  double swing_noise_scale;         /* noise inflation of a leg with trust 0, >= 0, default 1e6 */
  double ground_height;             /* assumed ground height [m], default 0 */
  double trust_zero_probability;    /* foot trust 0 below this contact probability, default 0.5 */
  double trust_full_probability;    /* foot trust 1 above this one, default 0.8 */
  /* Contact fusion (2.28-2.38); every sigma > 0. */
  double mu_c0, sigma_c0, mu_c1, sigma_c1;      /* phase prior in stance (defaults 0, 0.05, 1, 0.05) */
  double mu_cb0, sigma_cb0, mu_cb1, sigma_cb1;  /* phase prior in swing (defaults 0, 0.05, 1, 0.05) */
  double sigma_phase;               /* trust in the schedule, default 0.3 */
  double mu_zg, sigma_zg;           /* ground height model [m] relative to ground_height, defaults 0, 0.02 */
  double sigma_pz;                  /* trust in the height model, default 0.3 */
  double mu_fc, sigma_fc;           /* force at contact onset and its noise [N], defaults 10, 4 */
  double sigma_fz;                  /* trust in the force model, default 0.15 */
  double contact_threshold;         /* contact when the fused probability exceeds this, (0, 1), default 0.5 */
  /* Foot force from joint torques. */
  int use_force_observer;           /* 1: momentum observer on the leg dynamics (default); 0: -(J^T)^-1 tau */
  double force_observer_gain;       /* [1/s], > 0, default 150 */
  /* Event FSM (Fig. 2-9). */
  double early_min_swing_subphase;  /* contact before this swing subphase is ignored, default 0.25 */
  double late_grace_s;              /* estimated contact may trail the schedule by this much [s], default 0.015 */
} cheetah_estimator_params;

/* Writes the defaults (CHEETAH_ERR_NULL_ARGUMENT for NULL). */
CHEETAH_API cheetah_status cheetah_estimator_params_default(cheetah_estimator_params* params);

typedef enum cheetah_gait_event {
  CHEETAH_GAIT_EVENT_NORMAL = 0,
  CHEETAH_GAIT_EVENT_EARLY_CONTACT = 1,  /* touchdown during scheduled swing */
  CHEETAH_GAIT_EVENT_LATE_CONTACT = 2    /* no touchdown although stance is scheduled */
} cheetah_gait_event;

typedef enum cheetah_leg_action {
  CHEETAH_LEG_ACTION_SWING = 0,        /* follow the swing trajectory */
  CHEETAH_LEG_ACTION_STANCE = 1,       /* produce ground force */
  CHEETAH_LEG_ACTION_SEEK_GROUND = 2   /* reach down for the ground, carry no force */
} cheetah_leg_action;

/* One tick of sensor data and the schedule the sensors belong to. */
typedef struct cheetah_estimator_input {
  double dt;                                      /* [s], > 0 */
  double gyro_B[3];                               /* [rad/s] */
  double accel_B[3];                              /* specific force [m/s^2] (standing still: 0, 0, 9.81) */
  double quat_WB_imu[4];                          /* the IMU's orientation, used with use_imu_quaternion */
  double q[3 * CHEETAH_ESTIMATOR_LEGS];           /* joint angles [rad] */
  double qd[3 * CHEETAH_ESTIMATOR_LEGS];          /* joint rates [rad/s] */
  double tau[3 * CHEETAH_ESTIMATOR_LEGS];         /* torques the motors apply [N m] */
  int scheduled_stance[CHEETAH_ESTIMATOR_LEGS];   /* 1 stance, 0 swing (cheetah_gait_leg) */
  double subphase[CHEETAH_ESTIMATOR_LEGS];        /* of the scheduled stance / swing, [0, 1] */
} cheetah_estimator_input;

/* dt 0.001, still and level (accel 0, 0, 9.81; identity quaternion), zero joints, all legs in stance at
 * subphase 0.5. */
CHEETAH_API cheetah_status cheetah_estimator_input_default(cheetah_estimator_input* input);

typedef struct cheetah_estimate {
  double quat_WB[4];                                /* body orientation (w, x, y, z) */
  double R_WB[9];                                   /* the same as a rotation matrix, row-major */
  double rpy[3];                                    /* roll, pitch, yaw (ZYX) [rad] */
  double omega_B[3];                                /* gyro rate with the bias estimate removed [rad/s] */
  double p_W[3], v_W[3];                            /* body position [m] and velocity [m/s] */
  double foot_W[CHEETAH_ESTIMATOR_LEGS][3];         /* foot centres [m] */
  double f_grf_W[CHEETAH_ESTIMATOR_LEGS][3];        /* estimated ground reaction force on the robot [N] */
  double foot_height[CHEETAH_ESTIMATOR_LEGS];       /* foot centre above its contact height [m] */
  double contact_probability[CHEETAH_ESTIMATOR_LEGS];  /* fused P(c) */
  double contact_prior[CHEETAH_ESTIMATOR_LEGS];        /* P(c | s_Phi, Phi) */
  double contact_p_height[CHEETAH_ESTIMATOR_LEGS];     /* P(c | p_z) (2.33) */
  double contact_p_force[CHEETAH_ESTIMATOR_LEGS];      /* P(c | f_z) (2.35) */
  int contact[CHEETAH_ESTIMATOR_LEGS];                 /* 1 when P(c) > contact_threshold */
  int event[CHEETAH_ESTIMATOR_LEGS];                   /* cheetah_gait_event */
  int action[CHEETAH_ESTIMATOR_LEGS];                  /* cheetah_leg_action */
  int use_for_force[CHEETAH_ESTIMATOR_LEGS];           /* 1 when the leg may carry ground force */
  double time_in_event_s[CHEETAH_ESTIMATOR_LEGS];
} cheetah_estimate;

typedef struct cheetah_estimator cheetah_estimator;

/* Loads the robot and builds the estimator (params NULL: the defaults), at the nominal height, level, at rest.
 * CHEETAH_ERR_FILE / CHEETAH_ERR_PARSE for the robot file, CHEETAH_ERR_INVALID_ARGUMENT or
 * CHEETAH_ERR_NOT_FINITE for parameters; the message goes to err[errlen] when err is not NULL.  *out is NULL on
 * failure. */
CHEETAH_API cheetah_status cheetah_estimator_create(const cheetah_estimator_params* params, cheetah_estimator** out,
                                                    char* err, size_t errlen);
/* Frees a handle; NULL is a no-op. */
CHEETAH_API void cheetah_estimator_destroy(cheetah_estimator* estimator);
/* The message of the last failed call on this handle ("" after a success); never NULL. */
CHEETAH_API const char* cheetah_estimator_last_error(const cheetah_estimator* estimator);

/* Sets the body position, velocity and orientation (gyro bias, force observers and event FSMs reset).
 * quat_WB NULL: level from the accelerometer reading accel_B (yaw 0); both NULL is an error. */
CHEETAH_API cheetah_status cheetah_estimator_reset(cheetah_estimator* estimator, const double p_W[3],
                                                   const double v_W[3], const double quat_WB[4],
                                                   const double accel_B[3]);
/* One tick.  CHEETAH_ERR_NOT_FINITE / CHEETAH_ERR_INVALID_ARGUMENT (dt <= 0, subphase outside [0, 1]) leave
 * the estimate unchanged. */
CHEETAH_API cheetah_status cheetah_estimator_update(cheetah_estimator* estimator, const cheetah_estimator_input* in);
/* The estimate after the last successful update (or reset). */
CHEETAH_API cheetah_status cheetah_estimator_get(cheetah_estimator* estimator, cheetah_estimate* out);
/* Gyro bias estimate of the orientation filter [rad/s]. */
CHEETAH_API cheetah_status cheetah_estimator_gyro_bias(cheetah_estimator* estimator, double out_bias_B[3]);

#ifdef __cplusplus
}
#endif

#endif /* CHEETAHRPC_ESTIMATION_H */
