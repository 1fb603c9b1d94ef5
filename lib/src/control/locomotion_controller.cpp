#include "control/locomotion_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "heuristics/heuristics.h"
#include "rpc/ipopt_backend.h"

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

std::unique_ptr<rpc::RpcSolverThread> make_rpc_solver(const RobotModel& model, const rpc::RpcConfig& rpc_config,
                                                      const HeuristicParams& heuristics, bool start_thread,
                                                      double body_scale, bool simulated_time,
                                                      double fixed_latency_s) {
  rpc::RpcBuilderContext ctx = rpc::make_builder_context(model, rpc_config, heuristics);
  for (auto& hip : ctx.physics.hip_B) hip.head<2>() *= body_scale;
  rpc::RpcThreadOptions opt = rpc::thread_options_from_config(rpc_config);
  opt.start_thread = start_thread;
  opt.thread_cpu_clock = simulated_time;
  opt.fixed_delay_s = fixed_latency_s;
  rpc::RpcConfig backend_config = rpc_config;
  // Simulated time: no time limit inside IPOPT (it would make results depend on the host's load); the
  // iteration limit bounds the solve and the scheduler drops plans that come too late in simulated time.
  if (simulated_time) backend_config.max_cpu_time_s = 1e6;
  auto backend = rpc::make_ipopt_backend(model.num_legs(), backend_config);
  return std::make_unique<rpc::RpcSolverThread>(std::move(ctx), std::move(backend), opt);
}

LocomotionController::LocomotionController(const RobotModel& model, const ControllerConfig& config,
                                           const rpc::RpcConfig& rpc_config, const HeuristicParams& heuristics,
                                           std::unique_ptr<RpcScheduler> scheduler)
    : model_(model),
      cfg_(config),
      ctx_(rpc::make_builder_context(model, rpc_config, heuristics)),
      rpc_(std::move(scheduler)),
      estimator_(model, config.estimator),
      gait_(kLegs),
      switch_policy_(rpc_config),
      filter_(rpc_config.force_smoothing_tau_s, rpc_config.footstep_smoothing_tau_s),
      legs_(model, leg_params(config)) {
  if (model.num_legs() != kLegs) throw std::invalid_argument("the locomotion controller needs a four-legged model");
  if (!rpc_) throw std::invalid_argument("the locomotion controller needs an RPC scheduler");
  for (auto& hip : ctx_.physics.hip_B) hip.head<2>() *= cfg_.rpc_body_scale;
  for (int i = 0; i < kLegs; ++i)
    for (int j = 0; j < 3; ++j) q_stand_[3 * i + j] = model.legs[i].q_stand[j];
  current_gait_ = find_gait("stand");
  gait_.set_gait("stand");
  height_des_ = model.nominal_body_height;
  tel_.gait = current_gait_;
}

// The scheduler goes first: its solver thread may still be working on a request whose gait is the switch
// policy's recovery gait (a member declared after it, so destroyed before it by default).
LocomotionController::~LocomotionController() { rpc_.reset(); }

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

void LocomotionController::enter(Mode m, const SensorInput& in) {
  if (m == mode_) return;
  mode_ = m;
  t_mode_ = in.t;
  hold_set_ = false;  // a new mode anchors the position hold where it begins
  q_mode_start_ = in.q;
  airborne_seen_ = false;
  low_g_since_ = -1.0;
  // Keep the reason a caller gave just before (e.g. "tilt beyond the limit: damping").
  const std::string why = tel_.message.find(": damping") != std::string::npos ? " (" + tel_.message + ")" : "";
  tel_.message = std::string("mode ") + mode_name(m) + why;
  if (m == Mode::kStand || m == Mode::kLocomotion) {
    filter_.reset();
    switch_policy_.reset();
    was_stance_.fill(true);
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
  const Eigen::Vector3d f_W(0, 0, model_.mass * ctx_.physics.gravity / kLegs * b);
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
  const Eigen::Vector2d dv = target - tel_.v_cmd_B;
  const double max_dv = cfg_.max_accel_mps2 * dt;
  tel_.v_cmd_B += dv.norm() > max_dv ? Eigen::Vector2d(dv * (max_dv / dv.norm())) : dv;
  tel_.yaw_rate_cmd += clamp(w - tel_.yaw_rate_cmd, -cfg_.max_yaw_accel_rps2 * dt, cfg_.max_yaw_accel_rps2 * dt);
}

// Position hold (standing, a recovery, trotting in place): the anchor is where the robot was when the command
// last went to zero, dragged along when the body is more than hold_radius from it and creeping after it with
// hold_leak (a push moves the robot for good; a shaking ground does not walk it away).
void LocomotionController::update_position_hold(const StateEstimate& est, double dt, rpc::RpcCommand* rcmd) {
  const Eigen::Vector2d p = est.p_W.head<2>();
  const bool at_rest_cmd = tel_.v_cmd_B.squaredNorm() == 0.0 && tel_.yaw_rate_cmd == 0.0;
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

// A foot trajectory point (world frame) as the leg controller's swing reference, relative to the moving body.
LegReference LocomotionController::swing_reference(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W,
                                                   const Eigen::Vector3d& a_W) const {
  const StateEstimate& est = estimator_.estimate();
  const Eigen::Matrix3d Rt = est.R_WB.transpose();
  LegReference ref;
  ref.mode = LegMode::kSwing;
  ref.p_ref_B = Rt * (p_W - est.p_W);
  ref.v_ref_B = Rt * (v_W - est.v_W) - est.omega_B.cross(ref.p_ref_B);
  ref.a_ref_B = Rt * a_W;
  return ref;
}

void LocomotionController::balance(const SensorInput& in, const OperatorInput& cmd, double dt, JointCommands* out) {
  const StateEstimate& est = estimator_.estimate();
  const rpc::StateVec x = state_vector();

  // Gait: the operator's (or stand), overridden by push recovery while standing.
  const GaitDef* wanted = mode_ == Mode::kStand ? find_gait("stand") : (cmd.gait ? cmd.gait : find_gait("trot"));
  const GaitDef* gait = switch_policy_.update(wanted, x, in.t);
  tel_.recovering = switch_policy_.recovering();
  if (gait != current_gait_) {
    gait_.set_gait(*gait);
    current_gait_ = gait;
  }
  tel_.gait = current_gait_;

  rpc::RpcCommand rcmd;
  rcmd.v_des_B = Eigen::Vector3d(tel_.v_cmd_B.x(), tel_.v_cmd_B.y(), 0.0);
  rcmd.yaw_rate_des = tel_.yaw_rate_cmd;
  rcmd.height_des = height_des_;
  update_position_hold(est, dt, &rcmd);

  // stance: the legs that carry force now, the schedule's stance legs less those in late contact (thesis
  // Fig. 2-9: a scheduled contact that has not happened yet; the controller does not rely on that leg).  A
  // foot that loses the ground after it touched down in this stance (a slip) keeps its force: pressing on
  // finds the ground again sooner than reaching down would.
  std::array<uint8_t, kLegs> stance{}, late{};
  int n_stance = 0;
  for (int i = 0; i < kLegs; ++i) {
    const bool sched = gait_.in_stance(i);
    if (sched && !tel_.scheduled_stance[i]) contact_time_s_[i] = 0.0;
    if (sched && est.contact[i].contact) contact_time_s_[i] += dt;
    // Touched down: estimated contact for 10 ms in this stance (at the start of a stance the schedule's prior
    // alone can lift the fused probability over its threshold for a few ticks).
    const bool touched_down = contact_time_s_[i] >= 0.01;
    tel_.scheduled_stance[i] = sched ? 1 : 0;
    late[i] = sched && !touched_down && est.events[i].event == GaitEvent::kLateContact ? 1 : 0;
    stance[i] = tel_.scheduled_stance[i] && !late[i] ? 1 : 0;
    n_stance += stance[i];
  }

  // Request a new solve when the scheduler is free.
  if (rpc_->wants_request(in.t)) {
    rpc::RpcRequest r;
    r.t = in.t;
    r.x_hat = x;
    r.gait = current_gait_;
    r.num_legs = kLegs;
    for (int i = 0; i < kLegs; ++i) {
      r.leg_phase[i] = gait_.leg(i).phase;
      r.p_foot_W[i] = contact_point_W(i);
      r.foot_in_contact[i] = stance[i];
      r.foot_late[i] = late[i];
      r.f_applied_W[i] = stance[i] ? tel_.leg[i].f_W : Eigen::Vector3d::Zero();
    }
    r.command = rcmd;
    r.ground_z = ctx_.physics.ground_z;
    rpc_->request(r);
  }
  bool fresh = false;
  const rpc::RpcPlan* plan = rpc_->poll(in.t, &fresh);
  tel_.plan = plan;
  tel_.new_plan = fresh;

  // Heuristic force and footstep per leg: the fallback of the asynchronous filter (thesis 5.5).
  const double phi0 = current_gait_->is_static() ? 0.0 : gait_.overall_phase();
  const rpc::StateVec x_ref_now = rpc::reference_state(ctx_, x, rcmd, current_gait_, phi0, 0.0);
  const double xi = h::gait_impulse_factor(*current_gait_);
  std::array<Eigen::Vector3d, kLegs> f_h, step_h;
  for (int i = 0; i < kLegs; ++i) {
    f_h[i] = stance[i] ? rpc::heuristic_force_W(ctx_, x_ref_now, xi, n_stance) : Eigen::Vector3d::Zero();
    const LegSchedule ls = gait_.leg(i);
    const double t_td = stance[i] ? 0.0 : ls.time_remaining_s;
    const rpc::StateVec x_td = rpc::reference_state(ctx_, x, rcmd, current_gait_, phi0, std::isfinite(t_td) ? t_td : 0.0);
    step_h[i] = rpc::heuristic_footstep_W(ctx_, i, x_td, x, x_ref_now, ctx_.physics.ground_z);
  }
  rpc::FilterInput fin;
  fin.t = in.t;
  fin.num_legs = kLegs;
  fin.scheduled_stance = stance.data();
  fin.heuristic_f_W = f_h.data();
  fin.heuristic_footstep_W = step_h.data();
  filter_.update(plan, fin, tel_.leg.data());
  // Feedback between solutions towards the plan's trajectory, or towards the heuristic reference when no
  // plan covers now (the first ticks of balancing, a landing, dropped plans).
  tel_.tracking = false;
  if (cfg_.tracking.enabled()) {
    std::array<Eigen::Vector3d, kLegs> f, p_c;
    for (int i = 0; i < kLegs; ++i) {
      f[i] = tel_.leg[i].f_W;
      p_c[i] = contact_point_W(i);
    }
    // Before the plan's start its first segment's forces are applied, as in the filter, but there is no
    // trajectory to track yet (track_plan: knot 0 is a predicted state still ahead).
    const bool on_plan = plan && (in.t < plan->t_start || plan->segment_at(in.t - plan->t_start) >= 0);
    const bool ok = on_plan ? track_plan(*plan, in.t, x, ctx_.physics, cfg_.tracking, kLegs, stance.data(), p_c.data(), f.data())
                            : track_state(x_ref_now, x, ctx_.physics, cfg_.tracking, kLegs, stance.data(), p_c.data(), f.data());
    if (ok) {
      for (int i = 0; i < kLegs; ++i) tel_.leg[i].f_W = f[i];
      tel_.tracking = true;
    }
  }

  bool any_fallback = false;
  const Eigen::Matrix3d& R = est.R_WB;
  for (int i = 0; i < kLegs; ++i) {
    const LegParams& leg = model_.legs[i];
    const Eigen::Vector3d q(in.q[3 * i], in.q[3 * i + 1], in.q[3 * i + 2]);
    const Eigen::Vector3d qd(in.qd[3 * i], in.qd[3 * i + 1], in.qd[3 * i + 2]);
    const LegSchedule ls = gait_.leg(i);
    LegReference ref;
    // Early contact (thesis Fig. 2-9): a swing foot that met the ground stops swinging into it and is held
    // like a stance foot, with the zero force the filter gives a scheduled swing leg until its stance begins
    // (the plan and the other legs' forces assume it is up).
    const bool early_contact = !tel_.scheduled_stance[i] && est.events[i].event == GaitEvent::kEarlyContact;
    if (!late[i]) seeking_[i] = false;
    if (stance[i] || early_contact) {
      if (stance[i] && tel_.leg[i].source != rpc::LegCommandSource::kRpc) any_fallback = true;
      // Stance (2.24): the ground force, plus joint damping towards the motion of a foot that stays put (not
      // towards rest, which would brake the robot with a force the NLP does not know about).
      ref.mode = LegMode::kStance;
      ref.f_grf_B = R.transpose() * tel_.leg[i].f_W;
      const Eigen::Vector3d p_foot_B = foot_position_body(leg, q);
      ref.v_ref_B = -(R.transpose() * est.v_W) - est.omega_B.cross(p_foot_B);
      // An early-contact foot resumes its swing trajectory if it loses the ground again.
      if (stance[i]) was_stance_[i] = true;
    } else if (late[i]) {
      // Late contact: reach down for the ground from where the foot was when its contact was declared late,
      // with the swing gains and no force (the plan and the other legs carry the body).  Its next swing
      // starts from wherever it is.
      if (!seeking_[i]) seek_from_W_[i] = est.foot_W[i];
      seeking_[i] = true;
      const double depth = std::min(cfg_.seek_depth_m, cfg_.seek_speed_mps * est.events[i].time_in_event_s);
      const bool reaching = depth < cfg_.seek_depth_m;
      const Eigen::Vector3d v_W(0, 0, reaching ? -cfg_.seek_speed_mps : 0.0);
      ref = swing_reference(seek_from_W_[i] - Eigen::Vector3d(0, 0, depth), v_W, Eigen::Vector3d::Zero());
      was_stance_[i] = true;
    } else {
      // Swing: Bezier from the lift-off point to the chosen footstep (world frame), expressed relative to the
      // body for the leg controller.  Footsteps are contact points; the trajectory is the sphere centre's.
      const Eigen::Vector3d target_W = tel_.leg[i].footstep_W + Eigen::Vector3d(0, 0, leg.foot_radius);
      if (was_stance_[i]) {
        swing_[i].set(est.foot_W[i], target_W, cfg_.swing_height_m, std::max(0.05, ls.swing_duration_s));
        was_stance_[i] = false;
      } else {
        swing_[i].set_target(target_W);
      }
      const SwingSample sw = swing_[i].at(ls.subphase);
      ref = swing_reference(sw.p, sw.v, sw.a);
    }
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
  tel_.fallback = any_fallback;
  if (any_fallback) ++tel_.fallback_ticks;
  (void)dt;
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

bool LocomotionController::step(const SensorInput& in, const OperatorInput& cmd, JointCommands* out) {
  ++tel_.ticks;
  tel_.new_plan = false;
  if (!all_finite(in) || (t_prev_ >= 0.0 && in.t < t_prev_)) {
    ++tel_.nonfinite_inputs;
    tel_.message = "non-finite or out-of-order sensor input: damping";
    mode_ = Mode::kDamping;  // q is not trusted: no pose is recorded
    tel_.mode = mode_;
    damping(out);
    return false;
  }
  const double dt = t_prev_ < 0.0 ? 0.001 : std::max(1e-6, in.t - t_prev_);
  t_prev_ = in.t;

  // Leg freshness watchdog.
  bool stale = false;
  for (int i = 0; i < kLegs; ++i) {
    if (in.leg_valid[i] || tel_.ticks == 1) t_leg_valid_[i] = in.t;
    if (in.t - t_leg_valid_[i] > cfg_.leg_timeout_s) stale = true;
  }

  // Estimation runs in every mode so that the estimate is ready when balancing starts.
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

  // Mode logic.
  Mode wanted = cmd.estop ? Mode::kDamping : cmd.mode;
  const double tilt = std::max(std::abs(estimator_.estimate().rpy.x()), std::abs(estimator_.estimate().rpy.y()));
  if (stale && mode_ != Mode::kPassive && mode_ != Mode::kDamping) {
    ++tel_.stale_leg_events;
    tel_.message = "leg data stale: damping";
    enter(Mode::kDamping, in);
  } else if (balancing && tilt > cfg_.max_tilt_rad) {
    tel_.message = "tilt beyond the limit: damping";
    enter(Mode::kDamping, in);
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
    const double g = ctx_.physics.gravity, a = in.accel_B.norm();
    if (a < 0.3 * g) {
      if (low_g_since_ < 0.0) low_g_since_ = in.t;
      if (in.t - low_g_since_ >= 0.02) airborne_seen_ = true;
    } else {
      low_g_since_ = -1.0;
    }
    const bool landed = airborne_seen_ && a > 0.8 * g;
    if ((in.t - t_mode_ >= cfg_.stand_up_time_s || landed) && wanted != Mode::kStandUp) enter(wanted, in);
  } else if (wanted == Mode::kStandUp) {
    // already up: stay balancing in stand
    enter(Mode::kStand, in);
  } else {
    enter(wanted, in);
  }
  tel_.mode = mode_;
  height_des_ = cmd.body_height > 0.0 && std::isfinite(cmd.body_height)
                    ? clamp(cmd.body_height, ctx_.physics.p_z_min, ctx_.physics.p_z_max)
                    : model_.nominal_body_height;

  ramp_command(cmd, dt);
  if (mode_ == Mode::kStand || mode_ == Mode::kLocomotion) gait_.update(dt);

  switch (mode_) {
    case Mode::kPassive: passive(out); break;
    case Mode::kDamping: damping(out); break;
    case Mode::kStandUp: stand_up(in, out); break;
    case Mode::kStand:
    case Mode::kLocomotion: balance(in, cmd, dt, out); break;
  }
  finalize(in, out);
  return true;
}

}  // namespace cheetah::control
