// C API shim of the whole controller (lib/include/cheetahrpc/controller.h): the library's safety layer
// (control/safety_core.h) around the locomotion controller, built as cheetah-run and cheetah-ctrl build it.
// The tick path (set_command, step, get_status) allocates nothing and throws nothing: inputs are checked by
// hand and messages copied into reserved buffers.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "capi/capi_convert.h"
#include "capi/capi_util.h"
#include "cheetahrpc/controller.h"
#include "config/data_files.h"
#include "control/controller_config.h"
#include "control/locomotion_controller.h"
#include "control/rpc_scheduler.h"
#include "control/safety_core.h"
#include "gait/gait_table.h"
#include "heuristics/heuristic_params.h"
#include "rpc/rpc_config.h"

namespace control = cheetah::control;

static_assert(CHEETAH_MODE_PASSIVE == static_cast<int>(control::Mode::kPassive) &&
                  CHEETAH_MODE_STAND_UP == static_cast<int>(control::Mode::kStandUp) &&
                  CHEETAH_MODE_STAND == static_cast<int>(control::Mode::kStand) &&
                  CHEETAH_MODE_LOCOMOTION == static_cast<int>(control::Mode::kLocomotion) &&
                  CHEETAH_MODE_DAMPING == static_cast<int>(control::Mode::kDamping),
              "cheetah_mode mirrors control::Mode");
static_assert(CHEETAH_NUM_JOINTS_MAX >= 12, "joint capacity");
static_assert(static_cast<uint32_t>(control::kHoldLegSilent) == 1u && static_cast<uint32_t>(control::kHoldImuSilent) == 2u,
              "safety_holds bits as documented");

namespace {

constexpr int kLegs = 4;                 // the locomotion controller's legs (it refuses other models)
constexpr std::size_t kErrorCapacity = 512;  // last_error is reserved to this: the tick path never grows it

}  // namespace

struct cheetah_controller : cheetah::capi::HandleBase {
  cheetah::RobotModel model;
  control::ControllerConfig ccfg;
  cheetah::rpc::RpcConfig rcfg;
  cheetah::HeuristicParams hp;
  std::unique_ptr<control::SafeController> safe;
  control::FreshnessTracker freshness;
  control::OperatorInput op;   // the command in force
  cheetah_command command{};   // the same, as the caller gave it
  double t_last = -1.0;        // the last stepped sensor time
};

namespace {

using cheetah::capi::require;
using cheetah::capi::require_not_null;
using cheetah::capi::StatusError;

// ---- file lookup (creation only): the library's one search path (config/data_files.h) ----

bool readable(const std::string& p) { return std::ifstream(p).good(); }

void require_file(const std::string& path, const char* what) {
  require(readable(path), CHEETAH_ERR_FILE, std::string(what) + ": cannot open '" + path + "'");
}

void check_options(const cheetah_controller_options& o) {
  require(o.solver_mode == CHEETAH_SOLVER_THREADED || o.solver_mode == CHEETAH_SOLVER_SIMULATED_LATENCY,
          CHEETAH_ERR_INVALID_ARGUMENT, "options.solver_mode must be CHEETAH_SOLVER_THREADED or _SIMULATED_LATENCY");
  const double* v[5] = {&o.forced_latency_s, &o.solve_rate_hz, &o.model_scale, &o.leg_silent_s, &o.imu_timeout_s};
  const char* names[5] = {"forced_latency_s", "solve_rate_hz", "model_scale", "leg_silent_s", "imu_timeout_s"};
  for (int i = 0; i < 5; ++i)
    if (!std::isfinite(*v[i])) throw StatusError(CHEETAH_ERR_NOT_FINITE, std::string("options.") + names[i] + " is not finite");
  require(o.forced_latency_s <= 1.0, CHEETAH_ERR_INVALID_ARGUMENT, "options.forced_latency_s must be <= 1 s");
  require(o.solve_rate_hz >= 0.0 && o.solve_rate_hz <= 1000.0, CHEETAH_ERR_INVALID_ARGUMENT,
          "options.solve_rate_hz must be in [0, 1000]");
  require(o.model_scale >= 0.01 && o.model_scale <= 10.0, CHEETAH_ERR_INVALID_ARGUMENT,
          "options.model_scale must be in [0.01, 10]");
  require(o.leg_silent_s > 0.0 && o.leg_silent_s <= 0.05, CHEETAH_ERR_INVALID_ARGUMENT,
          "options.leg_silent_s must be in (0, 0.05] s");
  require(o.imu_timeout_s > 0.0 && o.imu_timeout_s <= 1.0, CHEETAH_ERR_INVALID_ARGUMENT,
          "options.imu_timeout_s must be in (0, 1] s");
}

// ---- the tick path: no allocation, no exception ----

void set_error(cheetah_controller* h, const char* msg) {
  if (h->last_error.capacity() < kErrorCapacity) return;  // never reallocate here (reserved at creation)
  h->last_error.assign(msg, std::min(std::strlen(msg), kErrorCapacity - 1));
}

void copy_bounded(char* dst, std::size_t cap, const char* src) {
  const std::size_t n = src ? strnlen(src, cap - 1) : 0;
  if (n) std::memcpy(dst, src, n);
  dst[n] = '\0';
}

bool finite_n(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

void write_damping(const cheetah_controller* h, cheetah_joint_commands* out) {
  std::memset(out, 0, sizeof *out);
  out->num_joints = 3 * kLegs;
  for (int j = 0; j < 3 * kLegs; ++j) out->kd[j] = h->ccfg.damping_kd;
}

void write_commands(const control::JointCommands& jc, cheetah_joint_commands* out) {
  std::memset(out, 0, sizeof *out);
  out->num_joints = 3 * kLegs;
  for (int j = 0; j < 3 * kLegs; ++j) {
    out->q_des[j] = jc.q_des[j];
    out->qd_des[j] = jc.qd_des[j];
    out->kp[j] = jc.kp[j];
    out->kd[j] = jc.kd[j];
    out->tau_ff[j] = jc.tau_ff[j];
  }
}

// The one place that reads the controller's telemetry (its shape may change; the C struct does not).
void fill_status(control::SafeController& safe, cheetah_controller_status* out) {
  std::memset(out, 0, sizeof *out);
  control::LocomotionController& c = safe.controller();
  const control::ControllerTelemetry& tel = c.telemetry();
  out->mode = static_cast<int>(tel.mode);
  out->gait = tel.gait == cheetah::GaitId::kCustom ? -1 : static_cast<int>(tel.gait);  // Table 6.1 index
  out->fallback = tel.fallback ? 1 : 0;
  out->recovering = tel.recovering ? 1 : 0;
  out->tracking = tel.tracking ? 1 : 0;
  out->new_plan = tel.new_plan ? 1 : 0;
  out->safety_holds = safe.holds();
  out->v_cmd_B[0] = tel.v_cmd_B.x();
  out->v_cmd_B[1] = tel.v_cmd_B.y();
  out->yaw_rate_cmd = tel.yaw_rate_cmd;
  out->num_legs = kLegs;
  for (int i = 0; i < kLegs; ++i) {
    out->scheduled_stance[i] = tel.scheduled_stance[i] ? 1 : 0;
    for (int k = 0; k < 3; ++k) {
      out->f_W[i][k] = tel.leg[i].f_W[k];
      out->footstep_W[i][k] = tel.leg[i].footstep_W[k];
    }
  }
  out->ticks = tel.ticks;
  out->fallback_ticks = tel.fallback_ticks;
  out->nonfinite_inputs = tel.nonfinite_inputs + safe.bad_orientation_inputs();
  out->nonfinite_outputs = safe.nonfinite_outputs();
  out->stale_leg_events = tel.stale_leg_events;
  const control::RpcSchedulerStats st = c.rpc().stats();
  out->plans = st.solves;
  out->solve_failures = st.failures;
  out->last_solve_time_s = st.last_solve_time_s;
  copy_bounded(out->message, sizeof out->message, safe.event()[0] ? safe.event() : tel.message);
}

// The command as the controller takes it; the message of the first problem, or nullptr.
const char* to_operator_input(const cheetah_command& c, control::OperatorInput* op, cheetah_status* why) {
  *why = CHEETAH_ERR_NOT_FINITE;
  if (!finite_n(c.v_des_B, 2)) return "command.v_des_B is not finite";
  if (!std::isfinite(c.yaw_rate_des)) return "command.yaw_rate_des is not finite";
  if (!std::isfinite(c.body_height)) return "command.body_height is not finite";
  *why = CHEETAH_ERR_INVALID_ARGUMENT;
  if (c.body_height < 0.0 || c.body_height > 2.0) return "command.body_height must be in [0, 2] m (0: nominal)";
  const auto& gaits = cheetah::standard_gaits();
  if (c.gait < -1 || c.gait >= static_cast<int>(gaits.size()))
    return "command.gait must be -1 (trot) or an index from cheetah_rpc_gait_index";
  if (c.mode < CHEETAH_MODE_PASSIVE || c.mode > CHEETAH_MODE_DAMPING) return "command.mode is not a cheetah_mode";
  if (c.estop != 0 && c.estop != 1) return "command.estop must be 0 or 1";
  op->v_des_B = Eigen::Vector2d(c.v_des_B[0], c.v_des_B[1]);
  op->yaw_rate_des = c.yaw_rate_des;
  op->body_height = c.body_height;
  op->gait = c.gait < 0 ? nullptr : &gaits[static_cast<std::size_t>(c.gait)];
  op->mode = static_cast<control::Mode>(c.mode);
  op->estop = c.estop != 0;
  return nullptr;
}

}  // namespace

extern "C" {

CHEETAH_API cheetah_status cheetah_controller_options_default(cheetah_controller_options* out) {
  if (!out) return CHEETAH_ERR_NULL_ARGUMENT;
  std::memset(out, 0, sizeof *out);
  out->robot_file = nullptr;
  out->controller_file = nullptr;
  out->solver_mode = CHEETAH_SOLVER_THREADED;
  out->forced_latency_s = -1.0;
  out->solve_rate_hz = 0.0;
  out->model_scale = 1.0;
  const control::SafetyOptions s;
  out->leg_silent_s = s.leg_silent_s;
  out->imu_timeout_s = s.imu_timeout_s;
  out->heuristics = nullptr;
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_sensors_default(cheetah_sensors* out) {
  if (!out) return CHEETAH_ERR_NULL_ARGUMENT;
  std::memset(out, 0, sizeof *out);
  out->accel_B[2] = 9.81;
  out->quat_WB[0] = 1.0;
  out->imu_valid = 1;
  out->num_legs = kLegs;
  for (int i = 0; i < kLegs; ++i) out->leg_valid[i] = 1;
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_command_default(cheetah_command* out) {
  if (!out) return CHEETAH_ERR_NULL_ARGUMENT;
  std::memset(out, 0, sizeof *out);
  out->gait = -1;
  out->mode = CHEETAH_MODE_PASSIVE;
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_controller_create_ex(const cheetah_controller_options* options,
                                                        cheetah_controller** out, char* err, size_t errlen) {
  if (out) *out = nullptr;
  return cheetah::capi::create_guarded(err, errlen, [&] {
    require_not_null(out, "out");
    cheetah_controller_options o;
    cheetah_controller_options_default(&o);
    if (options) o = *options;
    check_options(o);
    const std::string robot_file =
        o.robot_file ? std::string(o.robot_file) : cheetah::config::find_data_file("robots", "mini_cheetah");
    require_file(robot_file, "robot file");
    auto h = std::make_unique<cheetah_controller>();
    h->last_error.reserve(kErrorCapacity);
    h->model = cheetah::load_robot_model(robot_file);
    require(h->model.num_legs() == kLegs, CHEETAH_ERR_INVALID_ARGUMENT,
            robot_file + ": the locomotion controller needs four legs, the robot has " +
                std::to_string(h->model.num_legs()));
    const std::string ctrl_file = o.controller_file ? std::string(o.controller_file)
                                                    : cheetah::config::find_data_file("controller", h->model.name);
    require_file(ctrl_file, "controller file");
    // The controller file's references are resolved by its loader, relative to the controller file.
    h->ccfg = control::load_controller_config(ctrl_file);
    const std::string& rpc_file = h->ccfg.rpc_config;
    const std::string& heur_file = h->ccfg.heuristics;
    h->rcfg = cheetah::rpc::load_rpc_config(rpc_file);
    h->hp = cheetah::load_heuristic_params(heur_file);
    cheetah::capi::apply_heuristics_option(o.heuristics, &h->hp);

    // As cheetah-run (apps/run/experiment.cpp) and cheetah-ctrl build it.
    std::unique_ptr<control::RpcScheduler> sched;
    if (o.solver_mode == CHEETAH_SOLVER_SIMULATED_LATENCY) {
      sched = control::make_simulated_latency_scheduler(h->model, h->rcfg, h->hp, o.forced_latency_s,
                                                        o.solve_rate_hz, o.model_scale);
    } else {
      sched = std::make_unique<control::ThreadedRpcScheduler>(
          control::make_rpc_solver(h->model, h->rcfg, h->hp, /*start_thread=*/true, o.model_scale));
    }
    h->safe = std::make_unique<control::SafeController>(h->model, h->ccfg, h->rcfg, std::move(sched),
                                                        control::SafetyOptions{o.leg_silent_s, o.imu_timeout_s});
    cheetah_command_default(&h->command);
    *out = h.release();
    return CHEETAH_OK;
  });
}

CHEETAH_API cheetah_status cheetah_controller_create(const cheetah_controller_options* options,
                                                     cheetah_controller** out) {
  return cheetah_controller_create_ex(options, out, nullptr, 0);
}

CHEETAH_API void cheetah_controller_destroy(cheetah_controller* controller) { delete controller; }

CHEETAH_API const char* cheetah_controller_last_error(const cheetah_controller* controller) {
  return controller ? controller->last_error.c_str() : "controller is NULL";
}

CHEETAH_API cheetah_status cheetah_controller_set_command(cheetah_controller* h, const cheetah_command* command) {
  if (!h) return CHEETAH_ERR_NULL_ARGUMENT;
  if (!command) {
    set_error(h, "command is NULL");
    return CHEETAH_ERR_NULL_ARGUMENT;
  }
  control::OperatorInput op;
  cheetah_status why = CHEETAH_OK;
  if (const char* problem = to_operator_input(*command, &op, &why)) {
    set_error(h, problem);
    return why;
  }
  h->op = op;
  h->command = *command;
  h->last_error.clear();
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_controller_set_mode(cheetah_controller* h, int mode) {
  if (!h) return CHEETAH_ERR_NULL_ARGUMENT;
  cheetah_command c = h->command;
  c.mode = mode;
  return cheetah_controller_set_command(h, &c);
}

CHEETAH_API cheetah_status cheetah_controller_step(cheetah_controller* h, const cheetah_sensors* s,
                                                   cheetah_joint_commands* out) {
  if (!h || !out) return CHEETAH_ERR_NULL_ARGUMENT;
  try {
    if (!s) {
      write_damping(h, out);
      set_error(h, "sensors is NULL: damping");
      return CHEETAH_ERR_NULL_ARGUMENT;
    }
    if (s->num_legs != kLegs) {
      write_damping(h, out);
      set_error(h, "sensors.num_legs does not match the robot (4): damping");
      return CHEETAH_ERR_INVALID_ARGUMENT;
    }
    control::SensorInput in;
    in.t = s->t;
    in.accel_B = Eigen::Vector3d(s->accel_B[0], s->accel_B[1], s->accel_B[2]);
    in.gyro_B = Eigen::Vector3d(s->gyro_B[0], s->gyro_B[1], s->gyro_B[2]);
    in.quat_WB = Eigen::Quaterniond(s->quat_WB[0], s->quat_WB[1], s->quat_WB[2], s->quat_WB[3]);
    std::array<bool, 4> leg_fresh{};
    for (int j = 0; j < 3 * kLegs; ++j) {
      in.q[j] = s->q[j];
      in.qd[j] = s->qd[j];
      in.tau[j] = s->tau[j];
    }
    for (int i = 0; i < kLegs; ++i) in.leg_valid[i] = leg_fresh[i] = s->leg_valid[i] != 0;
    const bool t_ok = std::isfinite(s->t) && s->t >= h->t_last;
    const char* problem = nullptr;
    cheetah_status status = CHEETAH_OK;
    if (!std::isfinite(s->t)) problem = "sensors.t is not finite: damping";
    else if (!t_ok) problem = "sensors.t went back in time: damping";
    else if (!finite_n(s->accel_B, 3) || !finite_n(s->gyro_B, 3)) problem = "sensors: IMU rate or force not finite: damping";
    else if (!finite_n(s->quat_WB, 4)) problem = "sensors.quat_WB is not finite: damping";
    else if (!finite_n(s->q, 12) || !finite_n(s->qd, 12) || !finite_n(s->tau, 12))
      problem = "sensors: joint data not finite: damping";
    if (problem) status = t_ok || !std::isfinite(s->t) ? CHEETAH_ERR_NOT_FINITE : CHEETAH_ERR_INVALID_ARGUMENT;
    // The freshness clock only moves with usable times (a NaN time would poison it).
    const control::SensorFreshness& fresh =
        t_ok ? h->freshness.update(s->t, s->imu_valid != 0, leg_fresh) : h->freshness.freshness();
    if (t_ok) h->t_last = s->t;
    control::JointCommands jc;
    const bool ok = h->safe->step(in, fresh, h->op, &jc);  // bad input: the controller's damping
    write_commands(jc, out);
    if (!ok && !problem) {  // e.g. an orientation that is not a unit quaternion
      problem = "sensors.quat_WB is not a unit quaternion: damping";
      status = CHEETAH_ERR_INVALID_ARGUMENT;
    }
    if (problem) {
      set_error(h, problem);
      return status;
    }
    h->last_error.clear();
    return CHEETAH_OK;
  } catch (...) {  // nothing in the tick throws; never let anything cross the C boundary
    write_damping(h, out);
    set_error(h, "internal error in the tick: damping");
    return CHEETAH_ERR_INTERNAL;
  }
}

CHEETAH_API cheetah_status cheetah_controller_get_status(cheetah_controller* h, cheetah_controller_status* out) {
  if (!h || !out) return CHEETAH_ERR_NULL_ARGUMENT;
  fill_status(*h->safe, out);
  h->last_error.clear();  // a successful call clears the message, as everywhere in the API
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_controller_get_adaptation(cheetah_controller* h,
                                                             cheetah_controller_adaptation* out) {
  if (!h || !out) return CHEETAH_ERR_NULL_ARGUMENT;
  const control::AdaptedValues& a = h->safe->controller().telemetry().adaptation;
  std::memset(out, 0, sizeof *out);
  out->pitch = a.pitch ? 1 : 0;
  out->stepping = a.stepping ? 1 : 0;
  out->pitch_a1 = a.pitch_a1;
  out->pitch_a0 = a.pitch_a0;
  for (int j = 0; j < 2; ++j) {
    out->step_a1[j] = a.step_a1[j];
    out->step_a0[j] = a.step_a0[j];
  }
  out->cycles = a.cycles;
  h->last_error.clear();
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_controller_get_estimate(cheetah_controller* h, struct cheetah_estimate* out) {
  if (!h || !out) return CHEETAH_ERR_NULL_ARGUMENT;
  cheetah::capi::estimate_to_c(h->safe->controller().estimate(), out);
  h->last_error.clear();
  return CHEETAH_OK;
}

CHEETAH_API cheetah_status cheetah_controller_get_plan(cheetah_controller* h, cheetah_rpc_plan* out) {
  if (!h || !out) return CHEETAH_ERR_NULL_ARGUMENT;
  const cheetah::rpc::RpcPlan* p = h->safe->controller().telemetry().plan;
  if (!p) {
    set_error(h, "no plan yet");
    return CHEETAH_ERR_NOT_READY;
  }
  cheetah::capi::plan_to_c(*p, out);
  h->last_error.clear();
  return CHEETAH_OK;
}

}  // extern "C"
