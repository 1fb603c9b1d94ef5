/* Winding thermal model (see motor_thermal.h).
 * Copper loss of a three-phase machine with amplitude-invariant dq currents: P = 3/2 R(T) i_q^2, with
 * i_q = tau / KT and R(T) = R_25 (1 + 0.00393 (T - 25)) for copper.
 * C dT/dt = P - (T - T_ambient) / R_th, integrated exactly over dt for the present power. */
#include "legboard/motor_thermal.h"

#include <math.h>

static const double k_copper_alpha_per_K = 0.00393;

void motor_thermal_init(motor_thermal* th, const motor_thermal_params* p) {
  th->winding_C = p->ambient_C;
  th->power_W = 0.0;
}

double motor_thermal_current(const motor_thermal_params* p, double tau_motor_Nm) {
  return p->kt_Nm_per_A > 0.0 ? tau_motor_Nm / p->kt_Nm_per_A : 0.0;
}

void motor_thermal_step(motor_thermal* th, const motor_thermal_params* p, double tau_motor_Nm, double dt) {
  const double i = motor_thermal_current(p, tau_motor_Nm);
  const double r = p->r_phase_ohm * (1.0 + k_copper_alpha_per_K * (th->winding_C - 25.0));
  const double tau_th = p->r_th_K_per_W * p->c_th_J_per_K;
  double t_inf;
  if (!(dt > 0.0) || !(tau_th > 0.0)) return;
  th->power_W = 1.5 * r * i * i;
  t_inf = p->ambient_C + th->power_W * p->r_th_K_per_W;
  th->winding_C = t_inf + (th->winding_C - t_inf) * exp(-dt / tau_th);
}

double motor_thermal_derating(const motor_thermal* th, const motor_thermal_params* p) {
  const double span = p->fault_C - p->derate_start_C;
  double x;
  if (th->winding_C <= p->derate_start_C || !(span > 0.0)) return 1.0;
  x = (th->winding_C - p->derate_start_C) / span;
  if (x > 1.0) x = 1.0;
  return 1.0 - x * (1.0 - p->derate_min_fraction);
}

int motor_thermal_over_temp(const motor_thermal* th, const motor_thermal_params* p) {
  return th->winding_C >= p->fault_C;
}

int motor_thermal_fault_clearable(const motor_thermal* th, const motor_thermal_params* p) {
  return th->winding_C < p->fault_clear_C;
}
