// Contact estimation and the event FSM on a scripted leg: the front-right foot of a trotting robot steps onto
// a raised block (early touchdown) and into a hole (late touchdown).  The foot moves vertically under its hip;
// joint torques come from the ground force through tau = J^T (-f_grf), plus noise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "estimation/contact_estimator.h"
#include "estimation/gait_event_fsm.h"
#include "gait/gait_scheduler.h"
#include "model/robot_model.h"

using namespace cheetah;

namespace {

constexpr double kDt = 0.001;
constexpr double kBodyZ = 0.28;
constexpr double kApex = 0.08;          // swing apex above lift-off [m]
constexpr double kKp = 700.0, kKd = 20.0;  // swing PD pushing into an obstacle [N/m, N s/m]
constexpr double kStanceForce = 40.0;   // [N]
constexpr double kSeekSpeed = 0.5;      // late leg reaching down [m/s]

double smooth(double u) { return u * u * (3.0 - 2.0 * u); }
double smooth_d(double u) { return 6.0 * u * (1.0 - u); }

struct Outcome {
  double t_true_early = -1, t_detect_early = -1;
  double t_sched_td = -1, t_detect_late = -1;
  double t_true_late_td = -1, t_detect_late_td = -1;
  int false_events = 0;
};

// ground_for_step(k): ground height under the foot for the touchdown ending swing k (0, 1, ...).
template <class Ground>
Outcome run(Ground ground_for_step, int step_of_interest) {
  const RobotModel model = load_robot_model("config/robots/mini_cheetah.yaml");
  const LegParams& leg = model.legs[0];
  const double r = leg.foot_radius;
  const Eigen::Vector3d foot_xy = foot_position_body(leg, leg.q_stand);
  GaitScheduler sched(4);
  sched.set_gait("trot");
  ContactEstimator ce;
  GaitEventFsm fsm;
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);

  Outcome out;
  double ground = 0.0;          // current ground under the foot
  double foot_z = r;            // foot centre height, world
  double liftoff_z = r;
  bool in_contact = true;
  double contact_since = 0.0;
  bool was_stance = true;
  int swing_index = -1;
  const double T_sw = sched.leg(0).swing_duration_s;
  for (int k = 0; k < 1600; ++k) {
    const double t = k * kDt;
    const LegSchedule ls = sched.leg(0);
    if (!ls.stance && was_stance) {  // lift-off
      ++swing_index;
      liftoff_z = foot_z;
      ground = ground_for_step(swing_index);
      in_contact = false;
    }
    if (ls.stance && !was_stance && swing_index == step_of_interest) out.t_sched_td = t;
    was_stance = ls.stance;

    double f = 0.0;
    const bool pushing = ls.stance || fsm.state().action == LegAction::kStance;
    if (!ls.stance && fsm.state().action != LegAction::kStance) {
      // Swing reference: up to the apex, down to the nominal ground (the planner assumes flat ground).
      const double s = ls.subphase;
      double z_ref, zd_ref;
      if (s < 0.5) {
        z_ref = liftoff_z + (r + kApex - liftoff_z) * smooth(2 * s);
        zd_ref = (r + kApex - liftoff_z) * smooth_d(2 * s) * 2 / T_sw;
      } else {
        z_ref = r + kApex - kApex * smooth(2 * s - 1);
        zd_ref = -kApex * smooth_d(2 * s - 1) * 2 / T_sw;
      }
      const double floor_z = ground + r;
      if (z_ref <= floor_z && s > 0.1) {
        if (!in_contact) {
          in_contact = true, contact_since = t;
          if (swing_index == step_of_interest) out.t_true_early = t;
        }
        foot_z = floor_z;
        f = kKp * (floor_z - z_ref) + kKd * std::max(0.0, -zd_ref);
      } else {
        foot_z = z_ref;
        in_contact = false;
      }
    } else if (pushing) {
      const double floor_z = ground + r;
      if (!in_contact) {
        // Scheduled stance without ground yet (or still descending): reach down.
        foot_z = std::max(floor_z, foot_z - kSeekSpeed * kDt);
        if (foot_z <= floor_z + 1e-12) {
          in_contact = true, contact_since = t;
          if (swing_index == step_of_interest && t > out.t_sched_td + kDt) out.t_true_late_td = t;
        }
      }
      if (in_contact) f = kStanceForce * std::min(1.0, (t - contact_since) / 0.005 + 0.2);
    }

    // Sensors: joint angles for the foot, torques from the ground force, foot height with 1 mm noise.
    Eigen::Vector3d q;
    const Eigen::Vector3d p_B(foot_xy.x(), foot_xy.y(), foot_z - kBodyZ);
    inverse_kinematics(leg, p_B - leg.hip_B, &q);
    const Eigen::Vector3d f_grf(0.0, 0.0, f);
    Eigen::Vector3d tau = foot_jacobian(leg, q).transpose() * (-f_grf);
    for (int j = 0; j < 3; ++j) tau[j] += 0.2 * n01(rng);
    const Eigen::Vector3d f_est = estimate_foot_force_W(leg, q, tau, Eigen::Matrix3d::Identity());
    const double height = (kBodyZ + foot_position_body(leg, q).z()) - r + 0.001 * n01(rng);
    ContactEstimate e;
    ce.update_leg(ls.stance, ls.subphase, height, f_est.z(), &e);
    const GaitEvent before = fsm.state().event;
    fsm.update(kDt, ls.stance, ls.subphase, e.contact);
    const GaitEvent now = fsm.state().event;
    if (now != before) {
      const bool of_interest = swing_index == step_of_interest;
      if (now == GaitEvent::kEarlyContact && of_interest && out.t_detect_early < 0) out.t_detect_early = t;
      else if (now == GaitEvent::kLateContact && of_interest && out.t_detect_late < 0) out.t_detect_late = t;
      else if (before == GaitEvent::kLateContact && now == GaitEvent::kNormal && of_interest &&
               out.t_detect_late_td < 0)
        out.t_detect_late_td = t;
      else if (now != GaitEvent::kNormal) {
        ++out.false_events;
        std::printf("event %s at %.3f s (step %d)\n", gait_event_name(now), t, swing_index);
      }
      else if (before == GaitEvent::kEarlyContact && of_interest) {}  // back to normal at scheduled stance
      else {
        ++out.false_events;
        std::printf("back to normal from %s at %.3f s (step %d)\n", gait_event_name(before), t, swing_index);
      }
    }
    sched.update(kDt);
  }
  return out;
}

}  // namespace

TEST(ContactEstimation, PhasePriorShape) {
  PhaseContactModel m;
  EXPECT_NEAR(phase_contact_probability(m, true, 0.5), 1.0, 1e-9);
  EXPECT_NEAR(phase_contact_probability(m, false, 0.5), 0.0, 1e-9);
  EXPECT_NEAR(phase_contact_probability(m, true, 0.0), 0.5, 1e-9);
  EXPECT_NEAR(phase_contact_probability(m, false, 1.0), 0.5, 1e-9);
  ContactEstimatorParams p;
  EXPECT_NEAR(height_contact_probability(p, p.mu_zg), 0.5, 1e-12);
  EXPECT_GT(height_contact_probability(p, -0.05), 0.99);
  EXPECT_NEAR(force_contact_probability(p, p.mu_fc), 0.5, 1e-12);
  EXPECT_GT(force_contact_probability(p, 40.0), 0.99);
}

TEST(ContactEstimation, FusionEqualsStackedKalmanUpdate) {
  // The per-leg formula against the matrix form of (2.28-2.38) for F = 4 legs.
  ContactEstimatorParams p;
  ContactEstimator ce(p);
  const bool s[4] = {true, false, true, false};
  const double phi[4] = {0.1, 0.6, 0.97, 0.3}, z[4] = {0.0, 0.03, -0.01, 0.001}, fz[4] = {3.0, 25.0, 12.0, 0.0};
  Eigen::Vector4d u, z1, z2;
  Eigen::Vector4d got;
  for (int i = 0; i < 4; ++i) {
    ContactEstimate e;
    ce.update_leg(s[i], phi[i], z[i], fz[i], &e);
    u[i] = e.prior, z1[i] = e.p_height, z2[i] = e.p_force, got[i] = e.probability;
  }
  const Eigen::Matrix4d Sw = Eigen::Matrix4d::Identity() * p.sigma_phase * p.sigma_phase;
  Eigen::Matrix<double, 8, 8> Sv = Eigen::Matrix<double, 8, 8>::Zero();
  Sv.diagonal() << Eigen::Vector4d::Constant(p.sigma_pz * p.sigma_pz), Eigen::Vector4d::Constant(p.sigma_fz * p.sigma_fz);
  Eigen::Matrix<double, 8, 4> H;
  H << Eigen::Matrix4d::Identity(), Eigen::Matrix4d::Identity();
  Eigen::Matrix<double, 8, 1> zt;
  zt << z1, z2;
  const Eigen::Vector4d x_pred = u;                       // A = 0, B = I
  const Eigen::Matrix4d P_pred = Sw;
  const Eigen::Matrix<double, 4, 8> K = P_pred * H.transpose() * (H * P_pred * H.transpose() + Sv).inverse();
  const Eigen::Vector4d x = x_pred + K * (zt - H * x_pred);
  EXPECT_LT((x - got).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ContactEstimation, FootForceFromJointTorques) {
  const RobotModel model = load_robot_model("config/robots/mini_cheetah.yaml");
  const LegParams& leg = model.legs[1];
  const Eigen::Vector3d q(0.1, -0.7, 1.5);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d f_grf_W(5.0, -3.0, 40.0);
  const Eigen::Vector3d tau = foot_jacobian(leg, q).transpose() * (-(R.transpose() * f_grf_W));
  EXPECT_LT((estimate_foot_force_W(leg, q, tau, R) - f_grf_W).norm(), 1e-3);
}

TEST(ContactEstimation, FlatGroundGivesNoEvents) {
  const Outcome o = run([](int) { return 0.0; }, -5);
  EXPECT_EQ(o.false_events, 0);
}

TEST(ContactEstimation, EarlyTouchdownOnRaisedBlock) {
  const Outcome o = run([](int k) { return k == 1 ? 0.04 : 0.0; }, 1);
  ASSERT_GT(o.t_true_early, 0.0);
  ASSERT_GT(o.t_detect_early, 0.0);
  std::printf("[ measured ] early touchdown at %.3f s, detected at %.3f s (%.1f ms)\n", o.t_true_early,
              o.t_detect_early, 1e3 * (o.t_detect_early - o.t_true_early));
  EXPECT_GE(o.t_detect_early, o.t_true_early);
  EXPECT_LE(o.t_detect_early - o.t_true_early, 0.020);
  EXPECT_EQ(o.false_events, 0);
}

TEST(ContactEstimation, LateTouchdownInHole) {
  const Outcome o = run([](int k) { return k == 1 ? -0.04 : 0.0; }, 1);
  ASSERT_GT(o.t_sched_td, 0.0);
  ASSERT_GT(o.t_detect_late, 0.0);
  ASSERT_GT(o.t_true_late_td, 0.0);
  ASSERT_GT(o.t_detect_late_td, 0.0);
  std::printf("[ measured ] scheduled touchdown %.3f s, late flagged %.3f s (%.1f ms); true touchdown in the "
              "hole %.3f s, detected %.3f s (%.1f ms)\n",
              o.t_sched_td, o.t_detect_late, 1e3 * (o.t_detect_late - o.t_sched_td), o.t_true_late_td,
              o.t_detect_late_td, 1e3 * (o.t_detect_late_td - o.t_true_late_td));
  EXPECT_LE(o.t_detect_late - o.t_sched_td, 0.020);
  EXPECT_GE(o.t_detect_late_td, o.t_true_late_td);
  EXPECT_LE(o.t_detect_late_td - o.t_true_late_td, 0.020);
  EXPECT_EQ(o.false_events, 0);
}
