// The model part of the C API, through the shared library only.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

#include "cheetahrpc.h"

namespace {

const char* kMini = "config/robots/mini_cheetah.yaml";

struct ModelHandle {
  cheetah_model* m = nullptr;
  explicit ModelHandle(const char* path) { EXPECT_EQ(cheetah_model_load(path, &m), CHEETAH_OK); }
  ~ModelHandle() { cheetah_model_destroy(m); }
};

Eigen::Matrix3d from_row_major(const double* a) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = a[3 * r + c];
  return m;
}

}  // namespace

TEST(CApiCommon, StatusStringsAndVersion) {
  for (int s = 0; s < CHEETAH_STATUS_COUNT; ++s) {
    const char* str = cheetah_status_string(static_cast<cheetah_status>(s));
    ASSERT_NE(str, nullptr);
    EXPECT_GT(std::strlen(str), 0u);
    EXPECT_STRNE(str, "unknown status") << s;
  }
  EXPECT_STREQ(cheetah_status_string(CHEETAH_OK), "ok");
  EXPECT_STREQ(cheetah_status_string(static_cast<cheetah_status>(999)), "unknown status");
  int major = -1, minor = -1, patch = -1;
  EXPECT_EQ(std::sscanf(cheetah_version(), "%d.%d.%d", &major, &minor, &patch), 3);
}

TEST(CApiModel, LoadAndAccessors) {
  ModelHandle h(kMini);
  ASSERT_NE(h.m, nullptr);
  const char* name = nullptr;
  ASSERT_EQ(cheetah_model_name(h.m, &name), CHEETAH_OK);
  EXPECT_STREQ(name, "mini_cheetah");
  int n = 0;
  ASSERT_EQ(cheetah_model_num_legs(h.m, &n), CHEETAH_OK);
  EXPECT_EQ(n, 4);
  const char* legs[4] = {"FR", "FL", "BR", "BL"};
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(cheetah_model_leg_name(h.m, i, &name), CHEETAH_OK);
    EXPECT_STREQ(name, legs[i]);
  }
  double mass = 0, inertia[9], height = 0;
  ASSERT_EQ(cheetah_model_mass(h.m, &mass), CHEETAH_OK);
  EXPECT_DOUBLE_EQ(mass, 9.0);
  ASSERT_EQ(cheetah_model_inertia(h.m, inertia), CHEETAH_OK);
  EXPECT_DOUBLE_EQ(inertia[0], 0.07);
  EXPECT_DOUBLE_EQ(inertia[4], 0.26);
  EXPECT_DOUBLE_EQ(inertia[8], 0.242);
  EXPECT_DOUBLE_EQ(inertia[1], 0.0);
  ASSERT_EQ(cheetah_model_nominal_height(h.m, &height), CHEETAH_OK);
  EXPECT_DOUBLE_EQ(height, 0.29);
  double p[3], qmin[3], qmax[3], tau[3], qs[3];
  ASSERT_EQ(cheetah_model_hip_position(h.m, 0, p), CHEETAH_OK);
  EXPECT_DOUBLE_EQ(p[0], 0.19);
  EXPECT_DOUBLE_EQ(p[1], -0.049);
  ASSERT_EQ(cheetah_model_joint_limits(h.m, 0, qmin, qmax), CHEETAH_OK);  // right leg: abad mirrored
  EXPECT_DOUBLE_EQ(qmin[1], -3.5);
  EXPECT_DOUBLE_EQ(qmax[2], 2.8);
  ASSERT_EQ(cheetah_model_torque_limits(h.m, 2, tau), CHEETAH_OK);
  EXPECT_DOUBLE_EQ(tau[0], 17.0);
  EXPECT_DOUBLE_EQ(tau[2], 26.0);
  ASSERT_EQ(cheetah_model_stand_angles(h.m, 1, qs), CHEETAH_OK);
  EXPECT_DOUBLE_EQ(qs[1], -0.8);
  EXPECT_STREQ(cheetah_model_last_error(h.m), "");
}

TEST(CApiModel, LoadErrors) {
  cheetah_model* m = reinterpret_cast<cheetah_model*>(0x1);
  char err[256];
  EXPECT_EQ(cheetah_model_load_ex("config/robots/none.yaml", &m, err, sizeof err), CHEETAH_ERR_FILE);
  EXPECT_EQ(m, nullptr);
  EXPECT_NE(std::string(err).find("config/robots/none.yaml"), std::string::npos) << err;

  const std::string path = ::testing::TempDir() + "capi_bad_robot.yaml";
  {
    std::ifstream in(kMini);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string from = "hip_link: 0.209";
    text.replace(text.find(from), from.size(), "hip_link: long");
    std::ofstream(path) << text;
  }
  m = reinterpret_cast<cheetah_model*>(0x1);
  EXPECT_EQ(cheetah_model_load_ex(path.c_str(), &m, err, sizeof err), CHEETAH_ERR_PARSE);
  EXPECT_EQ(m, nullptr);
  EXPECT_NE(std::string(err).find(path), std::string::npos) << err;
  EXPECT_NE(std::string(err).find("'leg_geometry.hip_link'"), std::string::npos) << err;
  EXPECT_EQ(std::strchr(err, '\n'), nullptr);
  // A short buffer gets a truncated, terminated message.
  char tiny[8];
  std::memset(tiny, 'x', sizeof tiny);
  EXPECT_EQ(cheetah_model_load_ex(path.c_str(), &m, tiny, sizeof tiny), CHEETAH_ERR_PARSE);
  EXPECT_EQ(std::strlen(tiny), sizeof tiny - 1);
  EXPECT_EQ(cheetah_model_load(path.c_str(), &m), CHEETAH_ERR_PARSE);
  EXPECT_EQ(m, nullptr);
  std::remove(path.c_str());

  EXPECT_EQ(cheetah_model_load(nullptr, &m), CHEETAH_ERR_NULL_ARGUMENT);
  EXPECT_EQ(cheetah_model_load(kMini, nullptr), CHEETAH_ERR_NULL_ARGUMENT);
  EXPECT_EQ(cheetah_model_load_ex(kMini, &m, nullptr, 10), CHEETAH_ERR_NULL_ARGUMENT);
  EXPECT_EQ(m, nullptr);
  ASSERT_EQ(cheetah_model_load_ex(kMini, &m, err, sizeof err), CHEETAH_OK);
  EXPECT_STREQ(err, "");
  cheetah_model_destroy(m);
  cheetah_model_destroy(nullptr);  // no-op
  EXPECT_STRNE(cheetah_model_last_error(nullptr), "");
}

TEST(CApiModel, BadArgumentsAreRefusedWithMessage) {
  ModelHandle h(kMini);
  const double q[3] = {0.0, -0.8, 1.6};
  double out[9] = {7, 7, 7, 7, 7, 7, 7, 7, 7};
  EXPECT_EQ(cheetah_model_foot_position_body(h.m, 4, q, out), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(cheetah_model_last_error(h.m)).find("leg 4"), std::string::npos);
  EXPECT_EQ(cheetah_model_foot_position_body(h.m, -1, q, out), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(cheetah_model_foot_position_body(h.m, 0, nullptr, out), CHEETAH_ERR_NULL_ARGUMENT);
  EXPECT_EQ(cheetah_model_foot_position_body(h.m, 0, q, nullptr), CHEETAH_ERR_NULL_ARGUMENT);
  EXPECT_EQ(cheetah_model_foot_position_body(nullptr, 0, q, out), CHEETAH_ERR_NULL_ARGUMENT);
  EXPECT_EQ(cheetah_model_num_legs(h.m, nullptr), CHEETAH_ERR_NULL_ARGUMENT);
  const double nan_q[3] = {0.0, NAN, 1.6};
  const double inf_q[3] = {INFINITY, 0.0, 1.6};
  EXPECT_EQ(cheetah_model_foot_position_body(h.m, 0, nan_q, out), CHEETAH_ERR_NOT_FINITE);
  EXPECT_NE(std::string(cheetah_model_last_error(h.m)).find("q[1]"), std::string::npos)
      << cheetah_model_last_error(h.m);
  EXPECT_EQ(cheetah_model_foot_position_hip(h.m, 0, inf_q, out), CHEETAH_ERR_NOT_FINITE);
  EXPECT_EQ(cheetah_model_foot_jacobian(h.m, 0, nan_q, out), CHEETAH_ERR_NOT_FINITE);
  EXPECT_EQ(cheetah_model_foot_jdot_qdot(h.m, 0, q, nan_q, out), CHEETAH_ERR_NOT_FINITE);
  EXPECT_EQ(cheetah_model_leg_mass_matrix(h.m, 0, nan_q, out), CHEETAH_ERR_NOT_FINITE);
  EXPECT_EQ(cheetah_model_foot_op_space_inertia(h.m, 0, nan_q, out), CHEETAH_ERR_NOT_FINITE);
  const double straight[3] = {0.0, 0.2, 0.0};
  EXPECT_EQ(cheetah_model_foot_op_space_inertia(h.m, 0, straight, out), CHEETAH_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(cheetah_model_last_error(h.m)).find("singular"), std::string::npos);
  int reachable = 7;
  EXPECT_EQ(cheetah_model_inverse_kinematics(h.m, 0, nan_q, out, &reachable), CHEETAH_ERR_NOT_FINITE);
  EXPECT_EQ(reachable, 7);
  for (double v : out) EXPECT_EQ(v, 7.0);  // outputs untouched on error
  // A good call clears the message.
  EXPECT_EQ(cheetah_model_foot_position_body(h.m, 0, q, out), CHEETAH_OK);
  EXPECT_STREQ(cheetah_model_last_error(h.m), "");
}

TEST(CApiModel, KinematicsConsistent) {
  ModelHandle h("config/robots/cheetah3.yaml");
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int leg = 0; leg < 4; ++leg) {
    double hip[3];
    ASSERT_EQ(cheetah_model_hip_position(h.m, leg, hip), CHEETAH_OK);
    for (int k = 0; k < 20; ++k) {
      const double q[3] = {0.4 * u(rng), 0.8 * u(rng), 1.4 + 0.8 * u(rng)};
      double pb[3], ph[3], Jrm[9], M[9], L[9], a[3];
      ASSERT_EQ(cheetah_model_foot_position_body(h.m, leg, q, pb), CHEETAH_OK);
      ASSERT_EQ(cheetah_model_foot_position_hip(h.m, leg, q, ph), CHEETAH_OK);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(pb[i], hip[i] + ph[i], 1e-15);
      // Row-major Jacobian against central differences of the C position call.
      ASSERT_EQ(cheetah_model_foot_jacobian(h.m, leg, q, Jrm), CHEETAH_OK);
      const double eps = 1e-6;
      for (int c = 0; c < 3; ++c) {
        double qp[3] = {q[0], q[1], q[2]}, qm[3] = {q[0], q[1], q[2]}, pp[3], pm[3];
        qp[c] += eps;
        qm[c] -= eps;
        cheetah_model_foot_position_hip(h.m, leg, qp, pp);
        cheetah_model_foot_position_hip(h.m, leg, qm, pm);
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(Jrm[3 * r + c], (pp[r] - pm[r]) / (2 * eps), 1e-7);
      }
      const double qd[3] = {3 * u(rng), 3 * u(rng), 3 * u(rng)};
      ASSERT_EQ(cheetah_model_foot_jdot_qdot(h.m, leg, q, qd, a), CHEETAH_OK);
      double Jp[9], Jm[9];
      const double qp[3] = {q[0] + eps * qd[0], q[1] + eps * qd[1], q[2] + eps * qd[2]};
      const double qm[3] = {q[0] - eps * qd[0], q[1] - eps * qd[1], q[2] - eps * qd[2]};
      cheetah_model_foot_jacobian(h.m, leg, qp, Jp);
      cheetah_model_foot_jacobian(h.m, leg, qm, Jm);
      const Eigen::Vector3d a_fd =
          (from_row_major(Jp) - from_row_major(Jm)) / (2 * eps) * Eigen::Vector3d(qd[0], qd[1], qd[2]);
      EXPECT_LT((Eigen::Vector3d(a[0], a[1], a[2]) - a_fd).norm(), 1e-6 * (1 + a_fd.norm()));
      // Lambda (J M^-1 J^T) = I.
      ASSERT_EQ(cheetah_model_leg_mass_matrix(h.m, leg, q, M), CHEETAH_OK);
      ASSERT_EQ(cheetah_model_foot_op_space_inertia(h.m, leg, q, L), CHEETAH_OK);
      const Eigen::Matrix3d J = from_row_major(Jrm);
      const Eigen::Matrix3d prod = from_row_major(L) * J * from_row_major(M).inverse() * J.transpose();
      EXPECT_LT((prod - Eigen::Matrix3d::Identity()).norm(), 1e-8);
      // IK round trip.
      double q_ik[3], p_back[3];
      int reachable = 0;
      ASSERT_EQ(cheetah_model_inverse_kinematics(h.m, leg, ph, q_ik, &reachable), CHEETAH_OK);
      EXPECT_EQ(reachable, 1);
      cheetah_model_foot_position_hip(h.m, leg, q_ik, p_back);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(p_back[i], ph[i], 1e-9);
    }
    const double far[3] = {0.0, 0.0, -2.0};
    double q_far[3];
    int reachable = 1;
    ASSERT_EQ(cheetah_model_inverse_kinematics(h.m, leg, far, q_far, &reachable), CHEETAH_OK);
    EXPECT_EQ(reachable, 0);
    EXPECT_NEAR(q_far[2], 0.0, 1e-12);  // stretched towards the target
  }
}

TEST(CApiModel, TwoHandlesAreIndependent) {
  ModelHandle a(kMini), b("config/robots/cheetah3.yaml");
  double ma = 0, mb = 0;
  cheetah_model_mass(a.m, &ma);
  cheetah_model_mass(b.m, &mb);
  EXPECT_DOUBLE_EQ(ma, 9.0);
  EXPECT_DOUBLE_EQ(mb, 45.0);
  const double q[3] = {0, 0, 0};
  double out[3];
  EXPECT_NE(cheetah_model_foot_position_body(a.m, 9, q, out), CHEETAH_OK);
  EXPECT_STRNE(cheetah_model_last_error(a.m), "");
  EXPECT_STREQ(cheetah_model_last_error(b.m), "");
}
