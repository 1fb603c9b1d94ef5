// The estimation, gait and leg-control parts of the C API, through the shared library only.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <string>

#include "cheetahrpc.h"

namespace {

const char* kMini = "config/robots/mini_cheetah.yaml";

double frac(double x) { return x - std::floor(x); }

Eigen::Matrix3d from_row_major(const double* a) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = a[3 * r + c];
  return m;
}

// The standing joint angles, joint torques carrying weight_N over four feet, and the body height above the feet.
struct Standing {
  double q[12], tau[12], height;
};

Standing standing(double weight_N) {
  Standing s{};
  cheetah_model* m = nullptr;
  EXPECT_EQ(cheetah_model_load(kMini, &m), CHEETAH_OK);
  double z = 0.0, radius = 0.02;
  for (int leg = 0; leg < 4; ++leg) {
    double q[3], p[3], J[9];
    EXPECT_EQ(cheetah_model_stand_angles(m, leg, q), CHEETAH_OK);
    EXPECT_EQ(cheetah_model_foot_position_body(m, leg, q, p), CHEETAH_OK);
    EXPECT_EQ(cheetah_model_foot_jacobian(m, leg, q, J), CHEETAH_OK);
    const Eigen::Vector3d tau = from_row_major(J).transpose() * Eigen::Vector3d(0, 0, -weight_N / 4);
    for (int j = 0; j < 3; ++j) {
      s.q[3 * leg + j] = q[j];
      s.tau[3 * leg + j] = tau[j];
    }
    z -= p[2] / 4;
  }
  s.height = z + radius;  // foot centres one radius above the ground
  cheetah_model_destroy(m);
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Gait scheduler.

TEST(CApiGait, TableEntriesAndLookup) {
  int n = 0;
  ASSERT_EQ(cheetah_gait_table_size(&n), CHEETAH_OK);
  ASSERT_EQ(n, 9);
  const char* names[] = {"stand", "amble", "walking_trot", "trot", "running_trot",
                         "pace", "bound", "rotary_gallop", "pronk"};
  for (int i = 0; i < n; ++i) {
    cheetah_gait_def d;
    ASSERT_EQ(cheetah_gait_table_entry(i, &d), CHEETAH_OK);
    EXPECT_STREQ(d.name, names[i]);
    EXPECT_EQ(d.num_legs, 4);
    int idx = -1;
    EXPECT_EQ(cheetah_gait_table_find(names[i], &idx), CHEETAH_OK);
    EXPECT_EQ(idx, i);
  }
  cheetah_gait_def rotary;
  ASSERT_EQ(cheetah_gait_table_entry(7, &rotary), CHEETAH_OK);
  EXPECT_DOUBLE_EQ(rotary.period_s, 0.4);
  EXPECT_DOUBLE_EQ(rotary.switching_phase, 0.2);
  EXPECT_DOUBLE_EQ(rotary.offset[1], 0.857);
  cheetah_gait_def stand;
  ASSERT_EQ(cheetah_gait_table_entry(0, &stand), CHEETAH_OK);
  EXPECT_TRUE(std::isinf(stand.period_s));
  int idx = -1;
  EXPECT_EQ(cheetah_gait_table_find("gallop_of_doom", &idx), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_gait_table_entry(9, &stand), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_gait_table_entry(0, nullptr), CHEETAH_ERR_NULL_ARGUMENT);
}

TEST(CApiGait, TrotScheduleAndContinuousSwitch) {
  cheetah_gait* g = nullptr;
  ASSERT_EQ(cheetah_gait_create(nullptr, &g), CHEETAH_OK);
  const char* name = nullptr;
  double period = 0, phase0 = 0;
  ASSERT_EQ(cheetah_gait_current(g, &name, &period, &phase0), CHEETAH_OK);
  EXPECT_STREQ(name, "stand");
  EXPECT_TRUE(std::isinf(period));
  ASSERT_EQ(cheetah_gait_set(g, "trot"), CHEETAH_OK);
  const double dt = 0.001, T = 0.5;
  const double offset[4] = {0.0, 0.5, 0.5, 0.0};
  for (int k = 0; k < 500; ++k) {
    for (int leg = 0; leg < 4; ++leg) {
      cheetah_gait_leg_state s;
      ASSERT_EQ(cheetah_gait_leg(g, leg, &s), CHEETAH_OK);
      const double phi = frac(k * dt / T + offset[leg]);
      EXPECT_NEAR(frac(s.phase - phi + 0.5) - 0.5, 0.0, 1e-9);
      if (std::fabs(phi - 0.5) > 2 * dt / T && phi > 2 * dt / T) {
        EXPECT_EQ(s.stance, phi <= 0.5 ? 1 : 0) << k;
      }
    }
    ASSERT_EQ(cheetah_gait_update(g, dt), CHEETAH_OK);
  }
  // Switch to bound mid-cycle: no phase jumps, the rate stays within the correction bound.
  for (int k = 0; k < 137; ++k) ASSERT_EQ(cheetah_gait_update(g, dt), CHEETAH_OK);
  double prev[4];
  for (int leg = 0; leg < 4; ++leg) {
    cheetah_gait_leg_state s;
    ASSERT_EQ(cheetah_gait_leg(g, leg, &s), CHEETAH_OK);
    prev[leg] = s.phase;
  }
  ASSERT_EQ(cheetah_gait_set(g, "bound"), CHEETAH_OK);
  ASSERT_EQ(cheetah_gait_current(g, &name, &period, nullptr), CHEETAH_OK);
  EXPECT_STREQ(name, "bound");
  for (int k = 0; k < 2000; ++k) {
    ASSERT_EQ(cheetah_gait_update(g, dt), CHEETAH_OK);
    for (int leg = 0; leg < 4; ++leg) {
      cheetah_gait_leg_state s;
      ASSERT_EQ(cheetah_gait_leg(g, leg, &s), CHEETAH_OK);
      const double step = frac(s.phase - prev[leg] + 0.5) - 0.5;
      ASSERT_GE(step, 0.5 * dt / period - 1e-12);
      ASSERT_LE(step, 1.5 * dt / period + 1e-12);
      prev[leg] = s.phase;
    }
  }
  int contact = -1;
  double ph = -1;
  EXPECT_EQ(cheetah_gait_contact_at(g, 0, 0.1, &contact), CHEETAH_OK);
  EXPECT_EQ(cheetah_gait_phase_at(g, 0, 0.1, &ph), CHEETAH_OK);
  EXPECT_TRUE(contact == 0 || contact == 1);
  double adapted = 0;
  const double v[2] = {1.0, 0.0};
  EXPECT_EQ(cheetah_gait_adapted_period(g, 0.28, v, 0.0, nullptr, 0.2, &adapted), CHEETAH_OK);
  EXPECT_GE(adapted, 0.25);
  EXPECT_LE(adapted, 0.8);
  cheetah_gait_destroy(g);
}

TEST(CApiGait, RefusalsCarryAMessage) {
  cheetah_gait* g = nullptr;
  cheetah_gait_params p;
  ASSERT_EQ(cheetah_gait_params_default(&p), CHEETAH_OK);
  EXPECT_EQ(p.num_legs, 4);
  p.period_min_s = 0.9;  // above the maximum
  EXPECT_EQ(cheetah_gait_create(&p, &g), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(g, nullptr);
  cheetah_gait_params_default(&p);
  p.phase_correction_gain = NAN;
  EXPECT_EQ(cheetah_gait_create(&p, &g), CHEETAH_ERR_NOT_FINITE);
  cheetah_gait_params_default(&p);
  p.num_legs = 0;
  EXPECT_EQ(cheetah_gait_create(&p, &g), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_gait_create(nullptr, nullptr), CHEETAH_ERR_NULL_ARGUMENT);
  EXPECT_EQ(cheetah_gait_params_default(nullptr), CHEETAH_ERR_NULL_ARGUMENT);

  ASSERT_EQ(cheetah_gait_create(nullptr, &g), CHEETAH_OK);
  EXPECT_EQ(cheetah_gait_set(g, "gallop_of_doom"), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(cheetah_gait_last_error(g)).find("gallop_of_doom"), std::string::npos);
  EXPECT_EQ(cheetah_gait_update(g, NAN), CHEETAH_ERR_NOT_FINITE);
  EXPECT_EQ(cheetah_gait_update(g, -0.001), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_gait_update(g, 0.001), CHEETAH_OK);
  EXPECT_STREQ(cheetah_gait_last_error(g), "");
  cheetah_gait_leg_state s;
  EXPECT_EQ(cheetah_gait_leg(g, 4, &s), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_gait_leg(g, 0, nullptr), CHEETAH_ERR_NULL_ARGUMENT);
  int c;
  EXPECT_EQ(cheetah_gait_contact_at(g, 0, -1.0, &c), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_gait_set_period(g, INFINITY, 1), CHEETAH_ERR_NOT_FINITE);
  EXPECT_EQ(cheetah_gait_set_period(g, -0.3, 1), CHEETAH_ERR_INVALID_ARGUMENT);

  // Custom gaits.
  cheetah_gait_def d;
  ASSERT_EQ(cheetah_gait_table_entry(3, &d), CHEETAH_OK);
  d.name = nullptr;
  d.switching_phase = 0.7;
  EXPECT_EQ(cheetah_gait_set_custom(g, &d), CHEETAH_OK);
  const char* name = nullptr;
  EXPECT_EQ(cheetah_gait_current(g, &name, nullptr, nullptr), CHEETAH_OK);
  EXPECT_STREQ(name, "custom");
  d.offset[2] = NAN;
  EXPECT_EQ(cheetah_gait_set_custom(g, &d), CHEETAH_ERR_NOT_FINITE);
  d.offset[2] = 0.5;
  d.switching_phase = 1.5;
  EXPECT_EQ(cheetah_gait_set_custom(g, &d), CHEETAH_ERR_INVALID_ARGUMENT);
  d.switching_phase = 0.5;
  d.num_legs = 3;
  EXPECT_EQ(cheetah_gait_set_custom(g, &d), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_gait_update(nullptr, 0.001), CHEETAH_ERR_NULL_ARGUMENT);
  EXPECT_STRNE(cheetah_gait_last_error(nullptr), "");
  cheetah_gait_destroy(g);
  cheetah_gait_destroy(nullptr);
}

// ---------------------------------------------------------------------------------------------------------
// Estimator.

TEST(CApiEstimator, StandingStillStaysPutAndLearnsTheGyroBias) {
  cheetah_estimator_params p;
  ASSERT_EQ(cheetah_estimator_params_default(&p), CHEETAH_OK);
  // The default is the shipped robot found through the data search path (not the current folder).
  EXPECT_NE(std::string(p.robot_file).find("config/robots/mini_cheetah.yaml"), std::string::npos) << p.robot_file;
  EXPECT_EQ(p.robot_file[0], '/') << p.robot_file;
  EXPECT_EQ(p.use_force_observer, 1);
  char err[256] = "x";
  cheetah_estimator* e = nullptr;
  ASSERT_EQ(cheetah_estimator_create(&p, &e, err, sizeof err), CHEETAH_OK) << err;
  EXPECT_STREQ(err, "");
  const Standing st = standing(9.0 * 9.81);
  const double p0[3] = {0.0, 0.0, st.height}, v0[3] = {0, 0, 0}, a0[3] = {0, 0, 9.81};
  ASSERT_EQ(cheetah_estimator_reset(e, p0, v0, nullptr, a0), CHEETAH_OK);
  cheetah_estimator_input in;
  ASSERT_EQ(cheetah_estimator_input_default(&in), CHEETAH_OK);
  std::memcpy(in.q, st.q, sizeof in.q);
  std::memcpy(in.tau, st.tau, sizeof in.tau);
  in.gyro_B[0] = 0.01;  // a constant bias on a still robot
  in.gyro_B[1] = -0.01;
  for (int k = 0; k < 4000; ++k) ASSERT_EQ(cheetah_estimator_update(e, &in), CHEETAH_OK) << cheetah_estimator_last_error(e);
  cheetah_estimate s;
  ASSERT_EQ(cheetah_estimator_get(e, &s), CHEETAH_OK);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(s.p_W[k], p0[k], 5e-3);  // the tilt transient while the bias is learned moves it by mm
    EXPECT_NEAR(s.v_W[k], 0.0, 1e-3);
  }
  EXPECT_LT(std::fabs(s.rpy[0]), 0.2 * M_PI / 180);
  EXPECT_LT(std::fabs(s.rpy[1]), 0.2 * M_PI / 180);
  EXPECT_NEAR(s.quat_WB[0] * s.quat_WB[0] + s.quat_WB[1] * s.quat_WB[1] + s.quat_WB[2] * s.quat_WB[2] +
                  s.quat_WB[3] * s.quat_WB[3], 1.0, 1e-9);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.contact[i], 1);
    EXPECT_EQ(s.event[i], CHEETAH_GAIT_EVENT_NORMAL);
    EXPECT_EQ(s.action[i], CHEETAH_LEG_ACTION_STANCE);
    EXPECT_NEAR(s.f_grf_W[i][2], 9.0 * 9.81 / 4, 1.5);  // plus the leg's own weight (tau carries the body's)
    EXPECT_NEAR(s.foot_W[i][2], 0.02, 2e-3);
  }
  double bias[3];
  ASSERT_EQ(cheetah_estimator_gyro_bias(e, bias), CHEETAH_OK);
  EXPECT_NEAR(bias[0], 0.01, 1e-3);
  EXPECT_NEAR(bias[1], -0.01, 1e-3);
  cheetah_estimator_destroy(e);
}

TEST(CApiEstimator, RefusalsKeepTheEstimate) {
  cheetah_estimator_params p;
  cheetah_estimator_params_default(&p);
  char err[256];
  cheetah_estimator* e = nullptr;
  p.robot_file = "config/robots/no_such_robot.yaml";
  EXPECT_EQ(cheetah_estimator_create(&p, &e, err, sizeof err), CHEETAH_ERR_FILE);
  EXPECT_NE(std::string(err).find("no_such_robot"), std::string::npos);
  EXPECT_EQ(e, nullptr);
  cheetah_estimator_params_default(&p);
  p.sigma_zg = 0.0;
  EXPECT_EQ(cheetah_estimator_create(&p, &e, err, sizeof err), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(err).find("sigma"), std::string::npos) << err;
  cheetah_estimator_params_default(&p);
  p.kappa_ref = NAN;
  EXPECT_EQ(cheetah_estimator_create(&p, &e, err, sizeof err), CHEETAH_ERR_NOT_FINITE);
  EXPECT_NE(std::string(err).find("kappa_ref"), std::string::npos) << err;
  cheetah_estimator_params_default(&p);
  p.contact_threshold = 1.0;
  EXPECT_EQ(cheetah_estimator_create(&p, &e, nullptr, 0), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_estimator_create(nullptr, &e, nullptr, 5), CHEETAH_ERR_NULL_ARGUMENT);

  ASSERT_EQ(cheetah_estimator_create(nullptr, &e, nullptr, 0), CHEETAH_OK);
  const Standing st = standing(9.0 * 9.81);
  cheetah_estimator_input in;
  cheetah_estimator_input_default(&in);
  std::memcpy(in.q, st.q, sizeof in.q);
  std::memcpy(in.tau, st.tau, sizeof in.tau);
  ASSERT_EQ(cheetah_estimator_update(e, &in), CHEETAH_OK);
  cheetah_estimate before, after;
  ASSERT_EQ(cheetah_estimator_get(e, &before), CHEETAH_OK);
  in.qd[4] = NAN;
  EXPECT_EQ(cheetah_estimator_update(e, &in), CHEETAH_ERR_NOT_FINITE);
  EXPECT_NE(std::string(cheetah_estimator_last_error(e)).find("qd[4]"), std::string::npos);
  in.qd[4] = 0.0;
  in.subphase[2] = 1.5;
  EXPECT_EQ(cheetah_estimator_update(e, &in), CHEETAH_ERR_INVALID_ARGUMENT);
  in.subphase[2] = 0.5;
  in.dt = 0.0;
  EXPECT_EQ(cheetah_estimator_update(e, &in), CHEETAH_ERR_INVALID_ARGUMENT);
  in.dt = 0.001;
  in.accel_B[0] = INFINITY;
  EXPECT_EQ(cheetah_estimator_update(e, &in), CHEETAH_ERR_NOT_FINITE);
  ASSERT_EQ(cheetah_estimator_get(e, &after), CHEETAH_OK);
  EXPECT_EQ(std::memcmp(&before, &after, sizeof before), 0);
  const double z3[3] = {0, 0, 0}, qbad[4] = {0, 0, 0, 0};
  EXPECT_EQ(cheetah_estimator_reset(e, z3, z3, qbad, nullptr), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_estimator_reset(e, z3, z3, nullptr, nullptr), CHEETAH_ERR_NULL_ARGUMENT);
  EXPECT_EQ(cheetah_estimator_update(nullptr, &in), CHEETAH_ERR_NULL_ARGUMENT);
  EXPECT_EQ(cheetah_estimator_get(e, nullptr), CHEETAH_ERR_NULL_ARGUMENT);
  cheetah_estimator_destroy(e);
  cheetah_estimator_destroy(nullptr);
}

// ---------------------------------------------------------------------------------------------------------
// Leg control.

TEST(CApiLegctl, StanceTorqueIsJTransposeOfTheFootForce) {
  cheetah_legctl* lc = nullptr;
  ASSERT_EQ(cheetah_legctl_create(nullptr, &lc, nullptr, 0), CHEETAH_OK);
  int n = 0;
  ASSERT_EQ(cheetah_legctl_num_legs(lc, &n), CHEETAH_OK);
  EXPECT_EQ(n, 4);
  cheetah_model* m = nullptr;
  ASSERT_EQ(cheetah_model_load(kMini, &m), CHEETAH_OK);
  const double q[3] = {0.05, -0.75, 1.55}, qd[3] = {0.1, -0.2, 0.3};
  cheetah_leg_reference ref;
  std::memset(&ref, 0, sizeof ref);
  ref.mode = CHEETAH_LEG_MODE_STANCE;
  ref.f_grf_B[0] = 4.0;
  ref.f_grf_B[1] = -2.0;
  ref.f_grf_B[2] = 30.0;
  for (int leg = 0; leg < 4; ++leg) {
    cheetah_leg_command cmd;
    ASSERT_EQ(cheetah_legctl_update_leg(lc, leg, &ref, q, qd, nullptr, &cmd), CHEETAH_OK);
    double J[9];
    ASSERT_EQ(cheetah_model_foot_jacobian(m, leg, q, J), CHEETAH_OK);
    const Eigen::Vector3d expected =
        from_row_major(J).transpose() * -Eigen::Vector3d(ref.f_grf_B[0], ref.f_grf_B[1], ref.f_grf_B[2]);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(cmd.joint[j].tau_ff, expected[j], 1e-9);
      EXPECT_EQ(cmd.joint[j].kp, 0.0);
    }
    EXPECT_EQ(cmd.fault, 0);
    EXPECT_EQ(cmd.saturated, 0);
  }
  // Swing at rest on its reference: only the gravity feed-forward remains, and q_des is the reference's IK.
  double p[3];
  ASSERT_EQ(cheetah_model_foot_position_body(m, 1, q, p), CHEETAH_OK);
  ref.mode = CHEETAH_LEG_MODE_SWING;
  std::memcpy(ref.p_ref_B, p, sizeof p);
  const double still[3] = {0, 0, 0};
  cheetah_leg_command cmd;
  ASSERT_EQ(cheetah_legctl_update_leg(lc, 1, &ref, q, still, nullptr, &cmd), CHEETAH_OK);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(cmd.joint[j].q_des, q[j], 1e-9);
    EXPECT_LT(std::fabs(cmd.joint[j].tau_ff), 2.0);
  }
  cheetah_model_destroy(m);
  cheetah_legctl_destroy(lc);
}

TEST(CApiLegctl, BadInputGivesThePassiveCommand) {
  cheetah_legctl_params p;
  ASSERT_EQ(cheetah_legctl_params_default(&p), CHEETAH_OK);
  cheetah_legctl* lc = nullptr;
  char err[256];
  p.omega_swing = -1.0;
  EXPECT_EQ(cheetah_legctl_create(&p, &lc, err, sizeof err), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_GT(std::strlen(err), 0u);
  cheetah_legctl_params_default(&p);
  p.gravity_W[2] = NAN;
  EXPECT_EQ(cheetah_legctl_create(&p, &lc, err, sizeof err), CHEETAH_ERR_NOT_FINITE);
  cheetah_legctl_params_default(&p);
  p.lambda_max_kg = 0.0;
  EXPECT_EQ(cheetah_legctl_create(&p, &lc, err, sizeof err), CHEETAH_ERR_INVALID_ARGUMENT);
  p.lambda_max_kg = 5.0;
  p.robot_file = "nope.yaml";
  EXPECT_EQ(cheetah_legctl_create(&p, &lc, err, sizeof err), CHEETAH_ERR_FILE);
  EXPECT_EQ(lc, nullptr);

  ASSERT_EQ(cheetah_legctl_create(nullptr, &lc, nullptr, 0), CHEETAH_OK);
  cheetah_leg_reference ref;
  std::memset(&ref, 0, sizeof ref);
  ref.mode = CHEETAH_LEG_MODE_STANCE;
  ref.f_grf_B[2] = 30.0;
  const double q[3] = {0.0, -0.8, 1.6}, qd[3] = {0, 0, 0};
  auto expect_passive = [&](const cheetah_leg_command& c) {
    EXPECT_EQ(c.fault, 1);
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(c.joint[j].tau_ff, 0.0);
      EXPECT_EQ(c.joint[j].kp, 0.0);
      EXPECT_GT(c.joint[j].kd, 0.0);
      EXPECT_TRUE(std::isfinite(c.joint[j].q_des));
    }
  };
  cheetah_leg_command cmd;
  ref.f_grf_B[0] = NAN;
  EXPECT_EQ(cheetah_legctl_update_leg(lc, 0, &ref, q, qd, nullptr, &cmd), CHEETAH_ERR_NOT_FINITE);
  expect_passive(cmd);
  EXPECT_NE(std::string(cheetah_legctl_last_error(lc)).find("non-finite"), std::string::npos);
  ref.f_grf_B[0] = 0.0;
  EXPECT_EQ(cheetah_legctl_update_leg(lc, 7, &ref, q, qd, nullptr, &cmd), CHEETAH_ERR_INVALID_ARGUMENT);
  expect_passive(cmd);
  ref.mode = 9;
  EXPECT_EQ(cheetah_legctl_update_leg(lc, 0, &ref, q, qd, nullptr, &cmd), CHEETAH_ERR_INVALID_ARGUMENT);
  expect_passive(cmd);
  ref.mode = CHEETAH_LEG_MODE_STANCE;
  EXPECT_EQ(cheetah_legctl_update_leg(lc, 0, &ref, nullptr, qd, nullptr, &cmd), CHEETAH_ERR_NULL_ARGUMENT);
  expect_passive(cmd);
  EXPECT_EQ(cheetah_legctl_update_leg(lc, 0, nullptr, q, qd, nullptr, &cmd), CHEETAH_ERR_NULL_ARGUMENT);
  expect_passive(cmd);
  EXPECT_EQ(cheetah_legctl_update_leg(lc, 0, &ref, q, qd, nullptr, nullptr), CHEETAH_ERR_NULL_ARGUMENT);
  const double R_bad[9] = {1, 0, 0, 0, NAN, 0, 0, 0, 1};
  EXPECT_EQ(cheetah_legctl_update_leg(lc, 0, &ref, q, qd, R_bad, &cmd), CHEETAH_ERR_NOT_FINITE);
  expect_passive(cmd);
  EXPECT_EQ(cheetah_legctl_update_leg(lc, 0, &ref, q, qd, nullptr, &cmd), CHEETAH_OK);
  EXPECT_STREQ(cheetah_legctl_last_error(lc), "");
  EXPECT_EQ(cheetah_legctl_update_leg(nullptr, 0, &ref, q, qd, nullptr, &cmd), CHEETAH_ERR_NULL_ARGUMENT);
  cheetah_legctl_destroy(lc);
  cheetah_legctl_destroy(nullptr);
}

TEST(CApiLegctl, SwingSampleEndpointsAndApex) {
  const double p0[3] = {0.10, -0.12, -0.28}, pf[3] = {0.22, -0.10, -0.25};
  double p[3], v[3], a[3];
  ASSERT_EQ(cheetah_swing_sample(p0, pf, 0.07, 0.3, 0.0, p, v, a), CHEETAH_OK);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(p[k], p0[k], 1e-15);
    EXPECT_NEAR(v[k], 0.0, 1e-12);
  }
  ASSERT_EQ(cheetah_swing_sample(p0, pf, 0.07, 0.3, 0.5, p, nullptr, nullptr), CHEETAH_OK);
  EXPECT_NEAR(p[2], -0.25 + 0.07, 1e-12);
  ASSERT_EQ(cheetah_swing_sample(p0, pf, 0.07, 0.3, 2.0, p, v, nullptr), CHEETAH_OK);  // clamped
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], pf[k], 1e-15);
  EXPECT_EQ(cheetah_swing_sample(p0, pf, -0.01, 0.3, 0.5, p, v, a), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_swing_sample(p0, pf, 0.07, 0.0, 0.5, p, v, a), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_swing_sample(p0, pf, 0.07, 0.3, NAN, p, v, a), CHEETAH_ERR_NOT_FINITE);
  EXPECT_EQ(cheetah_swing_sample(nullptr, pf, 0.07, 0.3, 0.5, p, v, a), CHEETAH_ERR_NULL_ARGUMENT);
}
