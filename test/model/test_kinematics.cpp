// Per-leg kinematics and dynamics against finite differences and independent computations, for both robots
// and the two-legged test model, on random configurations (fixed seed).
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "model/robot_model.h"

using namespace cheetah;

namespace {

const std::vector<std::string> kRobotFiles = {"config/robots/mini_cheetah.yaml", "config/robots/cheetah3.yaml",
                                              "test/model/biped.yaml"};

// Random joint angles spanning the limits of the leg.
Eigen::Vector3d random_q(const LegParams& leg, std::mt19937& rng) {
  Eigen::Vector3d q;
  for (int j = 0; j < 3; ++j) q[j] = std::uniform_real_distribution<double>(leg.q_min[j], leg.q_max[j])(rng);
  return q;
}

Eigen::Vector3d random_vec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

// Link poses built from scratch with Eigen transforms (independent of kinematics.cpp): the link frames sit at
// their joints: abad (Rx q0 at hip), thigh (Ry q1 at (0, side l_abad, 0)), shank (Ry q2 at
// (0, side knee_y_offset, -l_hip)); the foot is at (0, 0, -l_knee) in the shank frame.
struct LinkPoses {
  Eigen::Isometry3d T[3];
  Eigen::Vector3d foot;
};
LinkPoses link_poses(const LegParams& leg, const Eigen::Vector3d& q) {
  LinkPoses P;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitX()));
  P.T[0] = T;
  T.translate(Eigen::Vector3d(0, leg.side * leg.l_abad, 0));
  T.rotate(Eigen::AngleAxisd(q[1], Eigen::Vector3d::UnitY()));
  P.T[1] = T;
  T.translate(Eigen::Vector3d(0, leg.side * leg.knee_y_offset, -leg.l_hip));
  T.rotate(Eigen::AngleAxisd(q[2], Eigen::Vector3d::UnitY()));
  P.T[2] = T;
  P.foot = T * Eigen::Vector3d(0, 0, -leg.l_knee);
  return P;
}

// Kinetic energy of the three links and the rotors at (q, qd), velocities by central differences of the poses.
double kinetic_energy_fd(const LegParams& leg, const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
  const double h = 1e-6;
  const LinkPoses Pp = link_poses(leg, q + h * qd), Pm = link_poses(leg, q - h * qd), P0 = link_poses(leg, q);
  const LinkInertia* links[3] = {&leg.abad, &leg.thigh, &leg.shank};
  double ke = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d v = (Pp.T[i] * links[i]->com - Pm.T[i] * links[i]->com) / (2 * h);
    const Eigen::Matrix3d dR = Pp.T[i].linear() * Pm.T[i].linear().transpose();
    const Eigen::AngleAxisd aa(dR);
    const Eigen::Vector3d w = aa.axis() * aa.angle() / (2 * h);
    const Eigen::Matrix3d R = P0.T[i].linear();
    ke += 0.5 * links[i]->mass * v.squaredNorm() + 0.5 * w.dot(R * links[i]->inertia * R.transpose() * w);
  }
  for (int j = 0; j < 3; ++j) {
    const double w_rotor = leg.gear_ratio[j] * qd[j];
    ke += 0.5 * leg.rotor_inertia[j] * w_rotor * w_rotor;
  }
  return ke;
}

class KinematicsTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model = load_robot_model(GetParam()); }
  RobotModel model;
  std::mt19937 rng{20200517};
};

}  // namespace

TEST(RobotModel, LoadsMiniCheetah) {
  RobotModel m = load_robot_model("config/robots/mini_cheetah.yaml");
  EXPECT_EQ(m.num_legs(), 4);
  EXPECT_DOUBLE_EQ(m.mass, 9.0);
  EXPECT_EQ(m.legs[0].name, "FR");
  EXPECT_EQ(m.legs[0].side, -1.0);
}

TEST(RobotModel, BipedFileHasTwoLegs) {
  RobotModel m = load_robot_model("test/model/biped.yaml");
  ASSERT_EQ(m.num_legs(), 2);
  EXPECT_EQ(m.legs[0].name, "R");
  EXPECT_EQ(m.legs[1].side, 1.0);
  // Mirrored legs: feet at stance are mirror images about the x-z plane.
  const Eigen::Vector3d pr = foot_position_body(m.legs[0], m.legs[0].q_stand);
  const Eigen::Vector3d pl = foot_position_body(m.legs[1], m.legs[1].q_stand);
  EXPECT_NEAR(pr.x(), pl.x(), 1e-12);
  EXPECT_NEAR(pr.y(), -pl.y(), 1e-12);
  EXPECT_NEAR(pr.z(), pl.z(), 1e-12);
}

TEST_P(KinematicsTest, ForwardKinematicsMatchesIndependentChain) {
  for (const auto& leg : model.legs)
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d q = random_q(leg, rng);
      EXPECT_LT((foot_position_hip(leg, q) - link_poses(leg, q).foot).norm(), 1e-12);
      EXPECT_LT((foot_position_body(leg, q) - leg.hip_B - link_poses(leg, q).foot).norm(), 1e-12);
    }
}

TEST_P(KinematicsTest, JacobianMatchesCentralDifferences) {
  for (const auto& leg : model.legs)
    for (int k = 0; k < 100; ++k) {
      const Eigen::Vector3d q = random_q(leg, rng);
      const Eigen::Matrix3d J = foot_jacobian(leg, q);
      Eigen::Matrix3d Jfd;
      const double h = 1e-6;
      for (int j = 0; j < 3; ++j) {
        Eigen::Vector3d dq = Eigen::Vector3d::Zero();
        dq[j] = h;
        Jfd.col(j) = (foot_position_hip(leg, q + dq) - foot_position_hip(leg, q - dq)) / (2 * h);
      }
      EXPECT_LT((J - Jfd).norm(), 1e-6 * J.norm()) << leg.name << " q = " << q.transpose();
    }
}

TEST_P(KinematicsTest, JdotQdotMatchesDifferencesOfJacobianAlongQd) {
  for (const auto& leg : model.legs)
    for (int k = 0; k < 100; ++k) {
      const Eigen::Vector3d q = random_q(leg, rng), qd = random_vec(rng, 20.0);
      const double h = 1e-6;
      const Eigen::Vector3d fd = (foot_jacobian(leg, q + h * qd) - foot_jacobian(leg, q - h * qd)) / (2 * h) * qd;
      const Eigen::Vector3d an = foot_jdot_qdot(leg, q, qd);
      EXPECT_LT((an - fd).norm(), 1e-6 * (1.0 + an.norm())) << leg.name << " q = " << q.transpose();
    }
}

TEST_P(KinematicsTest, JdotQdotIsSecondDerivativeOfFootPath) {
  // Along q(t) = q + t qd (qdd = 0) the foot acceleration is exactly Jdot qd.
  for (const auto& leg : model.legs)
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d q = random_q(leg, rng), qd = random_vec(rng, 10.0);
      const double h = 1e-4;
      const Eigen::Vector3d acc = (foot_position_hip(leg, q + h * qd) - 2 * foot_position_hip(leg, q) +
                                   foot_position_hip(leg, q - h * qd)) / (h * h);
      EXPECT_LT((foot_jdot_qdot(leg, q, qd) - acc).norm(), 1e-4 * (1.0 + acc.norm()));
    }
}

TEST_P(KinematicsTest, MassMatrixSymmetricPositiveDefinite) {
  for (const auto& leg : model.legs)
    for (int k = 0; k < 100; ++k) {
      const Eigen::Matrix3d M = leg_mass_matrix(leg, random_q(leg, rng));
      EXPECT_LT((M - M.transpose()).norm(), 1e-15 * M.norm());
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M);
      EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    }
}

TEST_P(KinematicsTest, MassMatrixMatchesKineticEnergyOfLinks) {
  // 2 T(qd) = qd^T M qd; polarisation gives every entry:  M_ij = T(e_i + e_j) - T(e_i) - T(e_j).
  for (const auto& leg : model.legs)
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d q = random_q(leg, rng);
      const Eigen::Matrix3d M = leg_mass_matrix(leg, q);
      Eigen::Matrix3d M_ke;
      const Eigen::Matrix3d E = Eigen::Matrix3d::Identity();
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          M_ke(i, j) = i == j ? 2.0 * kinetic_energy_fd(leg, q, E.col(i))
                              : kinetic_energy_fd(leg, q, E.col(i) + E.col(j)) -
                                    kinetic_energy_fd(leg, q, E.col(i)) - kinetic_energy_fd(leg, q, E.col(j));
      EXPECT_LT((M - M_ke).norm(), 1e-6 * M.norm()) << leg.name << "\n" << M << "\nvs\n" << M_ke;
      const Eigen::Vector3d qd = random_vec(rng, 5.0);
      EXPECT_NEAR(qd.dot(M * qd), 2.0 * kinetic_energy_fd(leg, q, qd), 1e-6 * qd.dot(M * qd));
    }
}

TEST_P(KinematicsTest, MassMatrixIncludesReflectedRotorInertia) {
  for (const auto& leg : model.legs) {
    LegParams no_rotor = leg;
    no_rotor.rotor_inertia.setZero();
    const Eigen::Vector3d q = random_q(leg, rng);
    const Eigen::Matrix3d dM = leg_mass_matrix(leg, q) - leg_mass_matrix(no_rotor, q);
    const Eigen::Vector3d expected = leg.gear_ratio.cwiseProduct(leg.gear_ratio).cwiseProduct(leg.rotor_inertia);
    EXPECT_LT((dM - Eigen::Matrix3d(expected.asDiagonal())).norm(), 1e-15);
  }
}

TEST_P(KinematicsTest, OperationalSpaceInertia) {
  for (const auto& leg : model.legs)
    for (int k = 0; k < 100; ++k) {
      const Eigen::Vector3d q = random_q(leg, rng);
      const Eigen::Matrix3d J = foot_jacobian(leg, q);
      if (std::abs(J.determinant()) < 1e-4 * std::pow(J.norm(), 3)) continue;  // near-singular: skip
      const Eigen::Matrix3d M = leg_mass_matrix(leg, q);
      const Eigen::Matrix3d L = foot_op_space_inertia(leg, q);
      // Definition: Lambda (J M^-1 J^T) = I.
      const Eigen::Matrix3d inv_L = J * M.inverse() * J.transpose();
      EXPECT_LT((L * inv_L - Eigen::Matrix3d::Identity()).norm(), 1e-8);
      // Square invertible J: Lambda = J^-T M J^-1 (computed another way).
      const Eigen::Matrix3d Jinv = J.inverse();
      const Eigen::Matrix3d L2 = Jinv.transpose() * M * Jinv;
      EXPECT_LT((L - L2).norm(), 1e-8 * L2.norm());
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(L);
      EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    }
}

TEST_P(KinematicsTest, OperationalSpaceInertiaFlagsStraightKnee) {
  for (const auto& leg : model.legs) {
    bool singular = false;
    const Eigen::Matrix3d L = foot_op_space_inertia(leg, Eigen::Vector3d(0.1, -0.3, 0.0), &singular);
    EXPECT_TRUE(singular);
    EXPECT_TRUE(L.allFinite());
    foot_op_space_inertia(leg, leg.q_stand, &singular);
    EXPECT_FALSE(singular);
  }
}

TEST_P(KinematicsTest, InverseKinematicsRoundTrip) {
  int checked = 0;
  for (const auto& leg : model.legs)
    for (int k = 0; k < 500; ++k) {
      // Sample the reachable workspace through the joints: knee in (0, q_max], foot below the hip axis.
      Eigen::Vector3d q = random_q(leg, rng);
      q[1] = std::uniform_real_distribution<double>(-1.4, 1.4)(rng);
      q[2] = std::uniform_real_distribution<double>(1e-3, leg.q_max[2])(rng);
      const Eigen::Vector3d p = foot_position_hip(leg, q);
      const double z_a = -leg.l_hip * std::cos(q[1]) - leg.l_knee * std::cos(q[1] + q[2]);
      if (z_a >= -1e-3) continue;  // foot above the hip axis in the leg plane: the other branch
      Eigen::Vector3d q_ik;
      ASSERT_TRUE(inverse_kinematics(leg, p, &q_ik)) << leg.name << " p = " << p.transpose();
      EXPECT_LT((foot_position_hip(leg, q_ik) - p).norm(), 1e-9) << leg.name << " q = " << q.transpose();
      EXPECT_LT((q_ik - q).norm(), 1e-6) << "branch: " << leg.name << " q = " << q.transpose();
      ++checked;
    }
  EXPECT_GT(checked, 200 * model.num_legs());
}

TEST_P(KinematicsTest, InverseKinematicsOfStanceFeet) {
  for (const auto& leg : model.legs) {
    Eigen::Vector3d q;
    ASSERT_TRUE(inverse_kinematics(leg, foot_position_hip(leg, leg.q_stand), &q));
    EXPECT_LT((q - leg.q_stand).norm(), 1e-9);
  }
}

TEST_P(KinematicsTest, InverseKinematicsRefusesUnreachableTargets) {
  for (const auto& leg : model.legs) {
    const double reach = leg.l_hip + leg.l_knee;
    const double offset = std::abs(leg.l_abad + leg.knee_y_offset);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d dir = random_vec(rng, 1.0).normalized();
      Eigen::Vector3d q;
      // Too far: beyond the stretched leg plus the lateral offset.
      const Eigen::Vector3d far = dir * (reach + offset) * 1.05;
      EXPECT_FALSE(inverse_kinematics(leg, far, &q)) << far.transpose();
      EXPECT_TRUE(q.allFinite());
      // The closest solution is the stretched leg pointing at the target.
      EXPECT_NEAR(q[2], 0.0, 1e-12);
      EXPECT_LT((foot_position_hip(leg, q) - far).norm(), (far.norm() - (reach - offset)) + 1e-9);
    }
    Eigen::Vector3d q;
    // Too close to the hip joint when the knee cannot fold far enough... (links of different length).
    if (std::abs(leg.l_hip - leg.l_knee) > 1e-3) {
      const Eigen::Vector3d near_hip(0.0, leg.side * (leg.l_abad + leg.knee_y_offset), 0.0);
      EXPECT_FALSE(inverse_kinematics(leg, near_hip, &q));
      EXPECT_TRUE(q.allFinite());
    }
    // Inside the lateral offset around the abad axis.
    if (offset > 1e-3) {
      EXPECT_FALSE(inverse_kinematics(leg, Eigen::Vector3d(0.05, 0.2 * offset, -0.2 * offset), &q));
      EXPECT_TRUE(q.allFinite());
    }
    EXPECT_FALSE(inverse_kinematics(leg, Eigen::Vector3d(NAN, 0.0, -0.2), &q));
    EXPECT_TRUE(q.allFinite());
    EXPECT_FALSE(inverse_kinematics(leg, Eigen::Vector3d(0.0, 0.0, -0.2), nullptr));
  }
}

std::string robot_test_name(const ::testing::TestParamInfo<std::string>& info) {
  const std::string& f = info.param;
  const auto slash = f.find_last_of('/');
  const auto dot = f.find_last_of('.');
  return f.substr(slash + 1, dot - slash - 1);
}

INSTANTIATE_TEST_SUITE_P(Robots, KinematicsTest, ::testing::ValuesIn(kRobotFiles), robot_test_name);
