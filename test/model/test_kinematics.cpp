#include <gtest/gtest.h>

#include "model/robot_model.h"

using namespace cheetah;

TEST(RobotModel, LoadsMiniCheetah) {
  RobotModel m = load_robot_model("config/robots/mini_cheetah.yaml");
  EXPECT_EQ(m.num_legs(), 4);
  EXPECT_DOUBLE_EQ(m.mass, 9.0);
  EXPECT_EQ(m.legs[0].name, "FR");
  EXPECT_EQ(m.legs[0].side, -1.0);
}

TEST(Kinematics, JacobianMatchesCentralDifferences) {
  RobotModel m = load_robot_model("config/robots/mini_cheetah.yaml");
  for (const auto& leg : m.legs) {
    Eigen::Vector3d q(0.2, -0.7, 1.5);
    Eigen::Matrix3d J = foot_jacobian(leg, q), Jfd;
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d dq = Eigen::Vector3d::Zero();
      dq[j] = h;
      Jfd.col(j) = (foot_position_hip(leg, q + dq) - foot_position_hip(leg, q - dq)) / (2 * h);
    }
    EXPECT_LT((J - Jfd).norm(), 1e-6 * J.norm());
  }
}
