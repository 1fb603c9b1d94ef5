/* Motor-side impedance law: tau = kp (p_des - p) + kd (v_des - v) + lowpass(tau_ff), clamped to +-limit. */
#ifndef LEGBOARD_MOTOR_CONTROL_H
#define LEGBOARD_MOTOR_CONTROL_H

#include "legboard/mc_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct motor_control {
  double tau_ff_filtered; /* low-passed feed-forward [N m] */
} motor_control;

void motor_control_reset(motor_control* c);
/* alpha of the first-order feed-forward low-pass for a cutoff [Hz] and step dt [s]; 1 when cutoff <= 0. */
double motor_control_lowpass_alpha(double cutoff_hz, double dt);
/* One control step.  Returns the clamped torque; a non-finite result (bad input) gives 0. */
double motor_control_step(motor_control* c, const mc_command* cmd, double p, double v, double alpha,
                          double tau_limit);

#ifdef __cplusplus
}
#endif

#endif
