/* cheetah-rpc C API: gait table (thesis Table 6.1) and phase-based gait scheduler (2.25-2.27).  C99.
 *
 * The scheduler keeps an overall phase and one phase per leg; leg i is in stance while its phase is at or below
 * its switching phase (2.26).  A gait switch never makes a phase jump: each leg glides to the new offset at a
 * bounded rate and adopts the new switching phase at its next touchdown.  Gaits are named stand, amble,
 * walking_trot, trot, running_trot, pace, bound, rotary_gallop, pronk.
 *
 * One thread per handle.  Every double input must be finite (CHEETAH_ERR_NOT_FINITE otherwise), except where a
 * field says +INFINITY is allowed.  Outputs may be +INFINITY where noted (stand has no period). */
#ifndef CHEETAHRPC_GAIT_H
#define CHEETAHRPC_GAIT_H

#include "cheetahrpc/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A gait definition.  period_s is +INFINITY for stand (always in stance). */
typedef struct cheetah_gait_def {
  const char* name;                        /* static string for table entries; may be NULL for custom gaits */
  double period_s;                         /* T_P [s], > 0, or +INFINITY */
  double switching_phase;                  /* fraction of the cycle in stance, (0, 1] */
  int num_legs;
  double offset[CHEETAH_NUM_LEGS_MAX];     /* phase offset per leg (FR, FL, BR, BL, ...) */
} cheetah_gait_def;

/* Number of gaits in the table (9) and entry `index` in table order. */
CHEETAH_API cheetah_status cheetah_gait_table_size(int* out_count);
CHEETAH_API cheetah_status cheetah_gait_table_entry(int index, cheetah_gait_def* out);
/* Table index of a gait name; CHEETAH_ERR_INVALID_ARGUMENT for an unknown name. */
CHEETAH_API cheetah_status cheetah_gait_table_find(const char* name, int* out_index);

typedef struct cheetah_gait_params {
  int num_legs;                  /* 1..CHEETAH_NUM_LEGS_MAX, default 4 */
  double max_phase_correction;   /* bound on the phase-rate correction, [0, 1), default 0.5 */
  double phase_correction_gain;  /* correction per unit offset error [1/cycle], >= 0, default 4 */
  double alpha_max_rad;          /* maximum leg angle hip -> foot for (2.27), default 0.35 */
  double period_min_s;           /* period bounds, 0 < min <= max, default 0.25 and 0.8 */
  double period_max_s;
} cheetah_gait_params;

/* Writes the defaults (CHEETAH_ERR_NULL_ARGUMENT for NULL). */
CHEETAH_API cheetah_status cheetah_gait_params_default(cheetah_gait_params* params);

typedef struct cheetah_gait cheetah_gait;

/* Creates a scheduler in stand (params NULL: the defaults).  CHEETAH_ERR_INVALID_ARGUMENT for parameters out
 * of range; *out is NULL on failure. */
CHEETAH_API cheetah_status cheetah_gait_create(const cheetah_gait_params* params, cheetah_gait** out);
/* Frees a handle; NULL is a no-op. */
CHEETAH_API void cheetah_gait_destroy(cheetah_gait* gait);
/* The message of the last failed call on this handle ("" after a success); never NULL. */
CHEETAH_API const char* cheetah_gait_last_error(const cheetah_gait* gait);

/* Selects a table gait by name (CHEETAH_ERR_INVALID_ARGUMENT if unknown; the gait in force is kept). */
CHEETAH_API cheetah_status cheetah_gait_set(cheetah_gait* gait, const char* name);
/* Selects any gait definition with num_legs offsets; it is reported as "custom" (def->name is not kept). */
CHEETAH_API cheetah_status cheetah_gait_set_custom(cheetah_gait* gait, const cheetah_gait_def* def);
/* Sets the period from now on (ignored in stand), clamped to the bounds when clamp != 0; no phase jump. */
CHEETAH_API cheetah_status cheetah_gait_set_period(cheetah_gait* gait, double period_s, int clamp);
/* Period from (2.27) for body height h, velocity v_xy_W[2], yaw rate and the hips r_xy_legs[2*num_legs]
 * (NULL: zero), plus the swing time; clamped to the bounds.  Does not change the scheduler. */
CHEETAH_API cheetah_status cheetah_gait_adapted_period(cheetah_gait* gait, double height_m, const double v_xy_W[2],
                                                       double yaw_rate, const double* r_xy_legs,
                                                       double swing_time_s, double* out_period_s);
/* Advances by dt >= 0 [s]. */
CHEETAH_API cheetah_status cheetah_gait_update(cheetah_gait* gait, double dt);

/* The gait in force: its name (valid until the next set call), period (+INFINITY in stand) and overall
 * phase in [0, 1).  Any output pointer may be NULL. */
CHEETAH_API cheetah_status cheetah_gait_current(cheetah_gait* gait, const char** out_name, double* out_period_s,
                                                double* out_overall_phase);

typedef struct cheetah_gait_leg_state {
  int stance;                  /* scheduled contact s_Phi (2.26): 1 stance, 0 swing */
  double phase;                /* phi_i in [0, 1) */
  double subphase;             /* progress through the current stance or swing, [0, 1] */
  double switching_phase;      /* in force for this leg */
  double time_remaining_s;     /* until the end of the current stance / swing (+INFINITY in stand) */
  double stance_duration_s;    /* of the current / next stance (+INFINITY in stand) */
  double swing_duration_s;     /* of the current / next swing */
} cheetah_gait_leg_state;

CHEETAH_API cheetah_status cheetah_gait_leg(cheetah_gait* gait, int leg, cheetah_gait_leg_state* out);
/* Predicted scheduled contact (1/0) and unwrapped phase of a leg t_ahead_s >= 0 from now, with the current gait,
 * period and phase correction. */
CHEETAH_API cheetah_status cheetah_gait_contact_at(cheetah_gait* gait, int leg, double t_ahead_s, int* out_contact);
CHEETAH_API cheetah_status cheetah_gait_phase_at(cheetah_gait* gait, int leg, double t_ahead_s, double* out_phase);

#ifdef __cplusplus
}
#endif

#endif /* CHEETAHRPC_GAIT_H */
