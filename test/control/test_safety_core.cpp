// The library's safety layer (lib/src/control/safety_core.h) around the locomotion controller, with a
// scheduler that never plans (no solver: the rules are about the boundary, not the plan) and a robot whose
// sensors hold the stand pose: started only after all heard, a silent leg or IMU -> damping within its
// limit, a NaN or non-unit orientation -> finite damping, damping kept until an explicit stand-up.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "control/controller_config.h"
#include "control/safety_core.h"
#include "heuristics/heuristic_params.h"
#include "model/robot_model.h"
#include "rpc/rpc_config.h"

namespace cheetah::control {
namespace {

class NoPlans final : public RpcScheduler {
 public:
  explicit NoPlans(rpc::RpcBuilderContext ctx) : ctx_(std::move(ctx)) {}
  const rpc::RpcBuilderContext& context() const override { return ctx_; }
  bool wants_request(double) const override { return false; }
  void request(const rpc::RpcRequest&) override {}
  const rpc::RpcPlan* poll(double, bool* is_new) override {
    *is_new = false;
    return nullptr;
  }
  RpcSchedulerStats stats() const override { return {}; }

 private:
  rpc::RpcBuilderContext ctx_;
};

struct Bench {
  RobotModel model = load_robot_model("config/robots/mini_cheetah.yaml");
  ControllerConfig ccfg = load_controller_config("config/controller/mini_cheetah.yaml");
  rpc::RpcConfig rcfg = rpc::load_rpc_config(ccfg.rpc_config);
  HeuristicParams hp = load_heuristic_params(ccfg.heuristics);
  SafeController safe;
  FreshnessTracker fresh;
  SensorInput in;
  OperatorInput op;
  JointCommands out;
  double t = 0.0;

  explicit Bench(const SafetyOptions& so = SafetyOptions{})
      : safe(model, ccfg, rcfg, std::make_unique<NoPlans>(rpc::make_builder_context(model, rcfg, hp)), so) {
    for (int l = 0; l < 4; ++l) {
      in.q[3 * l + 1] = -0.8;
      in.q[3 * l + 2] = 1.68;
    }
    op.mode = Mode::kStandUp;
    op.gait = find_gait("stand");
  }
  // One tick 1 ms after the last; returns step()'s result.
  bool tick(bool imu_fresh = true, std::array<bool, 4> legs = {{true, true, true, true}}) {
    in.t = t;
    in.leg_valid = legs;
    const bool ok = safe.step(in, fresh.update(t, imu_fresh, legs), op, &out);
    t += 0.001;
    return ok;
  }
  Mode mode() const { return safe.controller().telemetry().mode; }
  bool all_damping() const {
    for (int k = 0; k < 12; ++k)
      if (out.kp[k] != 0.0 || out.kd[k] != ccfg.damping_kd || out.tau_ff[k] != 0.0) return false;
    return true;
  }
  bool all_finite() const {
    for (int k = 0; k < 12; ++k)
      for (double v : {out.q_des[k], out.qd_des[k], out.kp[k], out.kd[k], out.tau_ff[k]})
        if (!std::isfinite(v)) return false;
    return true;
  }
};

TEST(SafeController, StartsOnlyAfterImuAndEveryLegHeard) {
  Bench b;
  for (int k = 0; k < 10; ++k) {  // the IMU from tick 5 on, leg BR never
    b.tick(/*imu_fresh=*/k >= 5, {{true, true, false, true}});
    EXPECT_FALSE(b.safe.started()) << "tick " << k;
    for (int j = 0; j < 12; ++j) EXPECT_TRUE(b.out.kp[j] == 0.0 && b.out.kd[j] == 0.0 && b.out.tau_ff[j] == 0.0);
  }
  EXPECT_EQ(b.safe.controller().telemetry().ticks, 0u) << "the controller is not stepped before all are heard";
  b.tick(true, {{true, true, true, true}});
  EXPECT_TRUE(b.safe.started());
  EXPECT_EQ(b.safe.controller().telemetry().ticks, 1u);
  EXPECT_EQ(b.mode(), Mode::kStandUp);
  EXPECT_GT(b.out.kp[1], 0.0) << "stand-up gains once started";
}

TEST(SafeController, SilentLegGoesToDampingWithinLegSilent) {
  // Tighter than the controller's own leg watchdog (20 ms), so that this is the safety layer's rule.
  SafetyOptions so;
  so.leg_silent_s = 0.005;
  Bench b(so);
  for (int k = 0; k < 100; ++k) b.tick();
  ASSERT_EQ(b.mode(), Mode::kStandUp);
  const double t_last_fresh = b.t - 0.001;
  double t_damping = -1.0;
  for (int k = 0; k < 30 && t_damping < 0.0; ++k) {
    const double t = b.t;
    b.tick(true, {{true, true, false, true}});
    if (b.mode() == Mode::kDamping) t_damping = t;
    else EXPECT_EQ(b.safe.holds(), kHoldNone) << "t - last fresh " << t - t_last_fresh;
  }
  ASSERT_GT(t_damping, 0.0);
  EXPECT_GT(t_damping - t_last_fresh, so.leg_silent_s - 1e-9);
  EXPECT_LE(t_damping - t_last_fresh, so.leg_silent_s + 0.0015);
  EXPECT_TRUE(b.safe.holds() & kHoldLegSilent);
  EXPECT_TRUE(b.all_damping());
  EXPECT_NE(std::strstr(b.safe.event(), "leg BR silent"), nullptr) << b.safe.event();
  EXPECT_NEAR(b.safe.hold_since_t(), t_damping, 1e-12);

  // The leg answers again: the hold goes, damping stays until an explicit stand-up.
  b.op.mode = Mode::kStand;
  for (int k = 0; k < 10; ++k) b.tick();
  EXPECT_EQ(b.safe.holds(), kHoldNone);
  EXPECT_EQ(b.mode(), Mode::kDamping);
  EXPECT_NE(std::strstr(b.safe.event(), "answering again"), nullptr) << b.safe.event();
  b.op.mode = Mode::kStandUp;
  b.tick();
  EXPECT_EQ(b.mode(), Mode::kStandUp);
}

TEST(SafeController, SilentImuGoesToDampingAfterImuTimeout) {
  Bench b;
  for (int k = 0; k < 50; ++k) b.tick();
  const double t_last_fresh = b.t - 0.001;
  double t_damping = -1.0;
  for (int k = 0; k < 100 && t_damping < 0.0; ++k) {
    const double t = b.t;
    b.tick(/*imu_fresh=*/false);
    if (b.mode() == Mode::kDamping) t_damping = t;
  }
  ASSERT_GT(t_damping, 0.0);
  EXPECT_GT(t_damping - t_last_fresh, SafetyOptions{}.imu_timeout_s - 1e-9);
  EXPECT_LE(t_damping - t_last_fresh, SafetyOptions{}.imu_timeout_s + 0.0015);
  EXPECT_EQ(b.safe.holds(), static_cast<uint32_t>(kHoldImuSilent));
  EXPECT_TRUE(b.all_damping());
  EXPECT_NE(std::strstr(b.safe.event(), "IMU silent"), nullptr) << b.safe.event();
}

TEST(SafeController, NonFiniteSensorGivesFiniteDamping) {
  Bench b;
  for (int k = 0; k < 50; ++k) b.tick();
  b.in.accel_B.x() = std::nan("");
  EXPECT_FALSE(b.tick());
  EXPECT_EQ(b.mode(), Mode::kDamping);
  EXPECT_TRUE(b.all_finite());
  EXPECT_TRUE(b.all_damping());
  // A NaN joint reading too.
  b.in.accel_B.x() = 0.0;
  b.in.q[4] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(b.tick());
  EXPECT_TRUE(b.all_finite());
  EXPECT_TRUE(b.all_damping());
  EXPECT_EQ(b.safe.nonfinite_outputs(), 0u);
}

TEST(SafeController, NonUnitOrientationGivesDamping) {
  Bench b;
  for (int k = 0; k < 50; ++k) b.tick();
  b.in.quat_WB = Eigen::Quaterniond(2.0, 0.0, 0.0, 0.0);
  EXPECT_FALSE(b.tick());
  EXPECT_EQ(b.mode(), Mode::kDamping);
  EXPECT_TRUE(b.all_finite());
  EXPECT_TRUE(b.all_damping());
  EXPECT_EQ(b.safe.bad_orientation_inputs(), 1u);
  // A nearly unit one (sensor rounding) is used as it is.
  b.in.quat_WB = Eigen::Quaterniond(1.01, 0.0, 0.0, 0.0);
  b.op.mode = Mode::kStandUp;
  EXPECT_TRUE(b.tick());
  EXPECT_EQ(b.mode(), Mode::kStandUp);
}

TEST(FreshnessTracker, AgesFromFlags) {
  FreshnessTracker f;
  f.update(0.0, false, {{false, true, true, true}});
  EXPECT_FALSE(f.freshness().imu_heard);
  EXPECT_FALSE(f.freshness().leg_heard[0]);
  f.update(0.010, true, {{true, false, true, true}});
  EXPECT_TRUE(f.freshness().imu_heard);
  EXPECT_DOUBLE_EQ(f.freshness().imu_age_s, 0.0);
  EXPECT_DOUBLE_EQ(f.freshness().leg_silent_s[1], 0.010);
  f.update(0.025, false, {{true, false, true, true}});
  EXPECT_DOUBLE_EQ(f.freshness().imu_age_s, 0.015);
  EXPECT_DOUBLE_EQ(f.freshness().leg_silent_s[1], 0.025);
  EXPECT_DOUBLE_EQ(f.freshness().leg_silent_s[0], 0.0);
}

}  // namespace
}  // namespace cheetah::control
