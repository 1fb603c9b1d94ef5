/* cheetah-rpc C API: robot model (parameter files) and per-leg kinematics.  C99.
 *
 * A cheetah_model is an immutable robot description loaded from a robot file (config/robots/NAME.yaml) plus a
 * slot for the message of its last failed call.  Calls on one handle from several threads at once are not
 * allowed (the message slot is shared); load one handle per thread, or serialise the calls.
 *
 * Legs are indexed in file order (FR, FL, BR, BL for the quadrupeds), 0 <= leg < num_legs.  Joint vectors
 * q[3] = (abad, hip, knee) [rad].  The hip frame of a leg is body-aligned with its origin at the abad joint.
 * 3x3 matrices are row-major double[9].  Every double input must be finite: NaN or infinity is refused with
 * CHEETAH_ERR_NOT_FINITE and the outputs are left untouched. */
#ifndef CHEETAHRPC_MODEL_H
#define CHEETAHRPC_MODEL_H

#include "cheetahrpc/common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cheetah_model cheetah_model;

/* Loads a robot file.  On success *out is a new handle; on failure *out is NULL and the status says why
 * (CHEETAH_ERR_FILE: cannot open; CHEETAH_ERR_PARSE: a missing or malformed key).  cheetah_model_load_ex
 * also writes the one-line message (naming the file and the key) into err[errlen], NUL-terminated and
 * truncated if needed; err may be NULL when errlen is 0.  On success err is set to "". */
CHEETAH_API cheetah_status cheetah_model_load(const char* path, cheetah_model** out);
CHEETAH_API cheetah_status cheetah_model_load_ex(const char* path, cheetah_model** out, char* err, size_t errlen);

/* Frees a handle; NULL is a no-op. */
CHEETAH_API void cheetah_model_destroy(cheetah_model* model);

/* The message of the last failed call on this handle ("" after a successful call); valid until the next call
 * on the handle.  Never NULL (a NULL handle gives a fixed message). */
CHEETAH_API const char* cheetah_model_last_error(const cheetah_model* model);

/* ---- accessors ---- */
/* Robot name from the file; the string lives as long as the handle. */
CHEETAH_API cheetah_status cheetah_model_name(cheetah_model* model, const char** out_name);
CHEETAH_API cheetah_status cheetah_model_num_legs(cheetah_model* model, int* out_num_legs);
/* Leg name (e.g. "FR"); lives as long as the handle. */
CHEETAH_API cheetah_status cheetah_model_leg_name(cheetah_model* model, int leg, const char** out_name);
/* Lumped (single rigid body) mass [kg] and body inertia about the CoM in the body frame [kg m^2]. */
CHEETAH_API cheetah_status cheetah_model_mass(cheetah_model* model, double* out_mass_kg);
CHEETAH_API cheetah_status cheetah_model_inertia(cheetah_model* model, double out_inertia_B[9]);
/* Abad joint location of a leg in the body frame [m]. */
CHEETAH_API cheetah_status cheetah_model_hip_position(cheetah_model* model, int leg, double out_p_B[3]);
/* Nominal standing CoM height [m] and standing joint angles of a leg [rad]. */
CHEETAH_API cheetah_status cheetah_model_nominal_height(cheetah_model* model, double* out_height_m);
CHEETAH_API cheetah_status cheetah_model_stand_angles(cheetah_model* model, int leg, double out_q[3]);
/* Joint limits of a leg [rad] (the abad range is mirrored for right legs). */
CHEETAH_API cheetah_status cheetah_model_joint_limits(cheetah_model* model, int leg, double out_q_min[3],
                                                      double out_q_max[3]);
/* Joint-side torque limits of a leg [N m]. */
CHEETAH_API cheetah_status cheetah_model_torque_limits(cheetah_model* model, int leg, double out_tau_max[3]);

/* ---- kinematics of one leg ---- */
/* Foot centre in the body frame / hip frame [m]. */
CHEETAH_API cheetah_status cheetah_model_foot_position_body(cheetah_model* model, int leg, const double q[3],
                                                            double out_p_B[3]);
CHEETAH_API cheetah_status cheetah_model_foot_position_hip(cheetah_model* model, int leg, const double q[3],
                                                           double out_p_hip[3]);
/* Foot Jacobian d p / d q (the same in both frames), row-major: J[3*row + col] = d p_row / d q_col. */
CHEETAH_API cheetah_status cheetah_model_foot_jacobian(cheetah_model* model, int leg, const double q[3],
                                                       double out_J[9]);
/* Jdot * qdot, the velocity-product term of the foot acceleration [m/s^2]. */
CHEETAH_API cheetah_status cheetah_model_foot_jdot_qdot(cheetah_model* model, int leg, const double q[3],
                                                        const double qd[3], double out_a[3]);
/* Joint-space inertia of the leg (fixed body), links plus reflected rotor inertia, row-major [kg m^2]. */
CHEETAH_API cheetah_status cheetah_model_leg_mass_matrix(cheetah_model* model, int leg, const double q[3],
                                                         double out_M[9]);
/* Operational-space inertia at the foot, Lambda = (J M^-1 J^T)^-1, row-major [kg]. */
CHEETAH_API cheetah_status cheetah_model_foot_op_space_inertia(cheetah_model* model, int leg, const double q[3],
                                                               double out_Lambda[9]);
/* Inverse kinematics for a foot position in the hip frame (analytic, knee-backward branch).  Always writes
 * out_q; *out_reachable is 1 when the target is reached exactly, 0 when it is out of reach (then out_q is the
 * leg stretched or folded towards the target).  Joint limits are not applied.  Returns CHEETAH_OK in both
 * cases. */
CHEETAH_API cheetah_status cheetah_model_inverse_kinematics(cheetah_model* model, int leg, const double p_hip[3],
                                                            double out_q[3], int* out_reachable);

#ifdef __cplusplus
}
#endif

#endif /* CHEETAHRPC_MODEL_H */
