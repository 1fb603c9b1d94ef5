// The plan-tracking feedback (lib/src/control/plan_tracking.h): the plan's state between knots, the wrench
// it adds and where that wrench goes, the friction pyramid, and the controller file's tracking section.
#include <gtest/gtest.h>

#include "control/controller_config.h"
#include "control/plan_tracking.h"

namespace cheetah::control {
namespace {

rpc::RpcPhysics physics() {
  rpc::RpcPhysics p;
  p.mass = 9.0;
  p.inertia_B = Eigen::Vector3d(0.07, 0.26, 0.242).asDiagonal();
  p.mu = 0.5;
  p.f_z_min = 1.0;
  p.f_z_max = 150.0;
  return p;
}

// A two-segment plan standing still at height 0.29 (x[2] differs so interpolation shows).
rpc::RpcPlan still_plan() {
  rpc::RpcPlan plan;
  plan.id = 1;
  plan.t_start = 1.0;
  plan.num_segments = 2;
  plan.num_legs = 4;
  plan.dt[0] = plan.dt[1] = 0.05;
  for (int k = 0; k <= 2; ++k) {
    plan.x[k].setZero();
    plan.x[k][2] = 0.29;
  }
  plan.x[2][0] = 0.1;  // x moves 0.1 m in the second segment
  return plan;
}

const Eigen::Vector3d kFeet[4] = {{0.19, -0.11, 0.0}, {0.19, 0.11, 0.0}, {-0.19, -0.11, 0.0}, {-0.19, 0.11, 0.0}};

Eigen::Matrix<double, 6, 1> wrench(const Eigen::Vector3d* f, const uint8_t* stance, const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = 0; i < 4; ++i) {
    if (!stance[i]) continue;
    w.head<3>() += f[i];
    w.tail<3>() += (kFeet[i] - p).cross(f[i]);
  }
  return w;
}

// Weight shared by four feet, in f (to be corrected) and f0 (the reference).
void standing_forces(Eigen::Vector3d* f, Eigen::Vector3d* f0) {
  for (int i = 0; i < 4; ++i) f[i] = f0[i] = Eigen::Vector3d(0, 0, 22.0);
}

PlanTrackingGains gains() {
  PlanTrackingGains g;
  g.kp_p = Eigen::Vector3d(0, 0, 50);
  g.kd_v = Eigen::Vector3d(2, 2, 10);
  g.kp_theta = Eigen::Vector3d(400, 400, 0);
  g.kd_rate = Eigen::Vector3d(40, 40, 5);
  g.max_correction_N = 1e3;
  g.damping = 1e-9;
  return g;
}

TEST(PlanState, InterpolatesBetweenKnotsAndClampsOutside) {
  const rpc::RpcPlan plan = still_plan();
  rpc::StateVec x;
  ASSERT_TRUE(plan.state_at(0.075, &x));  // halfway through segment 1
  EXPECT_NEAR(x[0], 0.05, 1e-12);
  ASSERT_TRUE(plan.state_at(-1.0, &x));
  EXPECT_NEAR(x[0], 0.0, 1e-12);
  ASSERT_TRUE(plan.state_at(5.0, &x));
  EXPECT_NEAR(x[0], 0.1, 1e-12);
  rpc::RpcPlan empty;
  EXPECT_FALSE(empty.state_at(0.0, &x));
}

TEST(PlanTracking, OffOrOnPlanLeavesTheForces) {
  const rpc::RpcPlan plan = still_plan();
  rpc::StateVec x_hat = plan.x[0];
  const uint8_t stance[4] = {1, 1, 1, 1};
  Eigen::Vector3d f[4], f0[4];
  standing_forces(f, f0);
  PlanTrackingGains off = gains();
  off.max_correction_N = 0.0;
  EXPECT_FALSE(track_plan(plan, 1.01, x_hat, physics(), off, 4, stance, kFeet, f));
  ASSERT_TRUE(track_plan(plan, 1.0, x_hat, physics(), gains(), 4, stance, kFeet, f));  // on the plan
  for (int i = 0; i < 4; ++i) EXPECT_LT((f[i] - f0[i]).norm(), 1e-9);
  const uint8_t none[4] = {0, 0, 0, 0};
  EXPECT_FALSE(track_plan(plan, 1.0, x_hat, physics(), gains(), 4, none, kFeet, f));
}

// A plan that starts later than now (its solve beat the predicted delay) has nothing to track yet: its knot 0 is
// a state still ahead.  No correction until then, the correction from t_start on.
TEST(PlanTracking, NothingToTrackBeforeThePlanStarts) {
  const rpc::RpcPlan plan = still_plan();
  rpc::StateVec x_hat = plan.x[0];
  x_hat[3] = 0.05;  // rolled: a correction would be due
  const uint8_t stance[4] = {1, 1, 1, 1};
  Eigen::Vector3d f[4], f0[4];
  standing_forces(f, f0);
  EXPECT_FALSE(track_plan(plan, plan.t_start - 0.01, x_hat, physics(), gains(), 4, stance, kFeet, f));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(f[i], f0[i]);
  EXPECT_TRUE(track_plan(plan, plan.t_start, x_hat, physics(), gains(), 4, stance, kFeet, f));
  EXPECT_GT((f[0] - f0[0]).norm(), 1e-3);
}

// Four feet span every wrench: the correction adds exactly m Kp e_p + ... and Rz I (Kp e_th + Kd e_w).
TEST(PlanTracking, FourFeetDeliverTheWrench) {
  const rpc::RpcPlan plan = still_plan();
  rpc::StateVec x_hat = plan.x[0];
  x_hat[2] = 0.28;   // 1 cm low
  x_hat[3] = 0.05;   // rolled
  x_hat[10] = -0.2;  // pitching
  x_hat[6] = 0.1;    // drifting forward
  const uint8_t stance[4] = {1, 1, 1, 1};
  Eigen::Vector3d f[4], f0[4];
  standing_forces(f, f0);
  ASSERT_TRUE(track_plan(plan, 1.0, x_hat, physics(), gains(), 4, stance, kFeet, f));
  const Eigen::Vector3d p = x_hat.segment<3>(0);
  const Eigen::Matrix<double, 6, 1> dw = wrench(f, stance, p) - wrench(f0, stance, p);
  const rpc::RpcPhysics ph = physics();
  EXPECT_NEAR(dw[0], ph.mass * 2.0 * (-0.1), 1e-6);                // kd_v x
  EXPECT_NEAR(dw[2], ph.mass * (50.0 * 0.01), 1e-6);                // kp_p z
  EXPECT_NEAR(dw[3], 0.07 * 400.0 * (-0.05), 1e-6);                 // roll back
  EXPECT_NEAR(dw[4], 0.26 * 40.0 * 0.2, 1e-6);                      // pitch rate damped
  EXPECT_NEAR(dw[5], 0.0, 1e-6);
}

// A trot's diagonal pair: torque about the pair's line is out of reach; the rest is delivered, and a roll
// error gets a correcting roll torque.
TEST(PlanTracking, DiagonalPairCorrectsRollWhereItCan) {
  const rpc::RpcPlan plan = still_plan();
  rpc::StateVec x_hat = plan.x[0];
  x_hat[3] = 0.05;
  const uint8_t stance[4] = {1, 0, 0, 1};  // FR + BL
  Eigen::Vector3d f[4], f0[4];
  for (int i = 0; i < 4; ++i) f[i] = f0[i] = stance[i] ? Eigen::Vector3d(0, 0, 44.0) : Eigen::Vector3d::Zero();
  ASSERT_TRUE(track_plan(plan, 1.0, x_hat, physics(), gains(), 4, stance, kFeet, f));
  const Eigen::Matrix<double, 6, 1> dw = wrench(f, stance, x_hat.segment<3>(0)) - wrench(f0, stance, x_hat.segment<3>(0));
  EXPECT_LT(dw[3], 0.0);  // rolls back
  const Eigen::Vector3d axis = (kFeet[3] - kFeet[0]).normalized();
  const Eigen::Matrix<double, 6, 1> dw_line = wrench(f, stance, kFeet[0]) - wrench(f0, stance, kFeet[0]);
  EXPECT_NEAR(dw_line.tail<3>().dot(axis), 0.0, 1e-9);  // nothing about the feet's line (the pair cannot)
  EXPECT_TRUE(f[1].isZero() && f[2].isZero());     // swing feet untouched
}

TEST(PlanTracking, CorrectionIsCappedAndForcesStayInThePyramid) {
  const rpc::RpcPlan plan = still_plan();
  rpc::StateVec x_hat = plan.x[0];
  x_hat[6] = 5.0;  // a huge velocity error
  const uint8_t stance[4] = {1, 1, 1, 1};
  Eigen::Vector3d f[4], f0[4];
  standing_forces(f, f0);
  PlanTrackingGains g = gains();
  g.max_correction_N = 10.0;
  ASSERT_TRUE(track_plan(plan, 1.0, x_hat, physics(), g, 4, stance, kFeet, f));
  for (int i = 0; i < 4; ++i) {
    EXPECT_LE((f[i] - f0[i]).norm(), 10.0 + 1e-9);
    EXPECT_LE(std::abs(f[i].x()), 0.5 * f[i].z() + 1e-12);
    EXPECT_GE(f[i].z(), 1.0);
  }
  const Eigen::Vector3d p = project_to_pyramid(Eigen::Vector3d(30, -30, 200), 0.5, 1.0, 150.0);
  EXPECT_DOUBLE_EQ(p.z(), 150.0);
  EXPECT_DOUBLE_EQ(p.x(), 30.0);
  EXPECT_DOUBLE_EQ(project_to_pyramid(Eigen::Vector3d(30, -30, 20), 0.5, 1.0, 150.0).y(), -10.0);
  EXPECT_DOUBLE_EQ(project_to_pyramid(Eigen::Vector3d(0, 0, -5), 0.5, 1.0, 150.0).z(), 1.0);
}

// Without a plan (a landing): the same feedback towards a target state; falling at 3 m/s gets an upward push.
TEST(PlanTracking, TowardsAStateWithoutAPlan) {
  rpc::StateVec target = rpc::StateVec::Zero(), x_hat = rpc::StateVec::Zero();
  target[2] = x_hat[2] = 0.29;
  x_hat[8] = -3.0;
  const uint8_t stance[4] = {1, 1, 1, 1};
  Eigen::Vector3d f[4], f0[4];
  standing_forces(f, f0);
  ASSERT_TRUE(track_state(target, x_hat, physics(), gains(), 4, stance, kFeet, f));
  double fz = 0.0;
  for (int i = 0; i < 4; ++i) fz += f[i].z() - f0[i].z();
  EXPECT_NEAR(fz, physics().mass * 10.0 * 3.0, 1e-6);
}

TEST(PlanTracking, NonFinitePlanIsRefused) {
  rpc::RpcPlan plan = still_plan();
  plan.x[0][3] = std::numeric_limits<double>::quiet_NaN();
  const uint8_t stance[4] = {1, 1, 1, 1};
  Eigen::Vector3d f[4];
  for (auto& v : f) v = Eigen::Vector3d(0, 0, 22.0);
  EXPECT_FALSE(track_plan(plan, 1.0, still_plan().x[0], physics(), gains(), 4, stance, kFeet, f));
  for (auto& v : f) EXPECT_TRUE(v.allFinite());
}

TEST(ControllerConfig, TrackingSectionIsReadAndChecked) {
  const ControllerConfig c = load_controller_config("config/controller/mini_cheetah.yaml");
  EXPECT_TRUE(c.tracking.enabled());
  EXPECT_GT(c.tracking.kp_theta.x(), 0.0);
  std::string text;
  {
    std::FILE* fp = std::fopen("config/controller/mini_cheetah.yaml", "r");
    ASSERT_NE(fp, nullptr);
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, fp)) > 0) text.append(buf, n);
    std::fclose(fp);
  }
  const size_t at = text.find("kd_rate: [");
  ASSERT_NE(at, std::string::npos);
  std::string bad = text;
  bad.replace(at, std::string("kd_rate: [").size(), "kd_rate: [-1, ");
  try {
    parse_controller_config(bad, "bad.yaml");
    FAIL() << "a negative gain was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("tracking.kd_rate"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cheetah::control
