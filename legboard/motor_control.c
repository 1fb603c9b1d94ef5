/* Motor-side impedance law (see motor_control.h). */
#include "legboard/motor_control.h"

#include <math.h>

void motor_control_reset(motor_control* c) { c->tau_ff_filtered = 0.0; }

double motor_control_lowpass_alpha(double cutoff_hz, double dt) {
  const double two_pi = 6.283185307179586;
  double rc;
  if (!(cutoff_hz > 0.0) || !(dt > 0.0)) return 1.0;
  rc = 1.0 / (two_pi * cutoff_hz);
  return dt / (dt + rc);
}

double motor_control_step(motor_control* c, const mc_command* cmd, double p, double v, double alpha,
                          double tau_limit) {
  double tau;
  c->tau_ff_filtered += alpha * ((double)cmd->t_ff - c->tau_ff_filtered);
  tau = (double)cmd->kp * ((double)cmd->p_des - p) + (double)cmd->kd * ((double)cmd->v_des - v) +
        c->tau_ff_filtered;
  if (!isfinite(tau)) return 0.0;
  if (tau > tau_limit) tau = tau_limit;
  if (tau < -tau_limit) tau = -tau_limit;
  return tau;
}
