/* Winding thermal model of one motor: I^2 R copper loss into a first-order thermal mass, torque derating
 * as the winding heats, an over-temperature flag. */
#ifndef LEGBOARD_MOTOR_THERMAL_H
#define LEGBOARD_MOTOR_THERMAL_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct motor_thermal_params {
  double kt_Nm_per_A;        /* motor-side torque constant (q-axis current amplitude) */
  double r_phase_ohm;        /* phase resistance at 25 C */
  double r_th_K_per_W;       /* winding -> ambient thermal resistance */
  double c_th_J_per_K;       /* winding thermal capacitance */
  double ambient_C;
  double derate_start_C;     /* full torque below this */
  double fault_C;            /* over-temperature fault at or above this */
  double fault_clear_C;      /* a fault may be cleared below this */
  double derate_min_fraction;/* torque-limit fraction reached at fault_C */
} motor_thermal_params;

typedef struct motor_thermal {
  double winding_C;
  double power_W; /* last copper loss */
} motor_thermal;

void motor_thermal_init(motor_thermal* th, const motor_thermal_params* p);
/* Integrates dt [s] at motor-side torque tau_motor [N m]. */
void motor_thermal_step(motor_thermal* th, const motor_thermal_params* p, double tau_motor_Nm, double dt);
/* Fraction of the actuator torque limit available at the present temperature, in (0, 1]. */
double motor_thermal_derating(const motor_thermal* th, const motor_thermal_params* p);
int motor_thermal_over_temp(const motor_thermal* th, const motor_thermal_params* p);
int motor_thermal_fault_clearable(const motor_thermal* th, const motor_thermal_params* p);
/* Phase current amplitude [A] for a motor-side torque. */
double motor_thermal_current(const motor_thermal_params* p, double tau_motor_Nm);

#ifdef __cplusplus
}
#endif

#endif
