// The controller's own mode logic and drive of the legs (lib/src/control/locomotion_controller.h), with a
// scheduler that never plans (the heuristics carry every balancing tick) and sensors that hold the stand
// pose with the weight on the feet: passive -> stand-up -> stand after stand_up_time_s, the telemetry's gait in stand and locomotion,
// finite damping on a NaN sensor, and no feed-forward torque beyond tau_max.
#include <gtest/gtest.h>

#include <cmath>

#include "control/locomotion_controller.h"
#include "stage_fixtures.h"

namespace cheetah::control {
namespace {

using testing::RecordingScheduler;
using testing::SchedulerLog;
using testing::ShippedConfig;

struct Drive {
  ShippedConfig cfg;
  SchedulerLog log;
  std::unique_ptr<LocomotionController> ctrl;
  SensorInput in;
  OperatorInput op;
  JointCommands out;
  int tick_count = 0;
  double max_tau_ratio = 0.0;  // max over ticks and joints of |tau_ff| / tau_max

  explicit Drive(double tau_max_scale = 1.0) {
    for (auto& leg : cfg.model.legs) leg.tau_max *= tau_max_scale;
    log.wants = false;
    ctrl = std::make_unique<LocomotionController>(cfg.model, cfg.ccfg, cfg.rcfg,
                                                  std::make_unique<RecordingScheduler>(cfg.context(), &log));
    // The stand pose, the motors holding a quarter of the weight each (so the feet feel the ground).
    const Eigen::Vector3d f_W(0.0, 0.0, cfg.model.mass * 9.81 / 4);
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d tau = foot_jacobian(cfg.model.legs[i], cfg.model.legs[i].q_stand).transpose() * -f_W;
      for (int j = 0; j < 3; ++j) {
        in.q[3 * i + j] = cfg.model.legs[i].q_stand[j];
        in.tau[3 * i + j] = tau[j];
      }
    }
  }
  // One 1 ms tick; checks the command it wrote.
  bool tick() {
    in.t = 0.001 * tick_count++;
    const bool ok = ctrl->step(in, op, &out);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 3; ++j) {
        const int k = 3 * i + j;
        for (double v : {out.q_des[k], out.qd_des[k], out.kp[k], out.kd[k], out.tau_ff[k]})
          EXPECT_TRUE(std::isfinite(v)) << "joint " << k << " at t " << in.t;
        const double tau_max = cfg.model.legs[i].tau_max[j];
        EXPECT_LE(std::abs(out.tau_ff[k]), tau_max) << "joint " << k << " at t " << in.t;
        EXPECT_GE(out.kp[k], 0.0);
        EXPECT_GE(out.kd[k], 0.0);
        max_tau_ratio = std::max(max_tau_ratio, std::abs(out.tau_ff[k]) / tau_max);
      }
    return ok;
  }
  void run_until(double t) {
    while (0.001 * tick_count <= t + 1e-9) tick();
  }
  Mode mode() const { return ctrl->telemetry().mode; }
};

TEST(LocomotionController, ModesTelemetryAndDamping) {
  Drive d;
  EXPECT_EQ(d.mode(), Mode::kPassive);
  d.op.mode = Mode::kPassive;
  d.tick();
  EXPECT_EQ(d.mode(), Mode::kPassive);
  for (int k = 0; k < 12; ++k) EXPECT_EQ(d.out.kp[k], 0.0);

  d.op.mode = Mode::kStandUp;
  const double t_stand_up = 0.001 * d.tick_count;
  d.tick();
  EXPECT_EQ(d.mode(), Mode::kStandUp);
  EXPECT_EQ(d.out.kp[1], d.cfg.ccfg.stand_up_kp);
  // Asked to stand half way through: the stand-up runs its full time first.
  d.run_until(t_stand_up + 0.5 * d.cfg.ccfg.stand_up_time_s);
  EXPECT_EQ(d.mode(), Mode::kStandUp);
  d.op.mode = Mode::kStand;
  d.run_until(t_stand_up + d.cfg.ccfg.stand_up_time_s - 0.002);
  EXPECT_EQ(d.mode(), Mode::kStandUp);
  d.run_until(t_stand_up + d.cfg.ccfg.stand_up_time_s + 0.002);
  EXPECT_EQ(d.mode(), Mode::kStand);
  d.run_until(t_stand_up + d.cfg.ccfg.stand_up_time_s + 0.3);
  ASSERT_EQ(d.mode(), Mode::kStand) << d.ctrl->telemetry().message;
  EXPECT_EQ(d.ctrl->telemetry().gait, GaitId::kStand);
  EXPECT_FALSE(d.ctrl->telemetry().recovering);
  EXPECT_TRUE(d.ctrl->telemetry().fallback) << "no plans: the heuristics";
  EXPECT_TRUE(d.log.requests.empty()) << "the scheduler never wanted one";
  double fz = 0.0;
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(d.ctrl->telemetry().leg[i].source, PlanSource::kHeuristic);
    fz += d.ctrl->telemetry().leg[i].f_W.z();
  }
  EXPECT_GT(fz, 0.5 * d.cfg.model.mass * 9.81) << "standing on four heuristic forces";

  // Locomotion with the default gait.
  d.op.mode = Mode::kLocomotion;
  d.op.gait = nullptr;
  d.tick();
  EXPECT_EQ(d.mode(), Mode::kLocomotion);
  EXPECT_EQ(d.ctrl->telemetry().gait, GaitId::kTrot);
  d.run_until(0.001 * d.tick_count + 0.3);
  ASSERT_EQ(d.mode(), Mode::kLocomotion) << d.ctrl->telemetry().message;
  EXPECT_EQ(d.ctrl->telemetry().gait, GaitId::kTrot);

  // A NaN sensor: damping at once, finite commands.
  d.in.q[4] = std::nan("");
  EXPECT_FALSE(d.tick());
  EXPECT_EQ(d.mode(), Mode::kDamping);
  for (int k = 0; k < 12; ++k) {
    EXPECT_EQ(d.out.kp[k], 0.0);
    EXPECT_EQ(d.out.kd[k], d.cfg.ccfg.damping_kd);
    EXPECT_EQ(d.out.tau_ff[k], 0.0);
  }
  EXPECT_EQ(d.ctrl->telemetry().nonfinite_inputs, 1u);
  // Good data again: damping stays until an explicit stand-up.
  d.in.q[4] = d.cfg.model.legs[1].q_stand[1];
  d.tick();
  EXPECT_EQ(d.mode(), Mode::kDamping);
  d.op.mode = Mode::kStandUp;
  d.tick();
  EXPECT_EQ(d.mode(), Mode::kStandUp);
}

// A held stand-up command keeps the stand-up's joint PD: only stand or locomotion end it.
TEST(LocomotionController, HeldStandUpCommandStaysInStandUp) {
  Drive d;
  d.op.mode = Mode::kStandUp;
  d.run_until(2.0 * d.cfg.ccfg.stand_up_time_s);
  EXPECT_EQ(d.mode(), Mode::kStandUp);
  d.op.mode = Mode::kLocomotion;
  d.tick();
  EXPECT_EQ(d.mode(), Mode::kLocomotion);
  EXPECT_EQ(d.ctrl->telemetry().gait, GaitId::kTrot);
}

// Torque limits low enough that the stand-up's gravity share and the stance forces need more: the feed-
// forward torques stop at tau_max.
TEST(LocomotionController, FeedForwardTorqueStaysWithinTauMax) {
  Drive d(/*tau_max_scale=*/0.05);
  d.op.mode = Mode::kStandUp;
  d.run_until(0.8 * d.cfg.ccfg.stand_up_time_s);
  EXPECT_GT(d.max_tau_ratio, 1.0 - 1e-12) << "the limit was reached in stand-up";
  d.max_tau_ratio = 0.0;
  d.op.mode = Mode::kStand;
  d.run_until(d.cfg.ccfg.stand_up_time_s + 0.2);
  EXPECT_EQ(d.mode(), Mode::kStand) << d.ctrl->telemetry().message;
  EXPECT_GT(d.max_tau_ratio, 1.0 - 1e-12) << "and in stand";
}

}  // namespace
}  // namespace cheetah::control
