#include "control/locomotion_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "heuristics/heuristics.h"

namespace cheetah::control {
namespace h = cheetah::heuristics;
namespace {

constexpr int kLegs = 4;

template <class T>
T clamp(T v, T lo, T hi) {
  return std::min(hi, std::max(lo, v));
}

bool all_finite(const SensorInput& in) {
  if (!std::isfinite(in.t) || !in.accel_B.allFinite() || !in.gyro_B.allFinite() || !in.quat_WB.coeffs().allFinite())
    return false;
  for (int j = 0; j < 12; ++j)
    if (!std::isfinite(in.q[j]) || !std::isfinite(in.qd[j]) || !std::isfinite(in.tau[j])) return false;
  return true;
}

// Cubic Bezier blend s in [0, 1] -> position fraction and its derivative (zero velocity at both ends).
void bezier_blend(double s, double* b, double* db) {
  s = clamp(s, 0.0, 1.0);
  *b = s * s * (3.0 - 2.0 * s);
  *db = 6.0 * s * (1.0 - s);
}

LegControllerParams leg_params(const ControllerConfig& c) {
  LegControllerParams p;
  p.omega_swing = c.swing_omega;
  p.zeta_swing = c.swing_zeta;
  p.kp_joint_swing = c.swing_kp;
  p.kd_joint_swing = c.swing_kd;
  p.kd_joint_stance = c.stance_kd;
  p.kd_safe = c.damping_kd;
  return p;
}

GaitSchedulerParams gait_params(const ControllerConfig& c) {
  GaitSchedulerParams p;
  p.alpha_max_rad = c.alpha_max_rad;
  p.period_min_s = c.period_min_s;
  return p;
}

const char* mode_message(Mode m) {
  switch (m) {
    case Mode::kPassive: return "mode passive";
    case Mode::kStandUp: return "mode stand_up";
    case Mode::kStand: return "mode stand";
    case Mode::kLocomotion: return "mode locomotion";
    case Mode::kDamping: return "mode damping";
  }
  return "mode unknown";
}

}  // namespace

const char* mode_name(Mode m) {
  switch (m) {
    case Mode::kPassive: return "passive";
    case Mode::kStandUp: return "stand_up";
    case Mode::kStand: return "stand";
    case Mode::kLocomotion: return "locomotion";
    case Mode::kDamping: return "damping";
  }
  return "unknown";
}

LocomotionController::LocomotionController(const RobotModel& model, const ControllerConfig& config,
                                           const rpc::RpcConfig& rpc_config,
                                           std::unique_ptr<RpcScheduler> scheduler)
    : model_(model),
      cfg_(config),
      plan_(std::move(scheduler), rpc_config, config.tracking),
      estimator_(model, config.estimator),
      gait_(kLegs, gait_params(config)),
      switch_policy_(rpc_config),
      references_(model_, cfg_),
      legs_(model, leg_params(config)),
      adaptation_(config.adaptation, plan_.context().heuristics) {
  if (model.num_legs() != kLegs) throw std::invalid_argument("the locomotion controller needs a four-legged model");
  const HeuristicSet& on = plan_.context().heuristics.enabled;
  if (config.adaptation.pitch && !on.has(Heuristic::kOrientationCompensation))
    throw std::invalid_argument("adaptation 'pitch' learns orientation_compensation, which is off");
  if (config.adaptation.stepping && !on.has(Heuristic::kTranslationalStepping))
    throw std::invalid_argument("adaptation 'stepping' learns translational_stepping, which is off");
  for (int i = 0; i < kLegs; ++i) {
    for (int j = 0; j < 3; ++j) q_stand_[3 * i + j] = model.legs[i].q_stand[j];
    hips_xy_[2 * i] = model.legs[i].hip_B.x();
    hips_xy_[2 * i + 1] = model.legs[i].hip_B.y();
  }
  stand_gait_ = &standard_gait(GaitId::kStand);
  trot_gait_ = &standard_gait(GaitId::kTrot);
  current_gait_ = stand_gait_;
  gait_.set_gait(*stand_gait_);
  height_des_ = model.nominal_body_height;
  publish_telemetry();
}

// The solver goes first: a solve still in flight may read a request whose gait came from the switch policy.
LocomotionController::~LocomotionController() { plan_.stop(); }

rpc::StateVec LocomotionController::state_vector() const {
  const StateEstimate& e = estimator_.estimate();
  rpc::StateVec x;
  x.segment<3>(0) = e.p_W;
  x.segment<3>(3) = e.rpy;
  x.segment<3>(6) = e.v_W;
  // The NLP's angular rates live in the heading frame (thesis 3.6: I^-1 Rz(psi)^T sum r x f).
  const Eigen::Matrix3d Rz = h::rotation_yaw(e.rpy.z());
  x.segment<3>(9) = Rz.transpose() * (e.R_WB * e.omega_B);
  return x;
}

// The NLP's feet are contact points on the ground; the estimate tracks the foot sphere centres.
Eigen::Vector3d LocomotionController::contact_point_W(int i) const {
  return estimator_.estimate().foot_W[i] - Eigen::Vector3d(0, 0, model_.legs[i].foot_radius);
}

void LocomotionController::enter(Mode m, const SensorInput& in, const char* reason) {
  if (reason) message_ = reason;
  if (m == mode_) return;
  mode_ = m;
  t_mode_ = in.t;
  hold_set_ = false;  // a new mode anchors the position hold where it begins
  q_mode_start_ = in.q;
  airborne_seen_ = false;
  low_g_since_ = -1.0;
  if (!reason) message_ = mode_message(m);  // a reason ("tilt beyond the limit: damping") names the mode too
  if (m == Mode::kStand || m == Mode::kLocomotion) {
    plan_.reset();
    switch_policy_.reset();
    references_.reset();
  }
}

void LocomotionController::passive(JointCommands* out) const { *out = JointCommands{}; }

void LocomotionController::damping(JointCommands* out) const {
  *out = JointCommands{};
  for (int j = 0; j < 12; ++j) out->kd[j] = cfg_.damping_kd;
}

void LocomotionController::stand_up(const SensorInput& in, JointCommands* out) {
  const double s = clamp((in.t - t_mode_) / cfg_.stand_up_time_s, 0.0, 1.0);
  double b, db;
  bezier_blend(s, &b, &db);
  *out = JointCommands{};
  for (int j = 0; j < 12; ++j) {
    out->q_des[j] = q_mode_start_[j] + b * (q_stand_[j] - q_mode_start_[j]);
    out->qd_des[j] = db / cfg_.stand_up_time_s * (q_stand_[j] - q_mode_start_[j]);
    out->kp[j] = cfg_.stand_up_kp;
    out->kd[j] = cfg_.stand_up_kd;
  }
  // Gravity: a share of the weight through the stance Jacobians, growing with the blend.
  const Eigen::Vector3d f_W(0, 0, model_.mass * plan_.context().physics.gravity / kLegs * b);
  const Eigen::Matrix3d& R = estimator_.estimate().R_WB;
  for (int i = 0; i < kLegs; ++i) {
    const Eigen::Vector3d q(in.q[3 * i], in.q[3 * i + 1], in.q[3 * i + 2]);
    const Eigen::Vector3d tau = foot_jacobian(model_.legs[i], q).transpose() * (-(R.transpose() * f_W));
    for (int j = 0; j < 3; ++j) out->tau_ff[3 * i + j] = tau[j];
  }
}

void LocomotionController::ramp_command(const OperatorInput& cmd, double dt) {
  Eigen::Vector2d target = cmd.v_des_B.allFinite() ? cmd.v_des_B : Eigen::Vector2d::Zero();
  if (target.norm() > cfg_.max_speed_mps) target *= cfg_.max_speed_mps / target.norm();
  double w = std::isfinite(cmd.yaw_rate_des) ? clamp(cmd.yaw_rate_des, -cfg_.max_yaw_rate_rps, cfg_.max_yaw_rate_rps) : 0.0;
  if (mode_ != Mode::kLocomotion) {
    target.setZero();
    w = 0.0;
  }
  const Eigen::Vector2d dv = target - v_cmd_B_;
  const double max_dv = cfg_.max_accel_mps2 * dt;
  v_cmd_B_ += dv.norm() > max_dv ? Eigen::Vector2d(dv * (max_dv / dv.norm())) : dv;
  yaw_rate_cmd_ += clamp(w - yaw_rate_cmd_, -cfg_.max_yaw_accel_rps2 * dt, cfg_.max_yaw_accel_rps2 * dt);
}

// Position hold (standing, a recovery, trotting in place): the anchor is where the robot was when the command
// last went to zero, dragged along when the body is more than hold_radius from it and creeping after it with
// hold_leak (a push moves the robot for good; a shaking ground does not walk it away).
void LocomotionController::update_position_hold(const StateEstimate& est, double dt, rpc::RpcCommand* rcmd) {
  const Eigen::Vector2d p = est.p_W.head<2>();
  const bool at_rest_cmd = v_cmd_B_.squaredNorm() == 0.0 && yaw_rate_cmd_ == 0.0;
  if (!at_rest_cmd || !hold_set_) {
    p_hold_W_ = p;
    hold_set_ = at_rest_cmd;
  }
  if (cfg_.hold_leak_s > 0.0) p_hold_W_ += (p - p_hold_W_) * std::min(1.0, dt / cfg_.hold_leak_s);
  const Eigen::Vector2d off = p - p_hold_W_;
  const double dist = off.norm();
  if (dist > cfg_.hold_radius_m && dist > 0.0) p_hold_W_ = p - off * (cfg_.hold_radius_m / dist);
  // Not while the body moves fast (a push): the catching steps go where the CoM is going, not back.  The
  // speed is low-passed (0.2 s) so that a shaking ground's oscillation (±0.25 m/s at 2 Hz) does not count.
  hold_speed_W_ += (est.v_W.head<2>() - hold_speed_W_) * (dt / (0.2 + dt));
  rcmd->hold_position = cfg_.hold_radius_m > 0.0 && at_rest_cmd && hold_speed_W_.norm() < cfg_.hold_max_speed_mps;
  rcmd->p_hold_W = p_hold_W_;
}

// (2.27) for the ramped command: the gait's own period at low speed, shorter as the feet's speed under the hips
// grows, never below period_min; the swing time is the gait's nominal one.
void LocomotionController::adapt_period() {
  if (!cfg_.period_adaptation || current_gait_->is_static()) return;
  const double nominal = current_gait_->period_s;
  const double swing = (1.0 - current_gait_->switching_phase) * nominal;
  const double v[2] = {v_cmd_B_.x(), v_cmd_B_.y()};
  const double T = std::min(nominal, gait_.adapted_period(height_des_, v, yaw_rate_cmd_, hips_xy_.data(), swing));
  if (std::abs(T - gait_.period_s()) > 1e-12) gait_.set_period(T, false);
}

// The stance time in force over the gait's own (1 unless the period is adapted): what the stepping heuristic's
// a1 is scaled by.
double LocomotionController::step_scale() const {
  return current_gait_->is_static() ? 1.0 : gait_.period_s() / current_gait_->period_s;
}

// The gait in force: the operator's (or stand), overridden by push recovery while standing.
const GaitDef* LocomotionController::select_gait(const OperatorInput& cmd, const rpc::StateVec& x, double t) {
  const GaitDef* wanted = mode_ == Mode::kStand ? stand_gait_ : (cmd.gait ? cmd.gait : trot_gait_);
  const GaitDef* gait = switch_policy_.update(wanted, x, t);
  recovering_ = switch_policy_.recovering();
  if (gait != current_gait_) {
    gait_.set_gait(*gait);
    current_gait_ = gait;
  }
  return current_gait_;
}

rpc::RpcCommand LocomotionController::rpc_command(const StateEstimate& est, double dt) {
  rpc::RpcCommand rcmd;
  rcmd.v_des_B = Eigen::Vector3d(v_cmd_B_.x(), v_cmd_B_.y(), 0.0);
  rcmd.yaw_rate_des = yaw_rate_cmd_;
  rcmd.height_des = height_des_;
  update_position_hold(est, dt, &rcmd);
  return rcmd;
}

// Stage 4: the leg controller turns each leg's reference into joint commands.
void LocomotionController::drive_legs(const SensorInput& in, JointCommands* out) {
  const StateEstimate& est = estimator_.estimate();
  const Eigen::Matrix3d& R = est.R_WB;
  for (int i = 0; i < kLegs; ++i) {
    const LegParams& leg = model_.legs[i];
    const Eigen::Vector3d q(in.q[3 * i], in.q[3 * i + 1], in.q[3 * i + 2]);
    const Eigen::Vector3d qd(in.qd[3 * i], in.qd[3 * i + 1], in.qd[3 * i + 2]);
    const LegReference ref = references_.reference(i, contacts_, plan_.target(i), gait_.leg(i), est, q);
    cheetah::LegCommand lc;
    legs_.update_leg(i, ref, q, qd, R, &lc);  // a fault yields its passive command; finalize() checks again
    for (int j = 0; j < 3; ++j) {
      const JointCommand& c = lc.joint[j];
      out->q_des[3 * i + j] = c.q_des;
      out->qd_des[3 * i + j] = clamp(c.qd_des, -leg.qd_max[j], leg.qd_max[j]);
      out->kp[3 * i + j] = c.kp;
      out->kd[3 * i + j] = c.kd;
      out->tau_ff[3 * i + j] = c.tau_ff;
    }
  }
}

void LocomotionController::balance(const SensorInput& in, const OperatorInput& cmd, double dt, JointCommands* out) {
  const StateEstimate& est = estimator_.estimate();
  const rpc::StateVec x = state_vector();
  // The gait as it runs: its definition at the scheduler's period (2.27 adapts it), so the plan predicts the
  // contacts the legs will make.
  gait_in_force_ = *select_gait(cmd, x, in.t);
  if (!gait_in_force_.is_static()) gait_in_force_.period_s = gait_.period_s();
  const GaitDef* gait = &gait_in_force_;
  rpc::RpcCommand rcmd = rpc_command(est, dt);
  // The stepping heuristic's a1 was set for the gait's own stance time: it follows the stance in force.
  rcmd.step_scale = step_scale();
  // The learned heuristic parameters (thesis 4.34) in place of the file's, for the laws that run.
  const AdaptedValues& learned = adaptation_.values();
  if (learned.pitch) {
    rcmd.learned.pitch = true;
    rcmd.learned.pitch_a1 = learned.pitch_a1;
    rcmd.learned.pitch_a0 = learned.pitch_a0;
  }
  if (learned.stepping) {
    rcmd.learned.stepping = true;
    rcmd.learned.step_a1 = learned.step_a1;
    rcmd.learned.step_a0 = learned.step_a0;
  }

  // 1. Contacts.
  std::array<bool, kLegs> scheduled{};
  for (int i = 0; i < kLegs; ++i) scheduled[i] = gait_.in_stance(i);
  contact_stage_.update(kLegs, scheduled.data(), est, dt, &contacts_);

  // 2. The plan: request, poll, fallback, filter, tracking.
  for (int i = 0; i < kLegs; ++i) p_contact_W_[i] = contact_point_W(i);
  PlanStageInput pin;
  pin.t = in.t;
  pin.x = x;
  pin.gait = gait;
  pin.schedule = &gait_;
  pin.command = rcmd;
  pin.contacts = &contacts_;
  pin.p_contact_W = p_contact_W_.data();
  plan_.step(pin, &plan_out_);

  // 3 and 4. References and legs.
  drive_legs(in, out);

  fallback_ = false;
  for (int i = 0; i < kLegs; ++i)
    if (contacts_.stance[i] && plan_.target(i).source != PlanSource::kRpc) fallback_ = true;
  if (fallback_) ++fallback_ticks_;
}

// The adaptation laws see every tick: whole gait cycles of locomotion in a stepping gait count, anything else
// drops the cycle in progress.  What they learn reaches the next RPC commands (balance()).
void LocomotionController::update_adaptation(const SensorInput& in) {
  const bool balancing = mode_ == Mode::kStand || mode_ == Mode::kLocomotion;
  AdaptationInput a;
  a.cycling = mode_ == Mode::kLocomotion && !current_gait_->is_static() && !recovering_;
  a.gait_id = static_cast<int>(current_gait_->id);
  a.overall_phase = gait_.overall_phase();
  const StateEstimate& est = estimator_.estimate();
  a.pitch_est = est.rpy.y();
  a.yaw_est = est.rpy.z();
  a.v_cmd_H = v_cmd_B_;
  a.step_scale = step_scale();
  std::array<Eigen::Vector3d, kLegs> footstep_W, foot_W;
  for (int i = 0; i < kLegs; ++i) {
    footstep_W[i] = plan_.target(i).footstep_W;
    const Eigen::Vector3d q(in.q[3 * i], in.q[3 * i + 1], in.q[3 * i + 2]);
    foot_W[i] = est.p_W + est.R_WB * foot_position_body(model_.legs[i], q);
  }
  a.num_legs = balancing ? kLegs : 0;
  a.scheduled = contacts_.scheduled.data();
  a.footstep_W = footstep_W.data();
  a.p_foot_W = foot_W.data();
  adaptation_.update(a);
}

void LocomotionController::finalize(const SensorInput& in, JointCommands* out) {
  for (int i = 0; i < kLegs; ++i) {
    const LegParams& leg = model_.legs[i];
    for (int j = 0; j < 3; ++j) {
      const int k = 3 * i + j;
      double* v[5] = {&out->q_des[k], &out->qd_des[k], &out->kp[k], &out->kd[k], &out->tau_ff[k]};
      bool bad = false;
      for (double* p : v) bad |= !std::isfinite(*p);
      if (bad) {  // never a NaN command: this joint goes to damping
        out->q_des[k] = in.q[k];
        out->qd_des[k] = 0.0;
        out->kp[k] = 0.0;
        out->kd[k] = cfg_.damping_kd;
        out->tau_ff[k] = 0.0;
      }
      out->q_des[k] = clamp(out->q_des[k], leg.q_min[j], leg.q_max[j]);
      out->tau_ff[k] = clamp(out->tau_ff[k], -leg.tau_max[j], leg.tau_max[j]);
      out->kp[k] = std::max(0.0, out->kp[k]);
      out->kd[k] = std::max(0.0, out->kd[k]);
    }
  }
}

void LocomotionController::publish_telemetry() {
  tel_.mode = mode_;
  tel_.gait = current_gait_->id;
  tel_.fallback = fallback_;
  tel_.recovering = recovering_;
  tel_.tracking = plan_out_.tracking;
  tel_.v_cmd_B = v_cmd_B_;
  tel_.yaw_rate_cmd = yaw_rate_cmd_;
  for (int i = 0; i < kLegs; ++i) {
    tel_.leg[i] = plan_.target(i);
    tel_.scheduled_stance[i] = contact_stage_.was_scheduled(i);
  }
  tel_.adaptation = adaptation_.values();
  for (int i = 0; i < kLegs; ++i) tel_.touchdown[i] = adaptation_.touchdown(i);
  tel_.plan = plan_out_.plan;
  tel_.new_plan = plan_out_.new_plan;
  tel_.ticks = ticks_;
  tel_.fallback_ticks = fallback_ticks_;
  tel_.nonfinite_inputs = nonfinite_inputs_;
  tel_.stale_leg_events = stale_leg_events_;
  tel_.message = message_;
}

// Non-finite or out-of-order input: damping at once (q is not trusted: no pose is recorded).
bool LocomotionController::check_input(const SensorInput& in, JointCommands* out) {
  if (all_finite(in) && !(t_prev_ >= 0.0 && in.t < t_prev_)) return true;
  ++nonfinite_inputs_;
  message_ = "non-finite or out-of-order sensor input: damping";
  mode_ = Mode::kDamping;
  damping(out);
  return false;
}

// The leg freshness watchdog.
bool LocomotionController::legs_stale(const SensorInput& in) {
  bool stale = false;
  for (int i = 0; i < kLegs; ++i) {
    if (in.leg_valid[i] || ticks_ == 1) t_leg_valid_[i] = in.t;
    if (in.t - t_leg_valid_[i] > cfg_.leg_timeout_s) stale = true;
  }
  return stale;
}

// Estimation runs in every mode so that the estimate is ready when balancing starts.
void LocomotionController::estimate_state(const SensorInput& in, double dt) {
  StateEstimatorInput ein;
  ein.dt = dt;
  ein.omega_B = in.gyro_B;
  ein.accel_B = in.accel_B;
  ein.quat_WB_imu = in.quat_WB;
  ein.q = in.q;
  ein.qd = in.qd;
  ein.tau = in.tau;
  const bool balancing = mode_ == Mode::kStand || mode_ == Mode::kLocomotion;
  for (int i = 0; i < kLegs; ++i) {
    const LegSchedule ls = gait_.leg(i);
    ein.scheduled_stance[i] = balancing ? ls.stance : true;
    ein.subphase[i] = balancing ? ls.subphase : 0.5;
  }
  if (!estimator_started_) {
    // Start from the leg kinematics: the body is as high above the feet as they are below it.
    double z = 0.0;
    for (int i = 0; i < kLegs; ++i)
      z -= foot_position_body(model_.legs[i], Eigen::Vector3d(in.q[3 * i], in.q[3 * i + 1], in.q[3 * i + 2])).z();
    estimator_.reset(Eigen::Vector3d(0, 0, std::max(0.0, z / kLegs)), Eigen::Vector3d::Zero(), in.quat_WB);
    estimator_started_ = true;
  }
  estimator_.update(ein);
}

void LocomotionController::update_mode(const SensorInput& in, const OperatorInput& cmd, bool stale) {
  const bool balancing = mode_ == Mode::kStand || mode_ == Mode::kLocomotion;
  const Mode wanted = cmd.estop ? Mode::kDamping : cmd.mode;
  const double tilt = std::max(std::abs(estimator_.estimate().rpy.x()), std::abs(estimator_.estimate().rpy.y()));
  if (stale && mode_ != Mode::kPassive && mode_ != Mode::kDamping) {
    ++stale_leg_events_;
    enter(Mode::kDamping, in, "leg data stale: damping");
  } else if (balancing && tilt > cfg_.max_tilt_rad) {
    enter(Mode::kDamping, in, "tilt beyond the limit: damping");
  } else if (wanted == Mode::kDamping || wanted == Mode::kPassive) {
    enter(wanted, in);
  } else if (mode_ == Mode::kDamping) {
    if (cmd.mode == Mode::kStandUp && !stale) enter(Mode::kStandUp, in);  // explicit restart only
  } else if (mode_ == Mode::kPassive) {
    if (!stale) enter(Mode::kStandUp, in);
  } else if (mode_ == Mode::kStandUp) {
    // A robot dropped (or held in the air and let go) while standing up lands balancing: after free fall
    // (specific force under 0.3 g for 20 ms: not a sensor glitch or the first sample), the first tick with
    // the weight back on the IMU (over 0.8 g) ends the stand-up, which would otherwise meet the impact with
    // its soft joint PD.
    const double g = plan_.context().physics.gravity, a = in.accel_B.norm();
    if (a < 0.3 * g) {
      if (low_g_since_ < 0.0) low_g_since_ = in.t;
      if (in.t - low_g_since_ >= 0.02) airborne_seen_ = true;
    } else {
      low_g_since_ = -1.0;
    }
    const bool landed = airborne_seen_ && a > 0.8 * g;
    // On a slope or uneven ground the joint-space stand-up tips the body over the lower feet (the higher legs,
    // driven to the flat-ground angles, lift the trunk on their side): a tilt past stand_up.handover_tilt
    // hands over to balancing at once, which levels the body on the feet that touch.
    const bool tipping = tilt > cfg_.stand_up_handover_tilt_rad;
    if ((in.t - t_mode_ >= cfg_.stand_up_time_s || landed || tipping) && wanted != Mode::kStandUp) enter(wanted, in);
  } else if (wanted == Mode::kStandUp) {
    // already up: stay balancing in stand
    enter(Mode::kStand, in);
  } else {
    enter(wanted, in);
  }
  const rpc::RpcPhysics& physics = plan_.context().physics;
  height_des_ = cmd.body_height > 0.0 && std::isfinite(cmd.body_height)
                    ? clamp(cmd.body_height, physics.p_z_min, physics.p_z_max)
                    : model_.nominal_body_height;
}

bool LocomotionController::step(const SensorInput& in, const OperatorInput& cmd, JointCommands* out) {
  ++ticks_;
  plan_out_.new_plan = false;
  if (!check_input(in, out)) {
    publish_telemetry();
    return false;
  }
  const double dt = t_prev_ < 0.0 ? 0.001 : std::max(1e-6, in.t - t_prev_);
  t_prev_ = in.t;

  const bool stale = legs_stale(in);
  estimate_state(in, dt);
  update_mode(in, cmd, stale);
  ramp_command(cmd, dt);
  if (mode_ == Mode::kLocomotion) adapt_period();
  if (mode_ == Mode::kStand || mode_ == Mode::kLocomotion) gait_.update(dt);

  switch (mode_) {
    case Mode::kPassive: passive(out); break;
    case Mode::kDamping: damping(out); break;
    case Mode::kStandUp: stand_up(in, out); break;
    case Mode::kStand:
    case Mode::kLocomotion: balance(in, cmd, dt, out); break;
  }
  update_adaptation(in);
  finalize(in, out);
  publish_telemetry();
  return true;
}

}  // namespace cheetah::control
