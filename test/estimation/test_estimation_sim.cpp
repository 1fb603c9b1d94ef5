// The state estimator against the ODE simulator's ground truth:
//  - the trunk sways on four planted legs (joint PD towards the inverse kinematics of a moving trunk pose),
//    with a 0.01 rad/s gyro bias, gyro and accelerometer noise and encoder noise from the scenario;
//  - the front-right leg of a fixed-base robot steps under a trot schedule (swing trajectory and leg
//    controller), once in place and once onto a raised block (early touchdown) or into a hole (late one).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "estimation/leg_force_observer.h"
#include "estimation/state_estimator.h"
#include "gait/gait_scheduler.h"
#include "legctl/leg_controller.h"
#include "legctl/swing_trajectory.h"
#include "sim_ode/joint_pd.h"
#include "sim_ode/simulator.h"

using namespace cheetah;

namespace {

const RobotModel& mini() {
  static const RobotModel m = load_robot_model("config/robots/mini_cheetah.yaml");
  return m;
}

Eigen::Matrix3d rot_rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Quaterniond quat(const Eigen::Vector4d& wxyz) { return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]); }

// Angle between the true and estimated gravity directions in the body frame: the roll/pitch error, blind to yaw.
double tilt_error(const Eigen::Matrix3d& R_true, const Eigen::Matrix3d& R_est) {
  const Eigen::Vector3d a = R_true.transpose().col(2), b = R_est.transpose().col(2);
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Sensor readings of the last step as estimator input (the torque is the one the motors applied).
StateEstimatorInput estimator_input(const sim::Simulator& s) {
  StateEstimatorInput in;
  in.dt = s.dt_s();
  in.omega_B = s.sensors().gyro_B;
  in.accel_B = s.sensors().accel_B;
  in.quat_WB_imu = quat(s.sensors().quat_WB);
  in.q = s.sensors().q;
  in.qd = s.sensors().qd;
  in.tau = s.truth().tau_applied;
  return in;
}

// ---------------------------------------------------------------------------------------------------------
// Swaying on four legs.

struct SwayResult {
  double max_roll_deg = 0, max_pitch_deg = 0, max_tilt_deg = 0, rms_tilt_deg = 0;
  double vel_rmse = 0, pos_err_max = 0, pos_drift = 0;
  double true_travel = 0;  // how far the trunk actually moved (max distance from its mean pose) [m]
  int foot_slip_mm = 0;
  int no_contact_ticks = 0;        // leg-ticks where the estimator lost a planted foot
  int loaded_no_contact_ticks = 0; // ... that carried more than 15 N (truth)
  double min_probability = 1.0, min_force_N = 1e9, max_height_m = -1e9;
  double force_z_rmse_N = 0, mean_force_z_N = 0;  // estimated vs true vertical foot force
};

SwayResult run_sway(double duration_s, uint64_t seed) {
  const RobotModel& model = mini();
  sim::Scenario sc;
  sc.noise.gyro_bias_B = Eigen::Vector3d(0.01, -0.01, 0.01);
  sc.noise.gyro_noise_std = 0.002;
  sc.noise.accel_noise_std = 0.2;
  sc.noise.q_noise_std_rad = 2e-4;
  sc.noise.qd_noise_std_rad_s = 0.02;
  sim::Simulator s(model, sc, seed);
  const sim::JointPd pd(model, sim::JointPdGains{150.0, 3.0});
  const double weight = s.total_mass_kg() * 9.81;

  // The estimator starts at the true position and velocity; the tilt comes from one accelerometer sample.
  StateEstimator est(model);
  OrientationFilter init;
  init.reset_from_accel(s.sensors().accel_B);
  est.reset(s.truth().p_W, s.truth().v_W, init.quat_WB());

  // Settle into the stance for 1 s (the estimator runs and learns the gyro bias), then sway.
  const std::array<double, 12> q_stand = s.stance_joint_angles(model.nominal_body_height);
  double tau[12];
  const int settle = 1000;
  for (int k = 0; k < settle; ++k) {
    pd.compute(s.sensors().q, s.sensors().qd, q_stand, pd.gravity_feedforward(q_stand, weight).data(), tau);
    EXPECT_EQ(s.step(tau), sim::StepStatus::kOk) << s.last_error();
    EXPECT_TRUE(est.update(estimator_input(s)));
  }
  const Eigen::Vector3d p0 = s.truth().p_W;
  std::array<Eigen::Vector3d, 4> foot_W;
  for (int i = 0; i < 4; ++i) foot_W[i] = s.truth().p_foot_W[i];
  const Eigen::Vector3d e0 = est.estimate().p_W - s.truth().p_W;

  const double amp_xyz[3] = {0.03, 0.02, 0.025}, f_xyz[3] = {0.7, 0.5, 0.9};
  const double amp_rpy[3] = {0.08, 0.08, 0.05}, f_rpy[3] = {0.6, 0.8, 0.4};
  SwayResult r;
  double sum_tilt2 = 0, sum_v2 = 0, sum_f2 = 0, sum_f = 0;
  const int n = static_cast<int>(std::lround(duration_s / s.dt_s()));
  for (int k = 1; k <= n; ++k) {
    const double t = k * s.dt_s();
    const double ramp = std::min(1.0, t / 1.0);  // fade the motion in over the first second
    const double w = 2.0 * M_PI;
    const Eigen::Vector3d p_des = p0 + ramp * Eigen::Vector3d(amp_xyz[0] * std::sin(w * f_xyz[0] * t),
                                                              amp_xyz[1] * std::sin(w * f_xyz[1] * t + 0.5),
                                                              amp_xyz[2] * std::sin(w * f_xyz[2] * t));
    const Eigen::Matrix3d R_des = rot_rpy(ramp * amp_rpy[0] * std::sin(w * f_rpy[0] * t),
                                          ramp * amp_rpy[1] * std::sin(w * f_rpy[1] * t + 1.0),
                                          ramp * amp_rpy[2] * std::sin(w * f_rpy[2] * t));
    std::array<double, 12> q_des{};
    for (int i = 0; i < 4; ++i) {
      const LegParams& leg = model.legs[i];
      Eigen::Vector3d qi;
      inverse_kinematics(leg, R_des.transpose() * (foot_W[i] - p_des) - leg.hip_B, &qi);
      for (int j = 0; j < 3; ++j) q_des[3 * i + j] = qi[j];
    }
    pd.compute(s.sensors().q, s.sensors().qd, q_des, pd.gravity_feedforward(q_des, weight).data(), tau);
    EXPECT_EQ(s.step(tau), sim::StepStatus::kOk) << s.last_error();
    EXPECT_TRUE(est.update(estimator_input(s)));

    const sim::Truth& tr = s.truth();
    const StateEstimate& e = est.estimate();
    const Eigen::Matrix3d R_true = quat(tr.quat_WB).toRotationMatrix();
    const Eigen::Vector3d rpy_true = rpy_from_quat(quat(tr.quat_WB));
    const double tilt = tilt_error(R_true, e.R_WB);
    r.max_roll_deg = std::max(r.max_roll_deg, std::fabs(rpy_true.x() - e.rpy.x()) * 180 / M_PI);
    r.max_pitch_deg = std::max(r.max_pitch_deg, std::fabs(rpy_true.y() - e.rpy.y()) * 180 / M_PI);
    r.max_tilt_deg = std::max(r.max_tilt_deg, tilt * 180 / M_PI);
    sum_tilt2 += tilt * tilt;
    sum_v2 += (e.v_W - tr.v_W).squaredNorm();
    const Eigen::Vector3d err = e.p_W - tr.p_W;
    r.pos_err_max = std::max(r.pos_err_max, err.norm());
    r.pos_drift = std::max(r.pos_drift, (err - e0).norm());
    r.true_travel = std::max(r.true_travel, (tr.p_W - p0).norm());
    for (int i = 0; i < 4; ++i) {
      r.no_contact_ticks += !e.contact[i].contact;
      r.loaded_no_contact_ticks += !e.contact[i].contact && tr.f_foot_W[i].z() > 15.0;
      r.min_probability = std::min(r.min_probability, e.contact[i].probability);
      r.min_force_N = std::min(r.min_force_N, e.f_grf_W[i].z());
      r.max_height_m = std::max(r.max_height_m, e.foot_height[i]);
      sum_f2 += std::pow(e.f_grf_W[i].z() - tr.f_foot_W[i].z(), 2);
      sum_f += tr.f_foot_W[i].z();
      r.foot_slip_mm = std::max(r.foot_slip_mm, static_cast<int>(1e3 * (tr.p_foot_W[i] - foot_W[i]).norm()));
    }
  }
  r.rms_tilt_deg = std::sqrt(sum_tilt2 / n) * 180 / M_PI;
  r.vel_rmse = std::sqrt(sum_v2 / n);
  r.force_z_rmse_N = std::sqrt(sum_f2 / (4 * n));
  r.mean_force_z_N = sum_f / (4 * n);
  return r;
}

}  // namespace

TEST(StateEstimatorInSimulator, SwayingOnFourLegsMeetsAccuracy) {
  const SwayResult r = run_sway(10.0, 11);
  std::printf("[ measured ] ODE sway 10 s (trunk moved up to %.1f cm, foot centres moved <= %d mm), gyro bias 0.01 rad/s, "
              "accel noise 0.2 m/s^2: roll err max %.3f deg, pitch err max %.3f deg, tilt rms %.3f deg; "
              "velocity RMSE %.4f m/s; position error max %.4f m, drift %.4f m\n",
              100 * r.true_travel, r.foot_slip_mm, r.max_roll_deg, r.max_pitch_deg, r.rms_tilt_deg, r.vel_rmse,
              r.pos_err_max, r.pos_drift);
  std::printf("[ measured ] contact of the planted feet: %d of %d leg-ticks below the threshold (%d with a true "
              "load above 15 N); min P %.3f, min estimated f_z %.1f N, max foot height %.4f m\n",
              r.no_contact_ticks, 40000, r.loaded_no_contact_ticks, r.min_probability, r.min_force_N,
              r.max_height_m);
  std::printf("[ measured ] foot force from the joint torques (momentum observer): vertical RMSE %.2f N "
              "(mean true load %.1f N)\n", r.force_z_rmse_N, r.mean_force_z_N);
  EXPECT_EQ(r.loaded_no_contact_ticks, 0);  // a foot carrying weight is always seen in contact
  EXPECT_LT(r.force_z_rmse_N, 3.0);
  EXPECT_GT(r.true_travel, 0.02);  // the trunk really moved
  EXPECT_LT(r.max_roll_deg, 1.0);
  EXPECT_LT(r.max_pitch_deg, 1.0);
  EXPECT_LT(r.vel_rmse, 0.05);
  EXPECT_LT(r.pos_drift, 0.02);
  EXPECT_LT(r.pos_err_max, 0.02);
}

namespace {

// ---------------------------------------------------------------------------------------------------------
// Early and late touchdown of a scripted front-right leg.  The trunk is welded at the nominal height with the
// feet on the ground; the other three legs press on it (joint PD plus 40 N each).  The front-right leg follows
// the trot schedule: stance, an in-place step, stance, a step 10 cm forward onto what lies there, stance.
// Swing is the Bezier trajectory under the swing controller towards the *assumed* ground; in stance the leg
// pushes 40 N once the estimator sees the contact; before that, and on a flagged late contact, it reaches down
// at 0.4 m/s carrying no force.  The estimator sees only the sensors.

constexpr int kLeg = 0;                 // front right
constexpr double kStepForward = 0.10;   // [m]
constexpr double kApex = 0.06;          // [m]
constexpr double kStanceForce = 40.0;   // [N]
constexpr double kSeekSpeed = 0.4;      // [m/s]

struct EventResult {
  double t_sched_td = -1;              // scheduled touchdown of the step of interest
  double t_true_td = -1;               // first truth contact of that step (after lift-off)
  double t_early = -1;                 // early contact flagged
  double t_late = -1;                  // late contact flagged
  double t_late_cleared = -1;          // late contact ended by a detected touchdown
  bool truth_contact_at_sched = false; // truth at the scheduled touchdown
  int false_events = 0;                // events anywhere else (including the in-place step)
};

EventResult run_step(const sim::Scenario& sc, double assumed_ground_z) {
  const RobotModel& model = mini();
  sim::SimOptions opt;
  opt.fixed_base = true;
  opt.fixed_base_height_m = model.nominal_body_height;  // feet exactly on the ground under the trunk
  sim::Simulator s(model, sc, 5, opt);
  const sim::JointPd pd(model, sim::JointPdGains{150.0, 3.0});
  LegController lc(model);
  StateEstimatorParams ep;
  ep.kf.ground_height = assumed_ground_z;
  StateEstimator est(model, ep);
  est.reset(s.truth().p_W, Eigen::Vector3d::Zero(), quat(s.truth().quat_WB));
  GaitScheduler gait(4);
  gait.set_gait("trot");  // front right: stance [0, 0.25) s, swing [0.25, 0.5) s, ...

  const std::array<double, 12> q_stand = s.stance_joint_angles(model.nominal_body_height);
  const std::array<double, 12> ff = pd.gravity_feedforward(q_stand, 4 * kStanceForce);
  const Eigen::Matrix3d R_WB = quat(s.truth().quat_WB).toRotationMatrix();
  const Eigen::Vector3d foot0_B = R_WB.transpose() * (s.truth().p_foot_W[kLeg] - s.truth().p_W);

  EventResult out;
  SwingTrajectory swing;
  int step = -1;  // swings begun
  bool was_stance = true, truth_prev = true;
  double seek_z = foot0_B.z(), t_liftoff = 1e9;
  bool sched_checked = false;
  for (int k = 0; k < 1300; ++k) {
    const double t = k * s.dt_s();
    const LegSchedule ls = gait.leg(kLeg);
    const GaitEventState ev = est.estimate().events[kLeg];
    if (!ls.stance && was_stance) {  // lift-off: plan the swing to the assumed ground
      ++step;
      if (step == 1) t_liftoff = t;
      const Eigen::Vector3d q(s.sensors().q[0], s.sensors().q[1], s.sensors().q[2]);
      Eigen::Vector3d target = foot0_B + Eigen::Vector3d(step == 1 ? kStepForward : 0.0, 0.0, 0.0);
      swing.set(foot_position_body(model.legs[kLeg], q), target, kApex, ls.swing_duration_s);
    }
    if (ls.stance && !was_stance && step == 1) out.t_sched_td = t;
    was_stance = ls.stance;

    // Front-right command.
    LegReference ref;
    const Eigen::Vector3d q(s.sensors().q[0], s.sensors().q[1], s.sensors().q[2]);
    const Eigen::Vector3d qd(s.sensors().qd[0], s.sensors().qd[1], s.sensors().qd[2]);
    const bool contact_seen = est.estimate().contact[kLeg].contact;
    if (ev.action == LegAction::kSwing) {
      const SwingSample sw = swing.at(ls.subphase);
      ref.mode = LegMode::kSwing;
      ref.p_ref_B = sw.p;
      ref.v_ref_B = sw.v;
      ref.a_ref_B = sw.a;
      seek_z = sw.p.z();
    } else if (ev.action == LegAction::kSeekGround || !contact_seen) {
      // Late, or scheduled stance not yet confirmed: reach down from the end of the swing, carry no force.
      seek_z -= kSeekSpeed * s.dt_s();
      ref.mode = LegMode::kSwing;
      ref.p_ref_B = Eigen::Vector3d(swing.target().x(), swing.target().y(), seek_z);
      ref.v_ref_B = Eigen::Vector3d(0.0, 0.0, -kSeekSpeed);
      if (step < 0) ref.p_ref_B.head<2>() = foot0_B.head<2>();
    } else {
      ref.mode = LegMode::kStance;
      ref.f_grf_B = R_WB.transpose() * Eigen::Vector3d(0.0, 0.0, kStanceForce);
      seek_z = foot_position_body(model.legs[kLeg], q).z();
    }
    LegCommand cmd;
    EXPECT_TRUE(lc.update_leg(kLeg, ref, q, qd, R_WB, &cmd)) << lc.last_error();
    double tau[12];
    pd.compute(s.sensors().q, s.sensors().qd, q_stand, ff.data(), tau);
    for (int j = 0; j < 3; ++j) {
      const JointCommand& c = cmd.joint[j];
      tau[j] = c.kp * (c.q_des - q[j]) + c.kd * (c.qd_des - qd[j]) + c.tau_ff;
    }
    EXPECT_EQ(s.step(tau), sim::StepStatus::kOk) << s.last_error();
    gait.update(s.dt_s());

    // Estimator with the schedule of the next tick (the one the sensors belong to).
    StateEstimatorInput in = estimator_input(s);
    for (int i = 0; i < 4; ++i) {
      const LegSchedule li = gait.leg(i);
      in.scheduled_stance[i] = i == kLeg ? li.stance : true;
      in.subphase[i] = i == kLeg ? li.subphase : 0.5;
    }
    const GaitEvent before = est.estimate().events[kLeg].event;
    EXPECT_TRUE(est.update(in));
    const GaitEvent now = est.estimate().events[kLeg].event;
    const double t_now = s.time_s();
    const bool truth_contact = s.truth().contact[kLeg];
    if (step == 1 && t_now > t_liftoff + 0.05 && truth_contact && !truth_prev && out.t_true_td < 0)
      out.t_true_td = t_now;
    if (step == 1 && out.t_sched_td > 0 && !sched_checked) {  // the first tick of the scheduled stance
      out.truth_contact_at_sched = truth_contact;
      sched_checked = true;
    }
    truth_prev = truth_contact;
    for (int i = 1; i < 4; ++i)
      if (est.estimate().events[i].event != GaitEvent::kNormal) ++out.false_events;
    if (now == before) continue;
    if (step == 1 && now == GaitEvent::kEarlyContact && out.t_early < 0)
      out.t_early = t_now;
    else if (step == 1 && now == GaitEvent::kLateContact && out.t_late < 0)
      out.t_late = t_now;
    else if (step == 1 && before == GaitEvent::kLateContact && now == GaitEvent::kNormal && out.t_late_cleared < 0)
      out.t_late_cleared = t_now;
    else if (!(step == 1 && before == GaitEvent::kEarlyContact && now == GaitEvent::kNormal)) {
      ++out.false_events;
      std::printf("unexpected %s -> %s at %.3f s (step %d)\n", gait_event_name(before), gait_event_name(now),
                  t_now, step);
    }
  }
  return out;
}

}  // namespace

TEST(ContactEstimationInSimulator, EarlyTouchdownOnRaisedBlock) {
  // A 4 cm block where the front-right foot lands on its second step.
  const RobotModel& model = mini();
  sim::Scenario sc;
  sc.terrain = sim::TerrainType::kBlocks;
  const Eigen::Vector3d foot = foot_position_body(model.legs[kLeg], model.legs[kLeg].q_stand);
  sc.blocks.push_back({Eigen::Vector3d(foot.x() + kStepForward, foot.y(), 0.02), Eigen::Vector3d(0.10, 0.10, 0.04), 0.0});
  const EventResult r = run_step(sc, 0.0);
  std::printf("[ measured ] early touchdown (4 cm block): true %.3f s (scheduled %.3f s), flagged %.3f s: "
              "%.1f ms after the true event; %d false events\n",
              r.t_true_td, r.t_sched_td, r.t_early, 1e3 * (r.t_early - r.t_true_td), r.false_events);
  ASSERT_GT(r.t_true_td, 0.0);
  ASSERT_GT(r.t_sched_td, 0.0);
  EXPECT_LT(r.t_true_td, r.t_sched_td - 0.02);  // really early
  EXPECT_TRUE(r.truth_contact_at_sched);
  ASSERT_GT(r.t_early, 0.0);
  EXPECT_GE(r.t_early, r.t_true_td);
  EXPECT_LE(r.t_early - r.t_true_td, 0.020);
  EXPECT_EQ(r.false_events, 0);
}

TEST(ContactEstimationInSimulator, LateTouchdownInHole) {
  // The robot stands on a 4 cm platform with a 10 cm square hole (4 cm deep) where the front-right foot lands
  // on its second step.
  const RobotModel& model = mini();
  const Eigen::Vector3d foot = foot_position_body(model.legs[kLeg], model.legs[kLeg].q_stand);
  const double hx = foot.x() + kStepForward, hy = foot.y(), half = 0.05, h = 0.04, size = 2.0;
  sim::Scenario sc;
  sc.terrain = sim::TerrainType::kBlocks;
  auto box = [&](double x0, double x1, double y0, double y1) {
    sc.blocks.push_back({Eigen::Vector3d(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * h),
                         Eigen::Vector3d(x1 - x0, y1 - y0, h), 0.0});
  };
  box(-size, hx - half, -size, size);
  box(hx + half, size, -size, size);
  box(hx - half, hx + half, -size, hy - half);
  box(hx - half, hx + half, hy + half, size);
  const EventResult r = run_step(sc, h);
  std::printf("[ measured ] late touchdown (4 cm hole): scheduled %.3f s, late flagged %.3f s (%.1f ms after); "
              "true touchdown %.3f s, detected %.3f s: %.1f ms after the true event; %d false events\n",
              r.t_sched_td, r.t_late, 1e3 * (r.t_late - r.t_sched_td), r.t_true_td, r.t_late_cleared,
              1e3 * (r.t_late_cleared - r.t_true_td), r.false_events);
  ASSERT_GT(r.t_sched_td, 0.0);
  EXPECT_FALSE(r.truth_contact_at_sched);
  ASSERT_GT(r.t_true_td, r.t_sched_td);
  ASSERT_GT(r.t_late, 0.0);
  EXPECT_LE(r.t_late - r.t_sched_td, 0.020);
  ASSERT_GT(r.t_late_cleared, 0.0);
  EXPECT_LE(std::fabs(r.t_late_cleared - r.t_true_td), 0.020);
  EXPECT_EQ(r.false_events, 0);
}

TEST(LegForceObserverInSimulator, FreeLegShowsNoContactForceWhereTheStaticEstimateReadsTheTorque) {
  // A fixed-base leg in the air driven by large sinusoidal torques: no external force acts.  The static
  // estimate -(J^T)^-1 tau reads the torque as force; the momentum observer stays near zero except for the
  // model mismatch: the simulator adds the knee's reflected rotor inertia to the shank body (coupling hip and
  // knee), the model's leg_mass_matrix to the knee diagonal only.  With the simulator's matrix the same
  // observer gives 0.08 N RMS here; with the model's it is a few N.
  const RobotModel& model = mini();
  sim::SimOptions opt;
  opt.fixed_base = true;
  opt.fixed_base_height_m = 0.6;
  sim::Simulator s(model, sim::Scenario{}, 1, opt);
  const sim::JointPd pd(model, sim::JointPdGains{40.0, 1.0});
  LegForceObserver obs(model.legs[kLeg], LegForceObserverParams{});
  const std::array<double, 12> q0 = s.sensors().q;
  double sum_obs2 = 0, sum_static2 = 0;
  int n = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * s.dt_s();
    std::array<double, 12> q_des = q0;
    q_des[1] += 0.4 * std::sin(2 * M_PI * 2.0 * t);
    q_des[2] += 0.5 * std::sin(2 * M_PI * 3.0 * t);
    double tau[12];
    pd.compute(s.sensors().q, s.sensors().qd, q_des, nullptr, tau);
    ASSERT_EQ(s.step(tau), sim::StepStatus::kOk);
    const Eigen::Vector3d q(s.sensors().q[0], s.sensors().q[1], s.sensors().q[2]);
    const Eigen::Vector3d qd(s.sensors().qd[0], s.sensors().qd[1], s.sensors().qd[2]);
    const Eigen::Vector3d ta(s.truth().tau_applied[0], s.truth().tau_applied[1], s.truth().tau_applied[2]);
    ASSERT_TRUE(obs.update(s.dt_s(), q, qd, ta, s.sensors().accel_B));
    ASSERT_FALSE(s.truth().contact[kLeg]);
    if (k < 200) continue;
    sum_obs2 += estimate_foot_force_W(model.legs[kLeg], q, -obs.tau_ext(), Eigen::Matrix3d::Identity()).squaredNorm();
    sum_static2 += estimate_foot_force_W(model.legs[kLeg], q, ta, Eigen::Matrix3d::Identity()).squaredNorm();
    ++n;
  }
  const double rms_obs = std::sqrt(sum_obs2 / n), rms_static = std::sqrt(sum_static2 / n);
  std::printf("[ measured ] free leg, no contact: force estimate RMS %.2f N (observer) vs %.2f N (static)\n", rms_obs,
              rms_static);
  EXPECT_LT(rms_obs, 0.75 * rms_static);
  EXPECT_LT(rms_obs, 5.0);
  EXPECT_FALSE(obs.update(0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                          Eigen::Vector3d::Zero()));
  EXPECT_FALSE(obs.update(0.001, Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                          Eigen::Vector3d::Zero()));
}
