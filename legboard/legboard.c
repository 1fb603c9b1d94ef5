/* A leg board of three motor controllers (see legboard.h). */
#include "legboard/legboard.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "legboard/motor_control.h"

enum { LEGBOARD_REPLY_QUEUE = 64 };

typedef struct legboard_motor {
  legboard_motor_params p;
  motor_fsm fsm;
  mc_command cmd;          /* latched command, actuator-output side */
  motor_control ctl;
  motor_thermal thermal;
  double set_zero_shift;   /* FE: the encoder reading taken as its new 0 */
  double q_out, qd_out;    /* last sample, as the encoder reads it (see legboard.h) */
  double tau_out;          /* applied torque, actuator output side */
  double since_command_s;
  int watchdog_tripped;
  legboard_fault fault;
} legboard_motor;

struct legboard {
  legboard_params params;
  can_transport* bus;
  legboard_motor motor[MC_MOTORS_PER_LEG];
  double q_joint_in[MC_MOTORS_PER_LEG], qd_joint_in[MC_MOTORS_PER_LEG];
  uint8_t reply_queue[LEGBOARD_REPLY_QUEUE]; /* motor index per pending reply */
  int replies_pending;
  legboard_status st;
};

static void zero_command(legboard_motor* m) {
  memset(&m->cmd, 0, sizeof m->cmd);
  motor_control_reset(&m->ctl);
  m->tau_out = 0.0;
}

/* The latched command survives mode changes, as in the firmware: a command received at rest acts from the
 * entry into motor mode on (the host driver sends a zero command before FC for that reason). */
static void on_enter_motor(void* ctx) {
  legboard_motor* m = (legboard_motor*)ctx;
  motor_control_reset(&m->ctl);
  m->tau_out = 0.0;
  m->since_command_s = 0.0;
  m->watchdog_tripped = 0;
}
static void on_exit_motor(void* ctx) {
  legboard_motor* m = (legboard_motor*)ctx;
  motor_control_reset(&m->ctl);
  m->tau_out = 0.0;
}
static void on_enter_fault(void* ctx) {
  legboard_motor* m = (legboard_motor*)ctx;
  zero_command(m);
  m->fault = LEGBOARD_FAULT_OVER_TEMP;
}
static void on_exit_fault(void* ctx) { ((legboard_motor*)ctx)->fault = LEGBOARD_FAULT_NONE; }

static const motor_fsm_hooks k_hooks = {
    /* on_enter */ {NULL, on_enter_motor, on_enter_fault},
    /* on_exit  */ {NULL, on_exit_motor, on_exit_fault},
};

void legboard_params_default(legboard_params* p) {
  static const double gear[3] = {6.0, 6.0, 9.33};
  static const double tau_max[3] = {17.0, 17.0, 26.0};
  int j;
  memset(p, 0, sizeof *p);
  p->leg = 0;
  p->reply_dlc = mc_reply_dlc_for_firmware(MC_FIRMWARE_V2);
  p->watchdog_timeout_s = 0.025;
  p->tau_ff_cutoff_hz = 500.0;
  for (j = 0; j < MC_MOTORS_PER_LEG; ++j) {
    legboard_motor_params* m = &p->motor[j];
    mc_ranges_for_firmware(MC_FIRMWARE_V2, &m->ranges);
    m->gear_ratio = gear[j];
    m->output_ratio = gear[j] / 6.0;
    m->sign = 1.0;
    m->zero_offset_rad = 0.0;
    m->tau_max_joint_Nm = tau_max[j];
    m->bus_voltage_V = 24.0;
    m->thermal.kt_Nm_per_A = 0.08;
    m->thermal.r_phase_ohm = 0.105;
    m->thermal.r_th_K_per_W = 2.0;
    m->thermal.c_th_J_per_K = 25.0;
    m->thermal.ambient_C = 25.0;
    m->thermal.derate_start_C = 100.0;
    m->thermal.fault_C = 125.0;
    m->thermal.fault_clear_C = 90.0;
    m->thermal.derate_min_fraction = 0.5;
  }
}

#define CHECK(cond, ...)                      \
  do {                                        \
    if (!(cond)) {                            \
      snprintf(err, err_len, __VA_ARGS__);    \
      return -1;                              \
    }                                         \
  } while (0)

int legboard_params_check(const legboard_params* p, char* err, size_t err_len) {
  int j;
  CHECK(p->reply_dlc == MC_REPLY_DLC || p->reply_dlc == MC_REPLY_DLC_EXT, "legboard: reply_dlc must be 6 or 7, not %d",
        p->reply_dlc);
  CHECK(isfinite(p->watchdog_timeout_s) && p->watchdog_timeout_s > 0.0, "legboard: watchdog_timeout_s must be > 0");
  CHECK(isfinite(p->tau_ff_cutoff_hz), "legboard: tau_ff_cutoff_hz must be finite");
  for (j = 0; j < MC_MOTORS_PER_LEG; ++j) {
    const legboard_motor_params* m = &p->motor[j];
    const motor_thermal_params* t = &m->thermal;
    const mc_ranges* r = &m->ranges;
    CHECK(r->p_max > r->p_min && r->v_max > r->v_min && r->kp_max > r->kp_min && r->kd_max > r->kd_min &&
              r->t_max > r->t_min && isfinite(r->p_max - r->p_min) && isfinite(r->v_max - r->v_min) &&
              isfinite(r->kp_max - r->kp_min) && isfinite(r->kd_max - r->kd_min) && isfinite(r->t_max - r->t_min),
          "legboard: motor %d ranges must be finite with min < max", j + 1);
    CHECK(m->sign == 1.0 || m->sign == -1.0, "legboard: motor %d sign must be 1 or -1", j + 1);
    CHECK(isfinite(m->zero_offset_rad), "legboard: motor %d zero_offset_rad must be finite", j + 1);
    CHECK(isfinite(m->gear_ratio) && m->gear_ratio > 0.0, "legboard: motor %d gear_ratio must be > 0", j + 1);
    CHECK(isfinite(m->output_ratio) && m->output_ratio > 0.0, "legboard: motor %d output_ratio must be > 0", j + 1);
    CHECK(isfinite(m->tau_max_joint_Nm) && m->tau_max_joint_Nm > 0.0, "legboard: motor %d tau_max must be > 0", j + 1);
    CHECK(isfinite(t->kt_Nm_per_A) && t->kt_Nm_per_A > 0.0, "legboard: motor %d KT must be > 0", j + 1);
    CHECK(isfinite(t->r_phase_ohm) && t->r_phase_ohm >= 0.0, "legboard: motor %d phase resistance must be >= 0", j + 1);
    CHECK(isfinite(t->r_th_K_per_W) && t->r_th_K_per_W > 0.0 && isfinite(t->c_th_J_per_K) && t->c_th_J_per_K > 0.0,
          "legboard: motor %d thermal resistance and capacitance must be > 0", j + 1);
    CHECK(t->ambient_C < t->derate_start_C && t->derate_start_C < t->fault_C && t->fault_clear_C < t->fault_C,
          "legboard: motor %d needs ambient < derate_start < fault and fault_clear < fault", j + 1);
    CHECK(t->derate_min_fraction > 0.0 && t->derate_min_fraction <= 1.0,
          "legboard: motor %d derate_min_fraction must be in (0, 1]", j + 1);
  }
  return 0;
}

int legboard_create(const legboard_params* p, can_transport* bus, legboard** out, char* err, size_t err_len) {
  legboard* b;
  int j;
  *out = NULL;
  if (p == NULL || bus == NULL) {
    snprintf(err, err_len, "legboard: parameters and bus are required");
    return -1;
  }
  if (legboard_params_check(p, err, err_len) != 0) return -1;
  b = (legboard*)calloc(1, sizeof *b);
  if (b == NULL) {
    snprintf(err, err_len, "legboard: out of memory");
    return -1;
  }
  b->params = *p;
  b->bus = bus;
  b->st.leg = p->leg;
  for (j = 0; j < MC_MOTORS_PER_LEG; ++j) {
    legboard_motor* m = &b->motor[j];
    m->p = p->motor[j];
    motor_thermal_init(&m->thermal, &m->p.thermal);
    motor_fsm_init(&m->fsm, &k_hooks, m);
  }
  *out = b;
  return 0;
}

void legboard_destroy(legboard* b) { free(b); }

void legboard_set_shaft_state(legboard* b, const double q_joint[3], const double qd_joint[3]) {
  int j;
  for (j = 0; j < MC_MOTORS_PER_LEG; ++j) {
    if (!isfinite(q_joint[j]) || !isfinite(qd_joint[j])) {
      b->st.bad_samples++;
      continue;
    }
    b->q_joint_in[j] = q_joint[j];
    b->qd_joint_in[j] = qd_joint[j];
  }
}

static void sample(legboard* b) {
  int j;
  for (j = 0; j < MC_MOTORS_PER_LEG; ++j) {
    legboard_motor* m = &b->motor[j];
    const double k = m->p.sign * m->p.output_ratio;
    m->q_out = k * b->q_joint_in[j] + m->p.zero_offset_rad - m->set_zero_shift;
    m->qd_out = k * b->qd_joint_in[j];
  }
}

static double torque_limit_out(const legboard_motor* m) {
  return m->p.tau_max_joint_Nm / m->p.output_ratio * motor_thermal_derating(&m->thermal, &m->p.thermal);
}

/* Voltage left between the bus and what the motor needs: phase resistance drop plus back-EMF. */
static double headroom_V(const legboard_motor* m) {
  const motor_thermal_params* t = &m->p.thermal;
  const double gear_act = m->p.gear_ratio / m->p.output_ratio;
  const double tau_motor = m->tau_out / gear_act;
  const double omega_motor = m->qd_out * gear_act;
  const double i = motor_thermal_current(t, tau_motor);
  const double v_need = fabs(t->r_phase_ohm * i + t->kt_Nm_per_A / 1.5 * omega_motor);
  const double h = m->p.bus_voltage_V / sqrt(3.0) - v_need;
  return h > 0.0 ? h : 0.0;
}

static int transmit(legboard* b) {
  int k, rc = 0;
  for (k = 0; k < b->replies_pending; ++k) {
    const int j = b->reply_queue[k];
    const legboard_motor* m = &b->motor[j];
    mc_reply rep;
    mc_frame f;
    struct can_frame cf;
    rep.motor_id = (uint8_t)(MC_ID_ABAD + j);
    rep.p = (float)m->q_out;
    rep.v = (float)m->qd_out;
    rep.t = (float)m->tau_out;
    rep.has_headroom = b->params.reply_dlc == MC_REPLY_DLC_EXT;
    rep.headroom_V = (float)headroom_V(m);
    mc_pack_reply_unclamped(&rep, &m->p.ranges, b->params.reply_dlc, &f);
    can_frame_from_mc(&f, &cf);
    if (can_transport_send(b->bus, &cf) == 0) b->st.replies_tx++;
    else {
      b->st.tx_errors++;
      rc = -1;
    }
  }
  b->replies_pending = 0;
  return rc;
}

/* One received frame through the FSM.  Returns 1 when it earns a reply (every frame to ids 1..3). */
static int handle_frame(legboard* b, const struct can_frame* cf) {
  mc_frame f;
  legboard_motor* m;
  mc_special sp;
  int i;
  b->st.frames_rx++;
  if ((cf->can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) || cf->can_id < MC_ID_ABAD ||
      cf->can_id > MC_ID_KNEE) {
    b->st.frames_ignored++;
    return 0;
  }
  can_frame_to_mc(cf, &f);
  /* The firmware reads the eight data bytes whatever the DLC; what a real receive mailbox holds past the
   * DLC is not defined, we read 0. */
  if (f.dlc < MC_COMMAND_DLC) {
    b->st.frames_bad++;
    for (i = f.dlc; i < MC_COMMAND_DLC; ++i) f.data[i] = 0;
  }
  f.dlc = MC_COMMAND_DLC;
  m = &b->motor[f.id - MC_ID_ABAD];
  sp = mc_classify_special(&f);
  switch (sp) {
    case MC_ENTER_MOTOR: motor_fsm_handle(&m->fsm, MOTOR_EV_ENTER_MOTOR, 0); break;
    case MC_EXIT_MOTOR:
      motor_fsm_handle(&m->fsm, MOTOR_EV_EXIT_MOTOR, motor_thermal_fault_clearable(&m->thermal, &m->p.thermal));
      break;
    case MC_SET_ZERO:
      /* like the real controller: zeroing only at rest, and this frame's reply still carries the sample taken
       * before it (q_out changes at the next sample) */
      if (m->fsm.mode == MOTOR_REST) m->set_zero_shift += m->q_out;
      break;
    case MC_SPECIAL_UNKNOWN: /* FF x7 and another last byte: an ordinary command to the firmware */
    case MC_NOT_SPECIAL:
      mc_unpack_command(&f, &m->p.ranges, &m->cmd);
      m->since_command_s = 0.0;
      m->watchdog_tripped = 0;
      b->st.commands++;
      break;
  }
  return 1;
}

static int receive(legboard* b, int* handled) {
  struct can_frame cf;
  int rc;
  *handled = 0;
  while ((rc = can_transport_recv(b->bus, &cf, 0)) == 1) {
    ++*handled;
    if (handle_frame(b, &cf)) {
      b->reply_queue[b->replies_pending++] = (uint8_t)(cf.can_id - MC_ID_ABAD);
      if (b->replies_pending == LEGBOARD_REPLY_QUEUE && transmit(b) != 0) return -1;
    }
  }
  return rc < 0 ? -1 : 0;
}

int legboard_poll(legboard* b) {
  int handled, rc = receive(b, &handled);
  if (transmit(b) != 0) rc = -1;
  return rc < 0 ? -1 : handled;
}

/* Time since the last command advances before this tick's frames are read, so a command received in
 * tick k zeroes at tick k + timeout/dt exactly when nothing follows it. */
static void advance_watchdogs(legboard* b, double dt) {
  int j;
  for (j = 0; j < MC_MOTORS_PER_LEG; ++j)
    if (b->motor[j].fsm.mode == MOTOR_MOTOR_MODE) b->motor[j].since_command_s += dt;
}

static void control(legboard* b, double dt) {
  const double alpha = motor_control_lowpass_alpha(b->params.tau_ff_cutoff_hz, dt);
  int j;
  for (j = 0; j < MC_MOTORS_PER_LEG; ++j) {
    legboard_motor* m = &b->motor[j];
    const double gear_act = m->p.gear_ratio / m->p.output_ratio;
    if (m->fsm.mode == MOTOR_MOTOR_MODE) {
      if (!m->watchdog_tripped && m->since_command_s >= b->params.watchdog_timeout_s - 1e-9) {
        memset(&m->cmd, 0, sizeof m->cmd); /* kp, kd, tau_ff, p_des, v_des; still in motor mode */
        motor_control_reset(&m->ctl);
        m->watchdog_tripped = 1;
        b->st.watchdog_trips++;
      }
      m->tau_out = motor_control_step(&m->ctl, &m->cmd, m->q_out, m->qd_out, alpha, torque_limit_out(m));
    } else {
      m->tau_out = 0.0;
    }
    motor_thermal_step(&m->thermal, &m->p.thermal, m->tau_out / gear_act, dt);
    if (m->fsm.mode != MOTOR_FAULT && motor_thermal_over_temp(&m->thermal, &m->p.thermal)) {
      motor_fsm_handle(&m->fsm, MOTOR_EV_OVER_TEMP, 0);
      m->tau_out = 0.0;
    }
  }
}

int legboard_step(legboard* b, double dt) {
  int handled, rc;
  if (!isfinite(dt) || dt < 0.0) dt = 0.0;
  sample(b);
  advance_watchdogs(b, dt);
  rc = receive(b, &handled);
  control(b, dt);
  if (transmit(b) != 0) rc = -1;
  return rc;
}

void legboard_joint_torque(const legboard* b, double tau_joint[3]) {
  int j;
  for (j = 0; j < MC_MOTORS_PER_LEG; ++j)
    tau_joint[j] = b->motor[j].tau_out * b->motor[j].p.sign * b->motor[j].p.output_ratio;
}

void legboard_get_status(const legboard* b, legboard_status* out) {
  int j;
  *out = b->st;
  for (j = 0; j < MC_MOTORS_PER_LEG; ++j) {
    const legboard_motor* m = &b->motor[j];
    out->mode[j] = m->fsm.mode;
    out->fault[j] = m->fault;
    out->winding_C[j] = m->thermal.winding_C;
    out->torque_limit_joint_Nm[j] = torque_limit_out(m) * m->p.output_ratio;
    out->tau_joint_Nm[j] = m->tau_out * m->p.sign * m->p.output_ratio;
  }
}

const mc_ranges* legboard_motor_ranges(const legboard* b, int motor) {
  if (motor < 0) motor = 0;
  if (motor >= MC_MOTORS_PER_LEG) motor = MC_MOTORS_PER_LEG - 1;
  return &b->motor[motor].p.ranges;
}
