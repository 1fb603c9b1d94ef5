// Swing trajectory shape, stance torques J^T f, leg dynamics consistency, safety of the joint commands.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "legctl/leg_controller.h"
#include "legctl/leg_dynamics.h"
#include "legctl/swing_trajectory.h"

using namespace cheetah;

namespace {
RobotModel mini() { return load_robot_model("config/robots/mini_cheetah.yaml"); }
}  // namespace

TEST(SwingTrajectory, EndpointsApexAndVelocities) {
  SwingTrajectory s;
  const Eigen::Vector3d p0(0.10, -0.12, -0.28), pf(0.22, -0.10, -0.25);
  s.set(p0, pf, 0.07, 0.3);
  const SwingSample a = s.at(0.0), b = s.at(1.0), m = s.at(0.5);
  EXPECT_LT((a.p - p0).norm(), 1e-15);
  EXPECT_LT((b.p - pf).norm(), 1e-15);
  EXPECT_LT(a.v.norm(), 1e-12);
  EXPECT_LT(b.v.norm(), 1e-12);
  EXPECT_NEAR(m.p.z(), std::max(p0.z(), pf.z()) + 0.07, 1e-15);
  EXPECT_NEAR(m.v.z(), 0.0, 1e-12);
  EXPECT_LT((m.p.head<2>() - 0.5 * (p0 + pf).head<2>()).norm(), 1e-15);
  double zmax = -1e9;
  for (int k = 0; k <= 1000; ++k) zmax = std::max(zmax, s.at(k / 1000.0).p.z());
  EXPECT_NEAR(zmax, s.apex_z(), 1e-12);  // the apex is the highest point
  // Velocity and acceleration against finite differences of position in time.
  const double T = 0.3, h = 1e-6;
  for (double sv : {0.1, 0.3, 0.49, 0.51, 0.8}) {
    const SwingSample c = s.at(sv), up = s.at(sv + h / T), dn = s.at(sv - h / T);
    EXPECT_LT((c.v - (up.p - dn.p) / (2 * h)).norm(), 1e-6) << sv;
    EXPECT_LT((c.a - (up.v - dn.v) / (2 * h)).norm(), 1e-4) << sv;
  }
  EXPECT_THROW(s.set(p0, pf, -0.1, 0.3), std::invalid_argument);
  EXPECT_THROW(s.set(p0, pf, 0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(s.set(Eigen::Vector3d(NAN, 0, 0), pf, 0.1, 0.3), std::invalid_argument);
}

TEST(LegController, StanceTorqueIsJTransposeOfFootForce) {
  const RobotModel m = mini();
  LegController lc(m);
  const Eigen::Vector3d q(0.05, -0.75, 1.55), qd(0.1, -0.2, 0.3);
  LegReference ref;
  ref.mode = LegMode::kStance;
  ref.f_grf_B = Eigen::Vector3d(4.0, -2.0, 30.0);  // ground pushing the robot up
  for (int leg = 0; leg < 4; ++leg) {
    LegCommand cmd;
    ASSERT_TRUE(lc.update_leg(leg, ref, q, qd, Eigen::Matrix3d::Identity(), &cmd));
    const Eigen::Matrix3d J = foot_jacobian(m.legs[leg], q);
    const Eigen::Vector3d expected = J.transpose() * (-ref.f_grf_B);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(cmd.joint[j].tau_ff, expected[j], 1e-12);
      EXPECT_EQ(cmd.joint[j].kp, 0.0);
    }
    // Virtual work: the foot pushes with -f_grf, so tau . dq = (-f_grf) . J dq.
    const Eigen::Vector3d dq(1e-3, -2e-3, 1.5e-3);
    const Eigen::Vector3d tau(cmd.joint[0].tau_ff, cmd.joint[1].tau_ff, cmd.joint[2].tau_ff);
    EXPECT_NEAR(tau.dot(dq), (-ref.f_grf_B).dot(J * dq), 1e-12);
    // A supporting force needs the knee to push (positive torque against the knee's folding).
  }
}

TEST(LegController, TorquesAreClampedAndNeverNaN) {
  const RobotModel m = mini();
  LegController lc(m);
  const Eigen::Vector3d q(0.0, -0.8, 1.6), qd = Eigen::Vector3d::Zero();
  LegReference ref;
  ref.mode = LegMode::kStance;
  ref.f_grf_B = Eigen::Vector3d(0, 0, 5000.0);
  LegCommand cmd;
  ASSERT_TRUE(lc.update_leg(1, ref, q, qd, Eigen::Matrix3d::Identity(), &cmd));
  EXPECT_TRUE(cmd.saturated);
  for (int j = 0; j < 3; ++j) EXPECT_LE(std::fabs(cmd.joint[j].tau_ff), m.legs[1].tau_max[j] + 1e-12);

  ref.f_grf_B.x() = NAN;
  EXPECT_FALSE(lc.update_leg(1, ref, q, qd, Eigen::Matrix3d::Identity(), &cmd));
  EXPECT_TRUE(cmd.fault);
  EXPECT_NE(std::string(lc.last_error()).find("non-finite"), std::string::npos);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(cmd.joint[j].tau_ff, 0.0);
    EXPECT_EQ(cmd.joint[j].kp, 0.0);
    EXPECT_GT(cmd.joint[j].kd, 0.0);
    EXPECT_EQ(cmd.joint[j].q_des, q[j]);
  }
  Eigen::Vector3d q_bad = q;
  q_bad[2] = INFINITY;
  ref.f_grf_B.x() = 0.0;
  EXPECT_FALSE(lc.update_leg(1, ref, q_bad, qd, Eigen::Matrix3d::Identity(), &cmd));
  for (int j = 0; j < 3; ++j) EXPECT_TRUE(std::isfinite(cmd.joint[j].q_des));
  EXPECT_FALSE(lc.update_leg(9, ref, q, qd, Eigen::Matrix3d::Identity(), &cmd));
}

TEST(LegController, SwingGainsScaleWithOperationalSpaceInertia) {
  // At the reference with zero velocity error and feed-forward off, tau = J^T Kp dp with Kp_jj = w^2 Lambda_jj.
  const RobotModel m = mini();
  LegControllerParams p;
  p.feedforward = false;
  LegController lc(m, p);
  const Eigen::Vector3d q(0.1, -0.9, 1.7), qd = Eigen::Vector3d::Zero();
  LegReference ref;
  ref.mode = LegMode::kSwing;
  const Eigen::Vector3d dp(0.003, -0.002, 0.004);
  ref.p_ref_B = foot_position_body(m.legs[0], q) + dp;
  LegCommand cmd;
  ASSERT_TRUE(lc.update_leg(0, ref, q, qd, Eigen::Matrix3d::Identity(), &cmd));
  const Eigen::Vector3d lam = foot_op_space_inertia(m.legs[0], q).diagonal();
  const Eigen::Vector3d expected =
      foot_jacobian(m.legs[0], q).transpose() * (p.omega_swing * p.omega_swing * lam).cwiseProduct(dp);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(cmd.joint[j].tau_ff, expected[j], 1e-9);
  // The joint reference is the inverse kinematics of the foot reference.
  Eigen::Vector3d q_ik(cmd.joint[0].q_des, cmd.joint[1].q_des, cmd.joint[2].q_des);
  EXPECT_LT((foot_position_body(m.legs[0], q_ik) - ref.p_ref_B).norm(), 1e-9);
}

TEST(LegDynamics, GravityHoldsAndEnergyIsConserved) {
  const RobotModel m = mini();
  const LegParams& leg = m.legs[2];
  const Eigen::Vector3d g_B(0, 0, -9.81);
  // Energy of the free leg (tau = 0) integrated with RK4: M qdd = -C qd - G.
  auto accel = [&](const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
    return Eigen::Vector3d(leg_mass_matrix(leg, q).ldlt().solve(-leg_coriolis_torque(leg, q, qd) -
                                                                leg_gravity_torque(leg, q, g_B)));
  };
  auto energy = [&](const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
    return 0.5 * qd.dot(leg_mass_matrix(leg, q) * qd) + leg_potential_energy(leg, q, g_B);
  };
  Eigen::Vector3d q(0.3, -0.5, 1.2), qd(2.0, -3.0, 4.0);
  const double e0 = energy(q, qd);
  const double h = 2e-4;
  double emax = 0;
  for (int k = 0; k < 2500; ++k) {
    const Eigen::Vector3d k1q = qd, k1v = accel(q, qd);
    const Eigen::Vector3d k2q = qd + 0.5 * h * k1v, k2v = accel(q + 0.5 * h * k1q, qd + 0.5 * h * k1v);
    const Eigen::Vector3d k3q = qd + 0.5 * h * k2v, k3v = accel(q + 0.5 * h * k2q, qd + 0.5 * h * k2v);
    const Eigen::Vector3d k4q = qd + h * k3v, k4v = accel(q + h * k3q, qd + h * k3v);
    q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    emax = std::max(emax, std::fabs(energy(q, qd) - e0));
  }
  const double scale = 0.5 * Eigen::Vector3d(2, -3, 4).dot(leg_mass_matrix(leg, Eigen::Vector3d(0.3, -0.5, 1.2)) *
                                                          Eigen::Vector3d(2, -3, 4));
  EXPECT_LT(emax, 1e-4 * scale) << "kinetic energy scale " << scale << " J";
  // The gravity torque is the torque of the link weights: check one link against r x F about the knee axis.
  const Eigen::Vector3d qs(0.0, -0.8, 1.6);
  Eigen::Vector3d c[3];
  leg_link_coms_hip(leg, qs, c);
  const Eigen::Vector3d knee = Eigen::Vector3d(0.0, leg.side * leg.l_abad, 0.0) +
                               Eigen::AngleAxisd(qs[1], Eigen::Vector3d::UnitY()) *
                                   Eigen::Vector3d(0.0, leg.side * leg.knee_y_offset, -leg.l_hip);
  const double knee_torque_of_weight = ((c[2] - knee).cross(leg.shank.mass * g_B)).y();
  EXPECT_NEAR(leg_gravity_torque(leg, qs, g_B)[2], -knee_torque_of_weight, 1e-6);
}

// G, C qd and the kinetic-energy gradient are exact derivatives of the link description; central differences
// of U and M (h = 1e-5: truncation ~1e-10, rounding ~1e-11 relative) must agree with them on every leg.
TEST(LegDynamics, DerivativesMatchCentralDifferences) {
  const RobotModel m = mini();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1e-5;
  double worst = 0.0;
  for (const LegParams& leg : m.legs)
    for (int n = 0; n < 50; ++n) {
      const Eigen::Vector3d q(0.6 * u(rng), -0.8 + 1.2 * u(rng), 1.5 + 1.0 * u(rng));
      const Eigen::Vector3d qd(10 * u(rng), 20 * u(rng), 20 * u(rng)), g_B(3 * u(rng), 3 * u(rng), -9.81);
      Eigen::Matrix3d dM[3];
      Eigen::Vector3d G, grad;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(k);
        dM[k] = (leg_mass_matrix(leg, q + e) - leg_mass_matrix(leg, q - e)) / (2 * h);
        G[k] = (leg_potential_energy(leg, q + e, g_B) - leg_potential_energy(leg, q - e, g_B)) / (2 * h);
        grad[k] = 0.5 * qd.dot(dM[k] * qd);
      }
      const Eigen::Vector3d coriolis = (dM[0] * qd[0] + dM[1] * qd[1] + dM[2] * qd[2]) * qd - grad;
      const auto rel = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
        return (a - b).norm() / std::max(b.norm(), 1e-3);
      };
      worst = std::max({worst, rel(leg_gravity_torque(leg, q, g_B), G),
                        rel(leg_kinetic_energy_gradient(leg, q, qd), grad), rel(leg_coriolis_torque(leg, q, qd), coriolis)});
      // The frame forms are the same functions.
      const LegLinkFrames f = leg_link_frames(leg, q);
      EXPECT_EQ(leg_coriolis_torque(leg, f, qd), leg_coriolis_torque(leg, q, qd));
      EXPECT_EQ(leg_mass_matrix(leg, f), leg_mass_matrix(leg, q));
    }
  std::printf("[ measured ] leg dynamics vs central differences: largest relative difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-7);
}

TEST(LegController, StraightKneeKeepsGainsBoundedAndJointTargetsInLimits) {
  // At a straight knee Lambda is unbounded along the leg; the capped inertia keeps Kp = w^2 Lambda finite
  // and small, so a 1 cm error does not saturate the motors.
  const RobotModel m = mini();
  LegController lc(m);
  const Eigen::Vector3d q(0.0, 0.0, 1e-7), qd = Eigen::Vector3d::Zero();
  LegReference ref;
  ref.mode = LegMode::kSwing;
  ref.p_ref_B = foot_position_body(m.legs[2], q) + Eigen::Vector3d(0.0, 0.0, 0.01);
  LegCommand cmd;
  ASSERT_TRUE(lc.update_leg(2, ref, q, qd, Eigen::Matrix3d::Identity(), &cmd)) << lc.last_error();
  EXPECT_FALSE(cmd.saturated);
  const double bound = lc.params().omega_swing * lc.params().omega_swing * lc.params().lambda_max_kg * 0.01 *
                           (m.legs[2].l_hip + m.legs[2].l_knee) + 20.0;  // feedback + gravity
  for (int j = 0; j < 3; ++j) {
    EXPECT_TRUE(std::isfinite(cmd.tau_unclamped[j]));
    EXPECT_LT(std::fabs(cmd.tau_unclamped[j]), bound);
  }
  // A reference beyond the joint range: q_des stays inside [q_min, q_max], qd_des inside +-qd_max.
  ref.p_ref_B = m.legs[2].hip_B + Eigen::Vector3d(0.0, -0.05, 0.25);  // above the hip
  ref.v_ref_B = Eigen::Vector3d(0.0, 0.0, 1e3);
  ASSERT_TRUE(lc.update_leg(2, ref, Eigen::Vector3d(0.0, -0.8, 1.6), qd, Eigen::Matrix3d::Identity(), &cmd));
  for (int j = 0; j < 3; ++j) {
    EXPECT_GE(cmd.joint[j].q_des, m.legs[2].q_min[j]);
    EXPECT_LE(cmd.joint[j].q_des, m.legs[2].q_max[j]);
    EXPECT_LE(std::fabs(cmd.joint[j].qd_des), m.legs[2].qd_max[j]);
  }
}

TEST(LegController, BadLegIndexGivesThePassiveCommand) {
  const RobotModel m = mini();
  LegController lc(m);
  LegReference ref;
  ref.mode = LegMode::kStance;
  ref.f_grf_B = Eigen::Vector3d(0, 0, 30);
  const Eigen::Vector3d q(0.0, -0.8, 1.6);
  LegCommand cmd;
  cmd.joint[0].tau_ff = 99.0;
  EXPECT_FALSE(lc.update_leg(4, ref, q, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), &cmd));
  EXPECT_TRUE(cmd.fault);
  EXPECT_NE(std::string(lc.last_error()).find("out of range"), std::string::npos);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(cmd.joint[j].tau_ff, 0.0);
    EXPECT_EQ(cmd.joint[j].kp, 0.0);
  }
  EXPECT_FALSE(lc.update_leg(0, ref, q, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), nullptr));
}
