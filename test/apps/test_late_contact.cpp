// Late contact in the closed loop (thesis Fig. 2-9): trotting off a 0.12 m ledge, the feet whose scheduled
// touchdown finds no ground are not given force until they find it.  Judged from simulator truth on every
// control tick: a leg scheduled in stance that has had no true contact since its stance began, 40 ms or more
// into that stance (the event FSM's 15 ms grace plus the contact estimate's lag) and with its foot clearly
// in the air (more than the contact estimator's height sigma, sigma_zg = 2 cm, above the ground: a foot
// closer than that may be judged touching by the fused estimate, and is, 1 ms before it lands), is commanded
// no force.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "apps/run/experiment.h"

namespace cheetah::run {
namespace {

struct LedgeRun {
  ExperimentResult res;
  int late_ticks = 0, pushed_ticks = 0;
  double max_force = 0.0;
};

LedgeRun trot_off_the_ledge(double latency_ms) {
  RunOptions opt;
  opt.gait = "trot";
  opt.vx = 1.5;
  opt.duration_s = 5.0;
  opt.scenario = "config/experiments/scenarios/ramp_drop_dry.yaml";
  opt.rpc_latency_ms = latency_ms;  // deterministic
  std::array<bool, 4> stance_prev{{true, true, true, true}}, touched{{true, true, true, true}};
  std::array<double, 4> t_stance{};
  LedgeRun out;
  out.res = run_experiment(opt, [&](const TraceRow& r) {
    for (int i = 0; i < 4; ++i) {
      const bool contact = r.f_true_W[i].z() > 0.0;
      if (r.stance[i] && !stance_prev[i]) {
        touched[i] = false;
        t_stance[i] = r.t;
      }
      if (r.stance[i] && contact) touched[i] = true;
      stance_prev[i] = r.stance[i];
      const double foot_height = r.foot_W[i].z() - 0.02;  // the foot sphere's radius
      if (r.stance[i] && !touched[i] && r.t - t_stance[i] >= 0.04 && foot_height > 0.02) {
        ++out.late_ticks;
        out.max_force = std::max(out.max_force, r.f_cmd_W[i].norm());
        if (r.f_cmd_W[i].norm() > 0.5) ++out.pushed_ticks;
      }
    }
  });
  return out;
}

TEST(LateContact, TrottingOffALedgeFeetStepIntoTheAirAndTheRobotGoesOn) {
  const LedgeRun run = trot_off_the_ledge(10.0);
  ASSERT_TRUE(run.res.error.empty()) << run.res.error;
  EXPECT_FALSE(run.res.summary.fell) << run.res.summary.fall_cause;
  EXPECT_GT(run.res.summary.distance_m, 4.0);
  // The ledge is met: feet do step into the air at a scheduled touchdown.
  EXPECT_GE(run.late_ticks, 10);
}

// Late feet get no force before they land, at several forced latencies (one latency alone passed by luck while
// the late flags did not reach the RPC problem).
TEST(LateContact, LateFeetGetNoForceUntilTheyLandAtEveryLatency) {
  for (const double latency_ms : {8.0, 10.0, 11.0}) {
    const LedgeRun run = trot_off_the_ledge(latency_ms);
    ASSERT_TRUE(run.res.error.empty()) << run.res.error;
    EXPECT_EQ(run.pushed_ticks, 0) << latency_ms << " ms: max commanded force on a late foot " << run.max_force
                                   << " N";
  }
}

}  // namespace
}  // namespace cheetah::run
