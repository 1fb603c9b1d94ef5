// Joints (limits, damping, friction, energy), the fixed base, both robots, disturbances (forces, link
// impulses, the schedule, initial state) and sensors (frames, bias, noise).
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.h"

using namespace cheetah;
using namespace cheetah::sim;
using cheetah::sim::testing::cheetah3;
using cheetah::sim::testing::hold_stance;
using cheetah::sim::testing::mini_cheetah;

namespace {
const double kZero[12] = {0};
constexpr double kG = 9.81;

SimOptions fixed_base_zero_g() {
  SimOptions o;
  o.fixed_base = true;
  o.gravity = false;
  return o;
}

SimOptions floating_zero_g() {
  SimOptions o;
  o.gravity = false;
  return o;
}

Scenario in_the_air() {
  Scenario sc;
  sc.initial.drop_height_m = 1.0;
  return sc;
}

// Kinetic energy of the legs of a fixed-base robot: sum of 1/2 qd^T M(q) qd.
double leg_kinetic_energy(const Simulator& sim) {
  double e = 0;
  for (int l = 0; l < 4; ++l) {
    const auto& t = sim.truth();
    const Eigen::Vector3d q(t.q[3 * l], t.q[3 * l + 1], t.q[3 * l + 2]);
    const Eigen::Vector3d qd(t.qd[3 * l], t.qd[3 * l + 1], t.qd[3 * l + 2]);
    e += 0.5 * qd.dot(sim::testing::sim_leg_mass_matrix(sim.model().legs[l], q) * qd);
  }
  return e;
}

Eigen::Vector3d momentum(const Simulator& sim) { return sim.total_mass_kg() * sim.truth().v_com_W; }
}  // namespace

// ---- joints ----

TEST(SimJoints, KneeStopsAtItsLimits) {
  Simulator sim(mini_cheetah(), Scenario{}, 1, fixed_base_zero_g());
  const LegParams& leg = mini_cheetah().legs[1];
  for (double sign : {1.0, -1.0}) {
    double tau[12] = {0};
    tau[5] = 3.0 * sign;
    double extreme = sim.truth().q[5];
    for (int k = 0; k < 800; ++k) {
      ASSERT_EQ(sim.step(tau), StepStatus::kOk) << sim.last_error();
      extreme = sign > 0 ? std::max(extreme, sim.truth().q[5]) : std::min(extreme, sim.truth().q[5]);
    }
    const double stop = sign > 0 ? leg.q_max[2] : leg.q_min[2];
    EXPECT_NEAR(sim.truth().q[5], stop, 0.01) << "sign " << sign;
    EXPECT_LT(std::abs(extreme - stop), 0.03) << "overshoot past the stop, sign " << sign;
    EXPECT_LT(std::abs(sim.truth().qd[5]), 0.05);
  }
}

TEST(SimJoints, FrictionlessUndampedLegsConserveEnergyAndDampingDissipatesItsPower) {
  // Zero gravity, trunk welded: after a kick the legs swing freely. Without damping and friction the kinetic
  // energy stays; with them it drops at the dissipated power sum b qd^2 + F qd tanh(qd / w).
  struct Case {
    double damping, friction;
  };
  for (const Case c : {Case{0.0, 0.0}, Case{0.01, 0.0}, Case{0.0, 0.03}}) {
    RobotModel m = mini_cheetah();
    for (auto& leg : m.legs)
      for (int j = 0; j < 3; ++j) {
        leg.damping[j] = c.damping;
        leg.dry_friction[j] = c.friction;
      }
    Simulator sim(m, Scenario{}, 1, fixed_base_zero_g());
    for (int l = 0; l < 4; ++l) sim.apply_link_impulse(l, LegLink::kShank, {0.04, 0.02 * (l - 1.5), 0.0}, {0, 0, -0.1});
    ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
    const double e0 = leg_kinetic_energy(sim);
    ASSERT_GT(e0, 1e-3);
    double dissipated = 0;
    for (int k = 0; k < 150; ++k) {
      for (int i = 0; i < 12; ++i) {
        const double qd = sim.truth().qd[i];
        dissipated += sim.dt_s() * (c.damping * qd * qd + c.friction * qd * std::tanh(qd / sim.options().friction_speed_rad_s));
      }
      ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
    }
    const double e1 = leg_kinetic_energy(sim);
    if (c.damping == 0 && c.friction == 0) {
      EXPECT_NEAR(e1, e0, 0.01 * e0);
    } else {
      ASSERT_GT(dissipated, 0.15 * e0) << "the case must dissipate visibly";
      EXPECT_NEAR(e0 - e1, dissipated, 0.05 * dissipated) << "damping " << c.damping << " friction " << c.friction;
    }
    // No joint reached its stop (that would exchange energy with the trunk).
    for (int i = 0; i < 12; ++i) {
      const LegParams& leg = m.legs[i / 3];
      EXPECT_GT(sim.truth().q[i], leg.q_min[i % 3] + 0.02);
      EXPECT_LT(sim.truth().q[i], leg.q_max[i % 3] - 0.02);
    }
  }
}

TEST(SimJoints, ConstraintFrictionHoldsBelowTheFrictionTorqueAndRegularisedCreeps) {
  for (JointFriction jf : {JointFriction::kConstraint, JointFriction::kRegularized}) {
    SimOptions o = fixed_base_zero_g();
    o.joint_friction = jf;
    Simulator sim(mini_cheetah(), Scenario{}, 1, o);
    const double F = mini_cheetah().legs[0].dry_friction[0];
    double tau[12] = {0};
    tau[0] = 0.75 * F;  // FR abad, below the friction torque
    const double q0 = sim.truth().q[0];
    for (int k = 0; k < 200; ++k) ASSERT_EQ(sim.step(tau), StepStatus::kOk);
    const double moved = std::abs(sim.truth().q[0] - q0);
    if (jf == JointFriction::kConstraint) {
      EXPECT_LT(moved, 1e-6);
    } else {
      // Creeps at about w atanh(0.75) = 0.097 rad/s: 0.2 s -> roughly 0.02 rad, bounded by that.
      EXPECT_GT(moved, 0.002);
      EXPECT_LT(moved, 0.2 * 0.1 * std::atanh(0.75) * 1.1);
    }
    tau[0] = 3.0 * F;  // above it: both move
    for (int k = 0; k < 100; ++k) ASSERT_EQ(sim.step(tau), StepStatus::kOk);
    EXPECT_GT(std::abs(sim.truth().q[0] - q0), moved + 0.01);
  }
}

TEST(SimJoints, FixedBaseHoldsTheTrunkUnderGravityAndLegTorques) {
  SimOptions o;
  o.fixed_base = true;
  Simulator sim(mini_cheetah(), Scenario{}, 1, o);
  const Truth t0 = sim.truth();
  EXPECT_NEAR(t0.p_W.z(), o.fixed_base_height_m, 1e-9);
  double tau[12];
  for (int k = 0; k < 500; ++k) {
    for (int i = 0; i < 12; ++i) tau[i] = 8.0 * std::sin(0.02 * k + i);
    ASSERT_EQ(sim.step(tau), StepStatus::kOk);
  }
  EXPECT_LT((sim.truth().p_W - t0.p_W).norm(), 1e-5);
  EXPECT_LT((sim.truth().quat_WB - t0.quat_WB).norm(), 1e-5);
  EXPECT_GT(std::abs(sim.truth().q[1] - t0.q[1]), 0.05);  // the legs did move
  for (bool c : sim.truth().contact) EXPECT_FALSE(c);
}

TEST(SimRobots, Cheetah3BuildsWithItsMassAndStands) {
  Simulator sim(cheetah3(), Scenario{}, 1);
  EXPECT_NEAR(sim.total_mass_kg(), cheetah3().multibody_mass(), 1e-9);
  EXPECT_NEAR(sim.total_mass_kg(), 45.0, 0.5);
  hold_stance(sim, 2000);
  ASSERT_TRUE(sim.ok()) << sim.last_error();
  double fz = 0;
  for (int l = 0; l < 4; ++l) {
    EXPECT_TRUE(sim.truth().contact[l]);
    fz += sim.truth().f_foot_W[l].z();
  }
  EXPECT_NEAR(fz, sim.total_mass_kg() * kG, 0.02 * sim.total_mass_kg() * kG);
  EXPECT_NEAR(sim.truth().p_W.z(), cheetah3().nominal_body_height, 0.01);
  EXPECT_LT(sim.truth().max_penetration_m, 0.005);
}

// ---- disturbances ----

TEST(SimDisturbances, SustainedForceChangesMomentumByForceTimesDuration) {
  Simulator sim(mini_cheetah(), in_the_air(), 1, floating_zero_g());
  const Eigen::Vector3d F(3.0, -2.0, 1.0);
  const double T = 0.2;
  const Eigen::Vector3d P0 = momentum(sim);
  sim.apply_trunk_force(F, {0.1, 0.02, 0.0}, T);
  const int n = static_cast<int>(std::lround(T / sim.dt_s()));
  for (int k = 0; k < n - 1; ++k) ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
  EXPECT_LT((momentum(sim) - P0 - F * (T - sim.dt_s())).norm(), 1e-8);  // still on
  for (int k = 0; k < 50; ++k) ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
  EXPECT_LT((momentum(sim) - P0 - F * T).norm(), 1e-8);  // exactly T, then off
}

TEST(SimDisturbances, LegLinkImpulseChangesMomentumByJ) {
  for (LegLink link : {LegLink::kAbad, LegLink::kThigh, LegLink::kShank}) {
    Simulator sim(mini_cheetah(), in_the_air(), 1, floating_zero_g());
    const Eigen::Vector3d J(0.3, -0.1, 0.2), P0 = momentum(sim);
    const double q_knee = sim.truth().q[8];
    sim.apply_link_impulse(2, link, J, {0.0, 0.0, -0.05});
    ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
    EXPECT_LT((momentum(sim) - P0 - J).norm(), 1e-9);
    for (int k = 0; k < 20; ++k) ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
    EXPECT_LT((momentum(sim) - P0 - J).norm(), 1e-9);
    if (link == LegLink::kShank) {
      EXPECT_GT(std::abs(sim.truth().q[8] - q_knee), 1e-3);  // the knee swung
    }
  }
  Simulator sim(mini_cheetah(), in_the_air(), 1, floating_zero_g());
  EXPECT_THROW(sim.apply_link_impulse(4, LegLink::kShank, {1, 0, 0}, {0, 0, 0}), SimError);
  EXPECT_THROW(sim.apply_trunk_impulse({NAN, 0, 0}, {0, 0, 0}), SimError);
  EXPECT_THROW(sim.apply_trunk_force({1, 0, 0}, {0, 0, 0}, -1.0), SimError);
}

TEST(SimDisturbances, ScheduledImpulseActsAtItsTime) {
  Scenario sc = in_the_air();
  Disturbance d;
  d.time_s = 0.05;
  d.type = DisturbanceType::kTrunkImpulse;
  d.vector_W = {0.0, 1.5, 0.0};
  sc.disturbances.push_back(d);
  Simulator sim(mini_cheetah(), sc, 1, floating_zero_g());
  const int at = static_cast<int>(std::lround(d.time_s / sim.dt_s()));
  for (int k = 0; k < at; ++k) ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
  EXPECT_LT(momentum(sim).norm(), 1e-12);
  ASSERT_EQ(sim.step(kZero), StepStatus::kOk);  // the step that starts at t = 0.05 s
  EXPECT_LT((momentum(sim) - d.vector_W).norm(), 1e-9);
  // reset() replays the schedule.
  sim.reset();
  for (int k = 0; k <= at; ++k) ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
  EXPECT_LT((momentum(sim) - d.vector_W).norm(), 1e-9);
}

TEST(SimDisturbances, DropHeightAndInitialVelocity) {
  Scenario sc;
  sc.initial.drop_height_m = 0.12;
  sc.initial.yaw_rad = 30.0 * M_PI / 180;
  sc.initial.v_W = {0.5, -0.2, 0.1};
  sc.initial.omega_B = {0.0, 0.0, 0.4};
  Simulator sim(mini_cheetah(), sc, 1);
  const Truth& t = sim.truth();
  EXPECT_NEAR(t.p_W.z(), mini_cheetah().nominal_body_height + 0.12, 1e-9);
  double lowest = 1e9;
  for (int l = 0; l < 4; ++l) lowest = std::min(lowest, t.p_foot_W[l].z() - mini_cheetah().legs[l].foot_radius);
  EXPECT_NEAR(lowest, 0.12, 1e-9);
  EXPECT_LT((t.v_W - sc.initial.v_W).norm(), 1e-12);
  EXPECT_LT((t.omega_B - sc.initial.omega_B).norm(), 1e-12);
  EXPECT_LT((sim.sensors().gyro_B - sc.initial.omega_B).norm(), 1e-12);
  // Then it falls with g until a foot lands: ~ sqrt(2 * 0.12 / g) = 156 ms minus the upward start.
  const double v0z = sc.initial.v_W.z(), t_land = (v0z + std::sqrt(v0z * v0z + 2 * kG * 0.12)) / kG;
  int first_contact = -1;
  for (int k = 0; k < 400 && first_contact < 0; ++k) {
    ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
    for (bool c : sim.truth().contact)
      if (c) first_contact = k + 1;
  }
  // The trunk turns (yaw rate) while falling, so a foot may land a little earlier or later.
  EXPECT_NEAR(first_contact * sim.dt_s(), t_land, 0.01);
}

// ---- sensors ----

TEST(SimSensors, AccelerometerReadsSpecificForceInTheBodyFrame) {
  // The trunk alone, yawed 90 degrees, pushed along world x with zero gravity: a = F / m along body -y.
  Scenario sc = in_the_air();
  sc.initial.yaw_rad = M_PI / 2;
  SimOptions o = floating_zero_g();
  o.with_legs = false;
  Simulator sim(mini_cheetah(), sc, 1, o);
  const double m = mini_cheetah().trunk.mass;
  sim.apply_trunk_force({2.0, 0.0, 0.0}, mini_cheetah().trunk.com, 1.0);
  for (int k = 0; k < 10; ++k) ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
  EXPECT_LT((sim.sensors().accel_B - Eigen::Vector3d(0, -2.0 / m, 0)).norm(), 1e-9);
  // With gravity and no push, free fall reads zero; resting reads +g up (see test_sim_physics).
}

TEST(SimSensors, GyroReadsBodyRatesNotWorldRates) {
  Scenario sc = in_the_air();
  sc.initial.yaw_rad = M_PI / 2;
  sc.initial.omega_B = {0.3, 0.0, 0.0};  // roll rate: about world y when yawed 90 degrees
  SimOptions o = floating_zero_g();
  o.with_legs = false;
  Simulator sim(mini_cheetah(), sc, 1, o);
  for (int k = 0; k < 200; ++k) ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
  EXPECT_LT((sim.sensors().gyro_B - Eigen::Vector3d(0.3, 0, 0)).norm(), 1e-6);
  // And the IMU quaternion is the trunk's: rotated 0.06 rad about world y after 0.2 s.
  const Eigen::Vector4d qs = sim.sensors().quat_WB;
  const Eigen::Quaterniond expected = Eigen::Quaterniond(Eigen::AngleAxisd(0.06, Eigen::Vector3d::UnitY())) *
                                      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_GT(std::abs(Eigen::Quaterniond(qs[0], qs[1], qs[2], qs[3]).dot(expected)), 1 - 1e-9);
}

TEST(SimSensors, BiasAndNoiseHaveTheConfiguredStatistics) {
  Scenario sc;
  SensorNoise& n = sc.noise;
  n.accel_bias_B = {0.1, -0.2, 0.05};
  n.accel_noise_std = 0.05;
  n.gyro_bias_B = {0.01, 0.0, -0.02};
  n.gyro_noise_std = 0.004;
  n.quat_noise_std_rad = 0.01;
  n.q_noise_std_rad = 0.002;
  n.qd_noise_std_rad_s = 0.03;
  SimOptions o;
  o.fixed_base = true;  // the trunk is still: accel truth is exactly -g in the body frame, gyro truth zero
  Simulator sim(mini_cheetah(), sc, 5, o);
  const int N = 3000;
  Eigen::Vector3d sa = Eigen::Vector3d::Zero(), sg = Eigen::Vector3d::Zero();
  Eigen::Vector3d sa2 = Eigen::Vector3d::Zero(), sg2 = Eigen::Vector3d::Zero();
  double sq = 0, sq2 = 0, sqd = 0, sqd2 = 0, th2 = 0;
  for (int k = 0; k < N; ++k) {
    ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
    const Sensors& s = sim.sensors();
    const Truth& t = sim.truth();
    const Eigen::Vector3d ea = s.accel_B - Eigen::Vector3d(0, 0, kG), eg = s.gyro_B - t.omega_B;
    sa += ea;
    sa2 += ea.cwiseAbs2();
    sg += eg;
    sg2 += eg.cwiseAbs2();
    for (int i = 0; i < 12; ++i) {
      const double eq = s.q[i] - t.q[i], eqd = s.qd[i] - t.qd[i];
      sq += eq;
      sq2 += eq * eq;
      sqd += eqd;
      sqd2 += eqd * eqd;
    }
    const Eigen::Quaterniond qs(s.quat_WB[0], s.quat_WB[1], s.quat_WB[2], s.quat_WB[3]);
    const Eigen::Quaterniond qt(t.quat_WB[0], t.quat_WB[1], t.quat_WB[2], t.quat_WB[3]);
    const double th = qt.angularDistance(qs);
    th2 += th * th;
  }
  const auto check = [&](double sum, double sum2, int count, double bias, double sd, const char* what) {
    const double mean = sum / count, var = sum2 / count - mean * mean;
    EXPECT_NEAR(mean, bias, 4 * sd / std::sqrt(count) + 1e-12) << what;
    EXPECT_NEAR(std::sqrt(var), sd, 0.06 * sd) << what;
  };
  for (int i = 0; i < 3; ++i) {
    check(sa[i], sa2[i], N, n.accel_bias_B[i], n.accel_noise_std, "accel");
    check(sg[i], sg2[i], N, n.gyro_bias_B[i], n.gyro_noise_std, "gyro");
  }
  check(sq, sq2, 12 * N, 0.0, n.q_noise_std_rad, "q");
  check(sqd, sqd2, 12 * N, 0.0, n.qd_noise_std_rad_s, "qd");
  // Orientation error: a rotation vector with i.i.d. components, E[angle^2] = 3 sigma^2.
  EXPECT_NEAR(th2 / N, 3 * n.quat_noise_std_rad * n.quat_noise_std_rad, 0.08 * 3 * n.quat_noise_std_rad * n.quat_noise_std_rad);
}

TEST(SimSensors, NoiseNeverReachesTheTruth) {
  Scenario noisy;
  noisy.noise.accel_noise_std = 0.5;
  noisy.noise.gyro_noise_std = 0.1;
  noisy.noise.q_noise_std_rad = 0.01;
  noisy.noise.qd_noise_std_rad_s = 0.1;
  noisy.noise.quat_noise_std_rad = 0.05;
  Simulator a(mini_cheetah(), noisy, 1), b(mini_cheetah(), Scenario{}, 1);
  const double tau[12] = {0.5, -1.0, 2.0, -0.5, 1.0, -2.0, 0.3, 0.2, 0.1, -0.3, -0.2, -0.1};
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(a.step(tau), StepStatus::kOk);
    ASSERT_EQ(b.step(tau), StepStatus::kOk);
  }
  EXPECT_EQ(a.truth().q, b.truth().q);
  EXPECT_EQ(a.truth().p_W, b.truth().p_W);
  EXPECT_NE(a.sensors().q, b.sensors().q);
}

TEST(SimSensors, NoiselessEncodersAreTheTruth) {
  Simulator sim(mini_cheetah(), Scenario{}, 1);
  hold_stance(sim, 100);
  EXPECT_EQ(sim.sensors().q, sim.truth().q);
  EXPECT_EQ(sim.sensors().qd, sim.truth().qd);
  EXPECT_EQ(sim.sensors().quat_WB, sim.truth().quat_WB);
}
