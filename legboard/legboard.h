/* A leg board: three Mini Cheetah motor controllers (ids 1 abad, 2 hip, 3 knee) on one CAN bus.
 * C99, firmware-like: one periodic legboard_step(board, dt) does sample -> FSM -> control -> transmit.
 * No globals: any number of boards per process.  Nothing allocates after legboard_create.
 *
 * Coordinates: the simulator gives joint-side q, qd and takes joint torque.  Frames carry the actuator
 * output side as the motor's encoder reads it: q_out = sign * output_ratio * q_joint + zero_offset,
 * qd_out = sign * output_ratio * qd_joint, tau_out = sign * tau_joint / output_ratio (output_ratio is the
 * linkage after the actuator, e.g. 9.33 / 6 for the Mini Cheetah knee belt, 1 elsewhere; sign and
 * zero_offset how the motor is mounted).  A set-zero frame (FE) moves the encoder's zero further.
 *
 * Frame handling follows the motor-controller firmware (docs/can.md, "The board"): every frame to ids 1..3
 * is answered, whatever its DLC (bytes past the DLC read as 0); seven FF bytes and FC / FD / FE are the
 * special frames, any other last byte makes an ordinary command; commands are latched in every mode and act
 * in motor mode (a command latched at rest acts on entering motor mode); the set-zero reply still carries
 * the position before zeroing; reply values outside the ranges wrap as the firmware's packing does. */
#ifndef LEGBOARD_LEGBOARD_H
#define LEGBOARD_LEGBOARD_H

#include <stddef.h>
#include <stdint.h>

#include "legboard/can_transport.h"
#include "legboard/mc_protocol.h"
#include "legboard/motor_fsm.h"
#include "legboard/motor_thermal.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct legboard legboard;

typedef struct legboard_motor_params {
  mc_ranges ranges;         /* the bus ranges this motor is configured with */
  double gear_ratio;        /* rotor -> joint (6, 6, 9.33) */
  double output_ratio;      /* actuator output -> joint linkage (1, 1, 1.555) */
  double sign;              /* +1 or -1: the motor's direction against the joint's */
  double zero_offset_rad;   /* what the encoder reads (output side) with the joint at 0 */
  double tau_max_joint_Nm;  /* the board's torque clamp at the joint (17, 17, 26) */
  double bus_voltage_V;     /* for the voltage headroom of the 7-byte reply */
  motor_thermal_params thermal;
} legboard_motor_params;

typedef struct legboard_params {
  int leg;                          /* 0 FR, 1 FL, 2 BR, 3 BL (diagnostics only) */
  legboard_motor_params motor[MC_MOTORS_PER_LEG];
  int reply_dlc;                    /* MC_REPLY_DLC (v1 firmware) or MC_REPLY_DLC_EXT (v2) */
  double watchdog_timeout_s;        /* 0.025 */
  double tau_ff_cutoff_hz;          /* feed-forward low-pass; <= 0 disables */
} legboard_params;

typedef enum legboard_fault { LEGBOARD_FAULT_NONE = 0, LEGBOARD_FAULT_OVER_TEMP = 1 } legboard_fault;

typedef struct legboard_status {
  int leg;
  motor_mode mode[MC_MOTORS_PER_LEG];
  legboard_fault fault[MC_MOTORS_PER_LEG];
  double winding_C[MC_MOTORS_PER_LEG];
  double torque_limit_joint_Nm[MC_MOTORS_PER_LEG]; /* derated */
  double tau_joint_Nm[MC_MOTORS_PER_LEG];
  uint64_t frames_rx;        /* every frame received */
  uint64_t frames_ignored;   /* for other ids */
  uint64_t frames_bad;       /* DLC below 8: still handled as the firmware does, but counted */
  uint64_t commands;         /* ordinary commands acted on (motor mode) */
  uint64_t replies_tx;
  uint64_t tx_errors;
  uint64_t watchdog_trips;
  uint64_t bad_samples;      /* non-finite shaft states refused */
} legboard_status;

/* Mini Cheetah defaults: gear 6/6/9.33, limits 17/17/26 N m, the v2 firmware's ranges (t +-18 N m) and 7-byte
 * replies, sign +1, no zero offset, 25 ms watchdog, 500 Hz feed-forward filter. */
void legboard_params_default(legboard_params* p);
/* Checks the parameters; returns 0 or -1 with one line in err. */
int legboard_params_check(const legboard_params* p, char* err, size_t err_len);

/* The board talks on `bus` (not owned; it should filter ids 1..3).  Returns 0 or -1 with err. */
int legboard_create(const legboard_params* p, can_transport* bus, legboard** out, char* err, size_t err_len);
void legboard_destroy(legboard* b); /* NULL is a no-op */

/* Shaft state for the next sample (joint side).  Non-finite values are refused and counted. */
void legboard_set_shaft_state(legboard* b, const double q_joint[MC_MOTORS_PER_LEG],
                              const double qd_joint[MC_MOTORS_PER_LEG]);
/* Handles the frames waiting on the bus now and replies to each (between steps, like the receive
 * interrupt of the real controller).  Returns the frames handled, or -1 on a bus error. */
int legboard_poll(legboard* b);
/* One tick: sample the shaft state, handle waiting frames (FSM), run the watchdog, thermal model and
 * control law, transmit the replies.  Returns 0, or -1 on a bus error (the control step still ran). */
int legboard_step(legboard* b, double dt);
/* Present joint torques [N m] (never NaN). */
void legboard_joint_torque(const legboard* b, double tau_joint[MC_MOTORS_PER_LEG]);
void legboard_get_status(const legboard* b, legboard_status* out);
/* The ranges of motor index 0..2. */
const mc_ranges* legboard_motor_ranges(const legboard* b, int motor);

#ifdef __cplusplus
}
#endif

#endif
