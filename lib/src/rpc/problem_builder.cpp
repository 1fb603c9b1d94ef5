#include "rpc/problem_builder.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "heuristics/heuristics.h"
#include "model/robot_model.h"

namespace cheetah::rpc {
namespace h = cheetah::heuristics;

namespace {

double wrap01(double x) { return x - std::floor(x); }

void require_finite(const Eigen::Ref<const Eigen::VectorXd>& v, const std::string& name) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) throw std::invalid_argument("rpc problem: " + name + "[" + std::to_string(i) + "] is not finite");
}

// Overall gait phase Phi_0 from leg 0's phase: Phi_0 = Phi_0,leg - offset_0.
double overall_phase(const GaitDef* gait, const std::vector<double>& leg_phase) {
  if (!gait || gait->offset.empty() || leg_phase.empty()) return 0.0;
  return wrap01(leg_phase[0] - gait->offset[0]);
}

}  // namespace

RpcBuilderContext make_builder_context(const RobotModel& robot, const RpcConfig& config,
                                       const HeuristicParams& heuristics) {
  RpcBuilderContext c;
  c.config = config;
  c.heuristics = heuristics;
  c.physics.mass = robot.mass;
  c.physics.inertia_B = robot.inertia_B;
  c.physics.hip_B.clear();
  // The point under which a vertical leg stands (the foot at zero joint angles, at hip height): the abad joint
  // moved out by the abad link and the shank's offset.  Footsteps centred on the abad joint itself put the feet
  // of a trot 6.6 cm inside their natural line on the Mini Cheetah (a 0.10 m stance width instead of 0.23 m):
  // the stance pair then had little roll authority, and a lateral trot leaned 19 deg into its motion.
  for (const auto& leg : robot.legs) {
    Eigen::Vector3d centre = foot_position_body(leg, Eigen::Vector3d::Zero());
    centre.z() = leg.hip_B.z();
    c.physics.hip_B.push_back(centre);
  }
  c.physics.mu = config.mu;
  c.physics.f_z_min = config.f_z_min;
  c.physics.f_z_max = config.f_z_max;
  c.physics.tan_beta = config.tan_beta;
  c.physics.p_z_min = config.p_z_min;
  c.physics.p_z_max = config.p_z_max;
  return c;
}

StateVec reference_state(const RpcBuilderContext& ctx, const StateVec& x0, const RpcCommand& cmd,
                         const GaitDef* gait, double phi0_start, double t) {
  const HeuristicParams& hp = ctx.heuristics;
  const double psi0 = x0[5], w = cmd.yaw_rate_des;
  const double psi = psi0 + w * t;
  const Eigen::Vector3d v_H(cmd.v_des_B.x(), cmd.v_des_B.y(), 0.0);
  // Position: integral of Rz(psi0 + w s) v_H over [0, t].
  Eigen::Vector2d dp;
  if (std::abs(w) > 1e-9) {
    const double s0 = std::sin(psi0), c0 = std::cos(psi0), s1 = std::sin(psi), c1 = std::cos(psi);
    dp.x() = ((s1 - s0) * v_H.x() + (c1 - c0) * v_H.y()) / w;
    dp.y() = (-(c1 - c0) * v_H.x() + (s1 - s0) * v_H.y()) / w;
  } else {
    dp = (h::rotation_yaw(psi0) * v_H).head<2>() * t;
  }
  StateVec x;
  x.segment<2>(0) = x0.segment<2>(0) + dp;
  if (cmd.hold_position && v_H.squaredNorm() == 0.0 && w == 0.0) x.segment<2>(0) = cmd.p_hold_W;
  // A heuristic that is off adds nothing (hp.enabled); with none on, the nominal height and a level body
  // (the base case of 4.20).  Adding an exact 0.0 or starting a sum from zero leaves the result bit for bit
  // what it was before the switches existed.
  const double dz = hp.enabled.has(Heuristic::kHeightCompensation) ? h::height_compensation(hp, v_H.x()) : 0.0;
  x[2] = ctx.physics.ground_z + cmd.height_des + dz;
  // The orientation heuristics (4.11)-(4.13) were extracted from stepping gaits: a standing robot is levelled.
  // (Cheetah 3's pitch fit has a -2.7 deg offset at rest, which a stand would otherwise track.)
  Eigen::Vector2d rp = Eigen::Vector2d::Zero();
  if (gait && !gait->is_static()) {
    if (hp.enabled.has(Heuristic::kOrientationCompensation)) {
      Eigen::Vector2d oc = h::orientation_compensation(hp, v_H);
      if (cmd.learned.pitch) oc[1] = cmd.learned.pitch_a1 * v_H.x() + cmd.learned.pitch_a0;
      rp += oc;
    }
    if (hp.enabled.has(Heuristic::kPeriodicOrientation))
      rp += h::periodic_orientation(hp, wrap01(phi0_start + t / gait->period_s));
  }
  x[3] = rp[0];
  x[4] = rp[1];
  x[5] = psi;
  x.segment<3>(6) = h::rotation_yaw(psi) * v_H;
  x.segment<3>(9) = Eigen::Vector3d(0.0, 0.0, w);
  return x;
}

StateVec velocity_blended_reference(const StateVec& x_ref, const StateVec& x0, const Eigen::Vector3d& v_cmd_W,
                                    double t, double tau, double deadband) {
  if (!(tau > 0.0) || !(t > 0.0)) return x_ref;
  StateVec x = x_ref;
  Eigen::Vector2d dv = x0.segment<2>(6) - v_cmd_W.head<2>();
  for (int j = 0; j < 2; ++j) dv[j] = dv[j] > deadband ? dv[j] - deadband : dv[j] < -deadband ? dv[j] + deadband : 0.0;
  const double e = std::exp(-t / tau);
  x.segment<2>(6) += dv * e;
  x.segment<2>(0) += dv * (tau * (1.0 - e));
  return x;
}

Eigen::Vector3d heuristic_footstep_W(const RpcBuilderContext& ctx, int leg, const StateVec& x_td,
                                     const StateVec& x_now, const StateVec& x_ref_now, double ground_z,
                                     double step_scale, const LearnedHeuristics* learned) {
  const HeuristicParams& hp = ctx.heuristics;
  const Eigen::Vector3d& hip_B = ctx.physics.hip_B.at(leg);
  const Eigen::Vector3d rpy = x_td.segment<3>(3);
  const Eigen::Matrix3d Rz = h::rotation_yaw(rpy.z());
  const Eigen::Vector3d v_H = Rz.transpose() * x_td.segment<3>(6);
  const double yawdot = x_td[11];
  // The base case (4.20), then each footstep heuristic that is on (hp.enabled).
  Eigen::Vector3d r = h::hip_centred_step(rpy, hip_B);
  const HeuristicSet& on = hp.enabled;
  Eigen::Vector3d step_H = Eigen::Vector3d::Zero();
  if (on.has(Heuristic::kTranslationalStepping)) {
    if (learned && learned->stepping) {
      const Eigen::Vector3d a1(learned->step_a1.x(), learned->step_a1.y(), hp.step_trans_a1.z());
      const Eigen::Vector3d a0(learned->step_a0.x(), learned->step_a0.y(), hp.step_trans_a0.z());
      step_H += step_scale * h::ground_projection(a1.cwiseProduct(v_H) + a0);
    } else {
      step_H += step_scale * h::translational_step(hp, v_H);
    }
  }
  if (on.has(Heuristic::kInPlaceTurning)) step_H += h::in_place_turning_step(hp, yawdot, hip_B);
  if (on.has(Heuristic::kHighSpeedTurning)) step_H += h::high_speed_turning_step(hp, v_H, yawdot);
  r += Rz * step_H;
  if (on.has(Heuristic::kCapturePoint))
    r += h::capture_point_step(x_now[2] - ground_z, ctx.physics.gravity, x_now.segment<3>(6),
                               x_ref_now.segment<3>(6), hp.capture_point_gain);
  return Eigen::Vector3d(x_td[0] + r.x(), x_td[1] + r.y(), ground_z);
}

Eigen::Vector3d heuristic_force_W(const RpcBuilderContext& ctx, const StateVec& x_ref, double xi, int num_stance) {
  if (num_stance <= 0) return Eigen::Vector3d::Zero();
  const double m = ctx.physics.mass;
  return h::impulse_scaling_force(m, ctx.physics.gravity, xi, num_stance) +
         h::centripetal_force(m, x_ref.segment<3>(9), x_ref.segment<3>(6)) / num_stance;
}

RpcProblem build_rpc_problem(const RpcBuilderContext& ctx, const RpcBuildInput& in, Segmentation* seg_out) {
  RpcProblem p;
  build_rpc_problem(ctx, in, &p, seg_out);
  return p;
}

void build_rpc_problem(const RpcBuilderContext& ctx, const RpcBuildInput& in, RpcProblem* out,
                       Segmentation* seg_out) {
  if (!in.gait) throw std::invalid_argument("rpc problem: no gait given");
  const int F = static_cast<int>(ctx.physics.hip_B.size());
  if (in.gait->num_legs != F)
    throw std::invalid_argument(std::string("rpc problem: gait '") + in.gait->name() + "' has " + std::to_string(in.gait->num_legs) +
                                " legs, the robot " + std::to_string(F));
  if (static_cast<int>(in.leg_phase.size()) != F) throw std::invalid_argument("rpc problem: leg_phase needs one value per leg");
  if (static_cast<int>(in.p_foot_W.size()) != F) throw std::invalid_argument("rpc problem: p_foot_W needs one value per leg");
  if (!in.foot_in_contact.empty() && static_cast<int>(in.foot_in_contact.size()) != F)
    throw std::invalid_argument("rpc problem: foot_in_contact needs one value per leg");
  require_finite(in.x, "x");
  for (int i = 0; i < F; ++i) require_finite(in.p_foot_W[i], "p_foot_W[" + std::to_string(i) + "]");
  require_finite(in.command.v_des_B, "command.v_des_B");
  if (in.command.hold_position && !in.command.p_hold_W.allFinite())
    throw std::invalid_argument("rpc problem: command.p_hold_W is not finite");
  if (!std::isfinite(in.command.yaw_rate_des)) throw std::invalid_argument("rpc problem: command.yaw_rate_des is not finite");
  if (!std::isfinite(in.command.height_des) || in.command.height_des <= 0.0)
    throw std::invalid_argument("rpc problem: command.height_des must be finite and > 0");
  if (!std::isfinite(in.ground_z)) throw std::invalid_argument("rpc problem: ground_z is not finite");

  Segmentation local;
  Segmentation& seg = seg_out ? *seg_out : local;
  segment_horizon(*in.gait, in.leg_phase, ctx.config.dt_nominal_s, ctx.config.num_segments, &seg);
  const int N = seg.num_segments();
  if (!in.foot_late.empty() && static_cast<int>(in.foot_late.size()) != F)
    throw std::invalid_argument("rpc problem: foot_late needs one value per leg");
  for (int i = 0; i < static_cast<int>(in.foot_late.size()); ++i)
    if (in.foot_late[i] && seg.contact[0][i]) clear_contact(&seg, 0, i);

  RpcProblem& p = *out;
  p.num_legs = F;
  p.dt = seg.dt;
  p.contact = seg.contact;
  p.x0 = in.x;
  p.weights = ctx.config.weights;
  p.physics = ctx.physics;
  p.physics.ground_z = in.ground_z;
  RpcBuilderContext const* c = &ctx;
  RpcBuilderContext ctx_ground;  // the heuristics need the ground height of this solve
  if (in.ground_z != ctx.physics.ground_z) {
    ctx_ground = ctx;
    ctx_ground.physics.ground_z = in.ground_z;
    c = &ctx_ground;
  }

  p.foot_planted.assign(F, 0);
  p.p_foot0_W = in.p_foot_W;
  for (int i = 0; i < F; ++i) {
    const bool on_ground = in.foot_in_contact.empty() ? scheduled_stance(*in.gait, in.leg_phase[i]) : in.foot_in_contact[i] != 0;
    p.foot_planted[i] = (seg.contact[0][i] && on_ground) ? 1 : 0;
  }

  const double phi0 = overall_phase(in.gait, in.leg_phase);
  const StateVec x_ref_now = reference_state(*c, in.x, in.command, in.gait, phi0, 0.0);
  p.x_ref.resize(N);
  const Eigen::Vector3d v_cmd_W = x_ref_now.segment<3>(6);
  for (int k = 0; k < N; ++k) {
    const double t = seg.t_start[k] + seg.dt[k];
    p.x_ref[k] = velocity_blended_reference(reference_state(*c, in.x, in.command, in.gait, phi0, t), in.x, v_cmd_W, t,
                                            c->config.velocity_tau_s, c->config.velocity_deadband_mps);
  }

  const double xi = h::gait_impulse_factor(*in.gait);
  const double Tp = in.gait->period_s;
  p.p_foot_ref_W.assign(N, std::vector<Eigen::Vector3d>(F, Eigen::Vector3d::Zero()));
  p.f_ref_W.assign(N, std::vector<Eigen::Vector3d>(F, Eigen::Vector3d::Zero()));
  for (int i = 0; i < F; ++i) {
    Eigen::Vector3d hold = p.p_foot0_W[i];
    bool holding = p.foot_planted[i] != 0;
    for (int k = 0; k < N; ++k) {
      if (seg.contact[k][i]) {
        if (!holding) {  // touchdown at the start of segment k
          const StateVec x_td = reference_state(*c, in.x, in.command, in.gait, phi0, seg.t_start[k]);
          hold = heuristic_footstep_W(*c, i, x_td, in.x, x_ref_now, in.ground_z, in.command.step_scale,
                                      &in.command.learned);
          holding = true;
        }
        p.p_foot_ref_W[k][i] = hold;
      } else {
        holding = false;
        const double t_td = seg.t_start[k] + Tp * (1.0 - seg.phase[k][i]);
        const StateVec x_td = reference_state(*c, in.x, in.command, in.gait, phi0, t_td);
        p.p_foot_ref_W[k][i] =
            heuristic_footstep_W(*c, i, x_td, in.x, x_ref_now, in.ground_z, in.command.step_scale, &in.command.learned);
      }
    }
  }
  for (int k = 0; k < N; ++k) {
    int n_stance = 0;
    for (int i = 0; i < F; ++i) n_stance += seg.contact[k][i];
    const StateVec& xr = p.x_ref[k];
    const Eigen::Vector3d f = heuristic_force_W(*c, xr, xi, n_stance);
    for (int i = 0; i < F; ++i) p.f_ref_W[k][i] = seg.contact[k][i] ? f : Eigen::Vector3d::Zero();
  }
}

void heuristic_guess(const RpcProblem& problem, RpcSolution* g) {
  const int N = problem.num_segments(), F = problem.num_legs;
  g->status = SolveStatus::kNotSolved;
  g->ipopt_status = kNoIpoptStatus;
  g->iterations = 0;
  g->cost = 0.0;
  g->solve_time_s = 0.0;
  g->x.resize(N + 1);
  g->x[0] = problem.x0;
  for (int k = 0; k < N; ++k) g->x[k + 1] = problem.x_ref[k];
  g->r_W.assign(N, std::vector<Eigen::Vector3d>(F));
  g->f_W.assign(N, std::vector<Eigen::Vector3d>(F));
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < F; ++i) {
      g->r_W[k][i] = problem.p_foot_ref_W[k][i] - g->x[k].segment<3>(0);
      g->f_W[k][i] = problem.f_ref_W[k][i];
    }
}

}  // namespace cheetah::rpc
