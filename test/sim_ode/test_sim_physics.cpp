// Physics sanity of the ODE simulator: each test checks a law the robustness experiments rely on.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.h"

using namespace cheetah;
using namespace cheetah::sim;
using cheetah::sim::testing::hold_stance;
using cheetah::sim::testing::mini_cheetah;

namespace {
const double kZero[12] = {0};
constexpr double kG = 9.81;
}  // namespace

TEST(SimPhysics, FreeFallMatchesGravity) {
  Scenario sc;
  sc.initial.drop_height_m = 3.0;
  Simulator sim(mini_cheetah(), sc, 1);
  const Eigen::Vector3d c0 = sim.truth().com_W;
  const double z0 = c0.z(), h = sim.dt_s();
  const int n = 300;
  for (int k = 0; k < n; ++k) ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
  const double t = n * h;
  // ODE integrates semi-implicitly (v first, then x with the new v): x_n = x_0 - g h^2 n (n + 1) / 2.
  EXPECT_NEAR(sim.truth().com_W.z(), z0 - kG * h * h * n * (n + 1) / 2.0, 1e-9);
  EXPECT_NEAR(sim.truth().com_W.z(), z0 - 0.5 * kG * t * t, 0.5 * kG * h * t + 1e-9);
  EXPECT_NEAR(sim.truth().v_com_W.z(), -kG * t, 1e-9);
  EXPECT_LT((sim.truth().com_W - c0).head<2>().norm(), 1e-9);
  // Free fall: the accelerometer's specific force is (nearly) zero; internal leg motion only.
  EXPECT_LT(sim.sensors().accel_B.norm(), 0.5);
  for (bool c : sim.truth().contact) EXPECT_FALSE(c);
}

TEST(SimPhysics, AccelerometerReadsSpecificForceAtRest) {
  Simulator sim(mini_cheetah(), Scenario{}, 1);
  hold_stance(sim, 1500);
  ASSERT_TRUE(sim.ok()) << sim.last_error();
  const Eigen::Vector3d a = sim.sensors().accel_B;
  EXPECT_NEAR(a.z(), kG, 0.05);
  EXPECT_LT(a.head<2>().norm(), 0.05);
  EXPECT_LT(sim.sensors().gyro_B.norm(), 1e-3);
}

namespace {
// The trunk box alone on a slope of `deg` degrees, aligned with it; returns its displacement along the
// slope after `seconds` and the acceleration fitted over the second half.
struct SlideResult {
  double distance_m, accel_m_s2;
};
SlideResult slide(double deg, double mu, FrictionModel fm, double seconds) {
  Scenario sc;
  sc.terrain = TerrainType::kSlope;
  sc.slope_angle_rad = deg * M_PI / 180.0;
  sc.ground.mu = mu;
  sc.friction = fm;
  SimOptions opt;
  opt.with_legs = false;
  Simulator sim(mini_cheetah(), sc, 1, opt);
  const Eigen::Vector3d down_slope = sim::testing::rest_trunk_on_slope(sim, sc.slope_angle_rad, 0.0);
  const Eigen::Vector3d p0 = sim.truth().p_W;
  const int steps = static_cast<int>(seconds / sim.dt_s());
  double s_mid = 0, t_mid = 0, v_mid = 0;
  for (int k = 0; k < steps; ++k) {
    EXPECT_EQ(sim.step(kZero), StepStatus::kOk);
    if (k == steps / 2) {
      s_mid = (sim.truth().p_W - p0).dot(down_slope);
      v_mid = sim.truth().v_W.dot(down_slope);
      t_mid = sim.time_s();
    }
  }
  const double s_end = (sim.truth().p_W - p0).dot(down_slope), v_end = sim.truth().v_W.dot(down_slope);
  (void)s_mid;
  return {s_end, (v_end - v_mid) / (sim.time_s() - t_mid)};
}
}  // namespace

TEST(SimPhysics, BlockOnSlopeSlidesIffMuBelowTanAngle) {
  const double deg = 20.0, tan_a = std::tan(deg * M_PI / 180);  // 0.364
  const double a = deg * M_PI / 180;
  for (double mu : {0.25, 0.32, 0.40, 0.50}) {
    const SlideResult r = slide(deg, mu, FrictionModel::kPyramid, 1.0);
    if (mu < tan_a) {
      const double expected = kG * (std::sin(a) - mu * std::cos(a));
      EXPECT_GT(r.distance_m, 0.05) << "mu " << mu;
      EXPECT_NEAR(r.accel_m_s2, expected, 0.03 * expected + 0.01) << "mu " << mu;
    } else {
      EXPECT_LT(std::abs(r.distance_m), 1e-3) << "mu " << mu;
    }
  }
  // The inscribed cone uses mu / sqrt(2): 0.45 / 1.414 = 0.318 < tan 20 deg, so it slides.
  EXPECT_GT(slide(deg, 0.45, FrictionModel::kInscribedCone, 1.0).distance_m, 0.02);
  EXPECT_LT(std::abs(slide(deg, 0.45, FrictionModel::kPyramid, 1.0).distance_m), 1e-3);
}

TEST(SimPhysics, ImpulseOnFloatingRobotChangesCentreOfMassVelocityByJOverTotalMass) {
  SimOptions opt;
  opt.gravity = false;
  Scenario sc;
  sc.initial.drop_height_m = 1.0;
  Simulator sim(mini_cheetah(), sc, 1, opt);
  const Eigen::Vector3d J(2.0, -1.0, 0.5), point_B(0.1, 0.03, 0.02);
  const Eigen::Vector3d v0 = sim.truth().v_com_W;
  sim.apply_trunk_impulse(J, point_B);
  ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
  const double M = sim.total_mass_kg();  // 3.3 + 4 (0.54 + 0.634 + 0.064) = 8.252 kg
  EXPECT_NEAR(M, mini_cheetah().multibody_mass(), 1e-12);
  EXPECT_LT((sim.truth().v_com_W - v0 - J / M).norm(), 1e-9 * J.norm() / M + 1e-12);
  // Momentum stays put afterwards (no external force).
  const Eigen::Vector3d v1 = sim.truth().v_com_W;
  for (int k = 0; k < 100; ++k) ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
  EXPECT_LT((sim.truth().v_com_W - v1).norm(), 1e-9);
}

TEST(SimPhysics, ImpulseOnTrunkAloneChangesItsVelocityByJOverTrunkMass) {
  SimOptions opt;
  opt.gravity = false;
  opt.with_legs = false;
  Scenario sc;
  sc.initial.drop_height_m = 1.0;
  Simulator sim(mini_cheetah(), sc, 1, opt);
  const Eigen::Vector3d J(1.0, 0.5, -0.3), point_B(0.15, 0.0, 0.05);
  sim.apply_trunk_impulse(J, point_B);
  ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
  const double m = mini_cheetah().trunk.mass;
  EXPECT_LT((sim.truth().v_W - J / m).norm(), 1e-9);
  // Angular: I dw = r x J (body frame, identity orientation before the push; one step of rotation after).
  const Eigen::Vector3d dw = mini_cheetah().trunk.inertia.inverse() * point_B.cross(J);
  EXPECT_LT((sim.truth().omega_B - dw).norm(), 1e-3 * dw.norm());
}

TEST(SimPhysics, StandingFootForcesSumToWeight) {
  Simulator sim(mini_cheetah(), Scenario{}, 1);
  hold_stance(sim, 2000);
  ASSERT_TRUE(sim.ok()) << sim.last_error();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int l = 0; l < 4; ++l) {
    EXPECT_TRUE(sim.truth().contact[l]);
    EXPECT_GT(sim.truth().f_foot_W[l].z(), 0.0);
    sum += sim.truth().f_foot_W[l];
  }
  const double weight = sim.total_mass_kg() * kG;
  EXPECT_NEAR(sum.z(), weight, 0.02 * weight);
  EXPECT_LT(sum.head<2>().norm(), 0.02 * weight);
  EXPECT_NEAR(sim.truth().p_W.z(), mini_cheetah().nominal_body_height, 0.01);
  EXPECT_LT(sim.truth().max_penetration_m, 0.005);
}

TEST(SimPhysics, CompliantGroundStiffnessMapsToPenetration) {
  // The trunk box resting on four corner contacts of stiffness k sinks m g / (4 k).
  for (double k : {2.0e4, 1.0e5}) {
    Scenario sc;
    sc.ground.stiffness_N_per_m = k;
    sc.ground.damping_Ns_per_m = 300.0;
    SimOptions opt;
    opt.with_legs = false;
    Simulator sim(mini_cheetah(), sc, 1, opt);
    for (int i = 0; i < 2000; ++i) ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
    const double sink = mini_cheetah().trunk_size.z() / 2 - sim.truth().p_W.z();
    const double expected = mini_cheetah().trunk.mass * kG / (4 * k);
    EXPECT_NEAR(sink, expected, 0.05 * expected) << "k " << k;
  }
}

TEST(SimPhysics, SameSeedSameTrajectoryDifferentSeedDifferentNoise) {
  Scenario sc = load_scenario("config/scenarios/rough.yaml");
  sc.noise.accel_noise_std = 0.1;
  sc.noise.gyro_noise_std = 0.01;
  auto run = [&](uint64_t seed, SimOptions opt) {
    Simulator sim(mini_cheetah(), sc, seed, opt);
    std::vector<double> trace;
    sim.apply_trunk_impulse({0.5, 0.3, 0}, {0.1, 0, 0});
    for (int k = 0; k < 400; ++k) {
      double tau[12];
      for (int i = 0; i < 12; ++i) tau[i] = 2.0 * std::sin(0.01 * k + i);
      EXPECT_EQ(sim.step(tau), StepStatus::kOk);
      for (int i = 0; i < 3; ++i) trace.push_back(sim.truth().p_W[i]);
      for (int i = 0; i < 12; ++i) trace.push_back(sim.truth().q[i]);
      for (int i = 0; i < 3; ++i) trace.push_back(sim.sensors().accel_B[i]);
    }
    return trace;
  };
  for (StepSolver solver : {StepSolver::kDantzig, StepSolver::kQuickStep}) {
    SimOptions opt;
    opt.solver = solver;
    const auto a = run(7, opt), b = run(7, opt), c = run(8, opt);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
  }
  // reset() replays the same trajectory.
  Simulator sim(mini_cheetah(), sc, 3);
  for (int k = 0; k < 200; ++k) sim.step(kZero);
  const Eigen::Vector3d p = sim.truth().p_W;
  sim.reset();
  for (int k = 0; k < 200; ++k) sim.step(kZero);
  EXPECT_EQ(sim.truth().p_W, p);
}

TEST(SimPhysics, NonFiniteTorqueIsRefusedAndNothingAdvances) {
  Simulator sim(mini_cheetah(), Scenario{}, 1);
  ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
  const Truth before = sim.truth();
  double tau[12] = {0};
  tau[4] = std::nan("");
  EXPECT_EQ(sim.step(tau), StepStatus::kInvalidInput);
  EXPECT_NE(sim.last_error().find("tau[4]"), std::string::npos) << sim.last_error();
  tau[4] = INFINITY;
  EXPECT_EQ(sim.step(tau), StepStatus::kInvalidInput);
  EXPECT_EQ(sim.step_count(), before.step);
  EXPECT_EQ(sim.truth().p_W, before.p_W);
  EXPECT_TRUE(sim.ok());
  EXPECT_EQ(sim.step(kZero), StepStatus::kOk);
}

TEST(SimPhysics, TorquesAreClampedAtTheActuatorLimit) {
  Simulator sim(mini_cheetah(), Scenario{}, 1);
  double tau[12] = {0};
  tau[2] = 100.0;
  tau[3] = -100.0;
  ASSERT_EQ(sim.step(tau), StepStatus::kOk);
  EXPECT_DOUBLE_EQ(sim.truth().tau_applied[2], 26.0);
  EXPECT_DOUBLE_EQ(sim.truth().tau_applied[3], -17.0);
  EXPECT_EQ(sim.clamped_torque_count(), 2);
}

TEST(SimPhysics, ExplodingStateIsReportedAndLatchedNotSpread) {
  Simulator sim(mini_cheetah(), Scenario{}, 1);
  ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
  const Sensors good = sim.sensors();
  sim.apply_link_impulse(0, LegLink::kShank, {500.0, 0, 0}, {0, 0, -0.1});
  EXPECT_EQ(sim.step(kZero), StepStatus::kDiverged);
  EXPECT_FALSE(sim.ok());
  EXPECT_NE(sim.last_error().find("body 'FR "), std::string::npos) << sim.last_error();
  EXPECT_EQ(sim.step(kZero), StepStatus::kDiverged);
  // Read-outs keep the last good values.
  EXPECT_EQ(sim.sensors().accel_B, good.accel_B);
  EXPECT_TRUE(sim.truth().p_W.allFinite());
  sim.reset();
  EXPECT_TRUE(sim.ok());
  EXPECT_EQ(sim.step(kZero), StepStatus::kOk);
}

TEST(SimPhysics, JointAnglesMatchTheModelKinematics) {
  SimOptions opt;
  opt.fixed_base = true;
  Simulator sim(mini_cheetah(), Scenario{}, 1, opt);
  const std::array<double, 12> q = {0.2, -0.7, 1.4, -0.3, -1.0, 1.9, 0.1, 0.4, 0.8, -0.15, -0.2, 1.1};
  sim.set_joint_configuration(q);
  const Eigen::Matrix3d R =
      Eigen::Quaterniond(sim.truth().quat_WB[0], sim.truth().quat_WB[1], sim.truth().quat_WB[2],
                         sim.truth().quat_WB[3]).toRotationMatrix();
  const Eigen::Vector3d origin = sim.truth().p_W - R * mini_cheetah().trunk.com;
  for (int l = 0; l < 4; ++l) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(sim.truth().q[3 * l + j], q[3 * l + j], 1e-9);
    const Eigen::Vector3d qa(q[3 * l], q[3 * l + 1], q[3 * l + 2]);
    const Eigen::Vector3d expected = origin + R * foot_position_body(mini_cheetah().legs[l], qa);
    EXPECT_LT((sim.truth().p_foot_W[l] - expected).norm(), 1e-9) << "leg " << l;
  }
}

TEST(SimPhysics, FixedBaseLegAccelerationMatchesJointSpaceInertiaWithReflectedRotors) {
  SimOptions opt;
  opt.fixed_base = true;
  opt.gravity = false;
  opt.joint_friction = JointFriction::kConstraint;  // exact Coulomb: a constant F while sliding
  Simulator sim(mini_cheetah(), Scenario{}, 1, opt);
  const LegParams& leg = mini_cheetah().legs[1];
  const std::array<double, 12> q0 = sim.sensors().q;
  const Eigen::Vector3d qa(q0[3], q0[4], q0[5]);
  const Eigen::Vector3d tau_leg(3.0, 4.0, 3.0);  // well above the 0.2 N m dry friction
  double tau[12] = {0};
  for (int j = 0; j < 3; ++j) tau[3 + j] = tau_leg[j];
  const int n = 5;
  for (int k = 0; k < n; ++k) ASSERT_EQ(sim.step(tau), StepStatus::kOk);
  Eigen::Vector3d qdd;
  for (int j = 0; j < 3; ++j) qdd[j] = sim.truth().qd[3 + j] / (n * sim.dt_s());
  // Dry friction opposes the motion from rest: subtract it.
  Eigen::Vector3d tau_net = tau_leg;
  for (int j = 0; j < 3; ++j) tau_net[j] -= std::copysign(leg.dry_friction[j], qdd[j]);
  const Eigen::Vector3d expected = sim::testing::sim_leg_mass_matrix(leg, qa).ldlt().solve(tau_net);
  EXPECT_LT((qdd - expected).norm(), 0.02 * expected.norm()) << qdd.transpose() << " vs " << expected.transpose();
}

TEST(SimPhysics, ScheduledDisturbanceAndShakingPlatformRun) {
  Scenario sc = load_scenario("config/scenarios/shaking.yaml");
  Simulator sim(mini_cheetah(), sc, 1);
  hold_stance(sim, 1000);
  EXPECT_TRUE(sim.ok()) << sim.last_error();
  EXPECT_GT(sim.truth().p_W.z(), 0.15);
}
