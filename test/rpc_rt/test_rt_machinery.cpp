// Delay compensation (5.1-5.3), the asynchronous solution filter (5.3), the stand/trot switch policy and the
// shifted warm start.
#include <gtest/gtest.h>

#include <cmath>

#include "rpc/delay_compensation.h"
#include "control/gait_switch_policy.h"
#include "rpc/problem_builder.h"
#include "control/solution_filter.h"
#include "rpc/warm_start.h"

using namespace cheetah;
using namespace cheetah::rpc;
using namespace cheetah::control;

TEST(SolveTimeFilter, FirstOrderAverage) {
  SolveTimeFilter f(0.2, 0.01);
  EXPECT_DOUBLE_EQ(f.value(), 0.01);
  f.update(0.02);
  EXPECT_NEAR(f.value(), 0.012, 1e-15);
  f.update(NAN);
  f.update(-1.0);
  EXPECT_NEAR(f.value(), 0.012, 1e-15);
  EXPECT_EQ(f.count(), 1);
  for (int i = 0; i < 200; ++i) f.update(0.03);
  EXPECT_NEAR(f.value(), 0.03, 1e-12);
}

namespace {
RpcPhysics physics() {
  RpcPhysics p;
  p.hip_B = {{0.19, -0.049, 0}, {0.19, 0.049, 0}, {-0.19, -0.049, 0}, {-0.19, 0.049, 0}};
  return p;
}
}  // namespace

TEST(DelayCompensation, BallisticWithoutContact) {
  StateVec x = StateVec::Zero();
  x << 0.1, 0.2, 0.3, 0.01, 0.02, 0.5, 1.0, -0.5, 0.2, 0.1, -0.2, 0.3;
  const StateVec y = predict_state(x, AppliedInputs{}, physics(), 0.02);
  EXPECT_NEAR(y[0], 0.1 + 1.0 * 0.02, 1e-15);
  EXPECT_NEAR(y[2], 0.3 + 0.2 * 0.02 - 0.5 * 9.81 * 0.02 * 0.02, 1e-15);
  EXPECT_NEAR(y[8], 0.2 - 9.81 * 0.02, 1e-15);
  EXPECT_NEAR(y[5], 0.5 + 0.3 * 0.02, 1e-15);
  EXPECT_NEAR(y[11], 0.3, 1e-15);
}

TEST(DelayCompensation, MatchesFineIntegrationOfTheNlpDynamics) {
  // Constant forces at fixed feet: compare with a 1e5-step explicit integration of the same model
  // (pddot = sum f / m + g, Thetaddot = I^-1 Rz^T sum r x f, inputs at the starting state).
  const RpcPhysics ph = physics();
  StateVec x = StateVec::Zero();
  x << 0.0, 0.0, 0.28, 0.0, 0.0, 0.7, 0.5, 0.2, 0.0, 0.0, 0.0, 1.0;
  Eigen::Vector3d f[4] = {{5, 2, 30}, {-3, 1, 20}, {0, 0, 25}, {1, -4, 15}};
  Eigen::Vector3d feet[4] = {{0.2, -0.1, 0}, {0.2, 0.12, 0}, {-0.18, -0.1, 0}, {-0.2, 0.1, 0}};
  uint8_t stance[4] = {1, 1, 1, 0};
  AppliedInputs u{4, f, feet, stance};
  const double dt = 0.03;
  const StateVec y = predict_state(x, u, ph, dt);
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), T = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    F += f[i];
    T += (feet[i] - x.head<3>()).cross(f[i]);
  }
  const Eigen::Vector3d a = F / ph.mass - Eigen::Vector3d(0, 0, ph.gravity);
  const Eigen::Vector3d al =
      ph.inertia_B.inverse() * (Eigen::AngleAxisd(x[5], Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose() * T);
  StateVec z = x;
  const int n = 100000;
  const double h = dt / n;
  for (int j = 0; j < n; ++j) {
    z.segment<3>(0) += z.segment<3>(6) * h + 0.5 * a * h * h;
    z.segment<3>(3) += z.segment<3>(9) * h + 0.5 * al * h * h;
    z.segment<3>(6) += a * h;
    z.segment<3>(9) += al * h;
  }
  EXPECT_LT((y - z).norm(), 1e-9);
  // The leg with stance = 0 contributes nothing.
  uint8_t all[4] = {1, 1, 1, 1};
  EXPECT_GT((predict_state(x, AppliedInputs{4, f, feet, all}, ph, dt) - y).norm(), 1e-6);
}

TEST(DelayCompensation, WeightSupportedBodyCoastsAtConstantVelocity) {
  const RpcPhysics ph = physics();
  StateVec x = StateVec::Zero();
  x[2] = 0.29;
  x[6] = 1.0;
  Eigen::Vector3d f[4], feet[4];
  uint8_t stance[4] = {1, 1, 1, 1};
  for (int i = 0; i < 4; ++i) {
    f[i] = Eigen::Vector3d(0, 0, ph.mass * ph.gravity / 4);
    feet[i] = Eigen::Vector3d(ph.hip_B[i].x(), ph.hip_B[i].y(), 0.0);
  }
  const StateVec y = predict_state(x, AppliedInputs{4, f, feet, stance}, ph, 0.025);
  EXPECT_NEAR(y[0], 0.025, 1e-14);
  EXPECT_NEAR(y[2], 0.29, 1e-14);
  EXPECT_NEAR(y.segment<3>(3).norm() + y.segment<3>(9).norm(), 0.0, 1e-12);
}

namespace {
// Trot, legs 0 and 3 (FR, BL: offset 0) in stance 10 ms before lift-off, legs 1 and 2 in swing 10 ms before
// touchdown; FR and BL push with 0.75 m g each (the body accelerates up at g / 2 while they do).
struct Switching {
  RpcPhysics ph = physics();
  const GaitDef& trot = *find_gait("trot");
  double phase[4];
  Eigen::Vector3d f[4], feet[4];
  uint8_t stance[4] = {1, 0, 0, 1};
  StateVec x = StateVec::Zero();
  Switching() {
    const double lead = 0.01 / trot.period_s;
    phase[0] = phase[3] = trot.switching_phase - lead;
    phase[1] = phase[2] = 1.0 - lead;
    for (int i = 0; i < 4; ++i) {
      f[i] = stance[i] ? Eigen::Vector3d(0, 0, 0.75 * ph.mass * ph.gravity) : Eigen::Vector3d::Zero();
      feet[i] = Eigen::Vector3d(ph.hip_B[i].x(), ph.hip_B[i].y(), 0.0);
    }
    x[2] = 0.29;
  }
  AppliedInputs inputs() const { return AppliedInputs{4, f, feet, stance}; }
};
}  // namespace

TEST(DelayCompensation, ScheduledPredictionFollowsTheContactChanges) {
  Switching s;
  // No plan: the held forces until the pair lifts off at 10 ms, then the landing pair carries m g / 2 each.
  const StateVec y = predict_state_scheduled(s.x, s.inputs(), nullptr, 0.0, s.trot, s.phase, s.ph, 0.02);
  EXPECT_NEAR(y[8], 0.5 * s.ph.gravity * 0.01, 1e-9);
  // Holding the forces over the whole delay (the thesis' 5.1) predicts twice the vertical speed.
  EXPECT_NEAR(predict_state(s.x, s.inputs(), s.ph, 0.02)[8], 0.5 * s.ph.gravity * 0.02, 1e-9);
  // Within one contact mode it is the held-input prediction (symmetric feet: no torque, exact in steps).
  const StateVec y1 = predict_state_scheduled(s.x, s.inputs(), nullptr, 0.0, s.trot, s.phase, s.ph, 0.008);
  EXPECT_LT((y1 - predict_state(s.x, s.inputs(), s.ph, 0.008)).norm(), 1e-12);
}

namespace {
// A previous solve from t = 0: one 0.1 s segment with legs 1 and 2 in contact (the pair that lands at
// 10 ms) pushing with fz each, flat knots at roll `roll`.
PreviousSolve landing_plan(double fz, double roll) {
  PreviousSolve prev;
  prev.valid = true;
  prev.t_start = 0.0;
  prev.dt = {0.1};
  prev.contact = {{0, 1, 1, 0}};
  prev.solution.x.assign(2, StateVec::Zero());
  for (auto& k : prev.solution.x) {
    k[2] = 0.29;
    k[3] = roll;
  }
  prev.solution.f_W = {std::vector<Eigen::Vector3d>(4, Eigen::Vector3d(0, 0, fz))};
  prev.solution.r_W = {std::vector<Eigen::Vector3d>(4, Eigen::Vector3d::Zero())};
  const RpcPhysics ph = physics();
  for (int i = 0; i < 4; ++i) prev.solution.r_W[0][i] = Eigen::Vector3d(ph.hip_B[i].x(), ph.hip_B[i].y(), -0.29);
  return prev;
}
}  // namespace

TEST(DelayCompensation, ScheduledPredictionUsesThePreviousPlansForces) {
  Switching s;
  // The landing pair carries the plan's 0.6 m g each from 10 ms (not m g / 2): +0.2 g for the second 10 ms.
  const PreviousSolve prev = landing_plan(0.6 * s.ph.mass * s.ph.gravity, 0.0);
  const StateVec y = predict_state_scheduled(s.x, s.inputs(), &prev, 0.0, s.trot, s.phase, s.ph, 0.02);
  EXPECT_NEAR(y[8], 0.5 * s.ph.gravity * 0.01 + 0.2 * s.ph.gravity * 0.01, 1e-9);
  // Outside the plan's horizon the fallback of no plan.
  const StateVec late = predict_state_scheduled(s.x, s.inputs(), &prev, 5.0, s.trot, s.phase, s.ph, 0.02);
  EXPECT_NEAR(late[8], 0.5 * s.ph.gravity * 0.01, 1e-9);
}

TEST(DelayCompensation, ScheduledPredictionModelsTheTrackersFeedback) {
  // Standing on four feet, each carrying m g / 4 (no net wrench); the plan is rolled 0.1 rad.
  const RpcPhysics ph = physics();
  const GaitDef& stand = *find_gait("stand");
  const double phase[4] = {0.5, 0.5, 0.5, 0.5};
  Eigen::Vector3d f[4], feet[4];
  uint8_t stance[4] = {1, 1, 1, 1};
  for (int i = 0; i < 4; ++i) {
    f[i] = Eigen::Vector3d(0, 0, ph.mass * ph.gravity / 4);
    feet[i] = Eigen::Vector3d(ph.hip_B[i].x(), ph.hip_B[i].y(), 0.0);
  }
  const AppliedInputs u{4, f, feet, stance};
  StateVec x = StateVec::Zero();
  x[2] = 0.29;
  PreviousSolve prev = landing_plan(ph.mass * ph.gravity / 4, 0.1);
  prev.contact = {{1, 1, 1, 1}};
  TrackingGains fb;
  fb.kp_theta = Eigen::Vector3d(400, 400, 0);
  fb.kd_rate = Eigen::Vector3d(40, 40, 5);
  // Without feedback the balanced forces do not roll the body.
  const StateVec open = predict_state_scheduled(x, u, &prev, 0.0, stand, phase, ph, 0.05);
  EXPECT_NEAR(open[3], 0.0, 1e-12);
  // With it, the body turns towards the plan's roll, not past it.
  fb.max_correction_N = 100.0;
  const StateVec closed = predict_state_scheduled(x, u, &prev, 0.0, stand, phase, ph, 0.05, fb);
  EXPECT_GT(closed[3], 0.01);
  EXPECT_LT(closed[3], 0.1);
  EXPECT_GT(closed[9], 0.0);
  // The loop caps each foot's correction: so does the prediction.
  fb.max_correction_N = 2.0;
  const StateVec capped = predict_state_scheduled(x, u, &prev, 0.0, stand, phase, ph, 0.05, fb);
  EXPECT_GT(capped[3], 0.0);
  EXPECT_LT(capped[3], 0.5 * closed[3]);
  // A trot pair alone cannot roll the body about its diagonal: far less than four feet.
  Switching sw;
  const PreviousSolve pair = landing_plan(0.5 * sw.ph.mass * sw.ph.gravity, 0.1);
  fb.max_correction_N = 100.0;
  const StateVec trot = predict_state_scheduled(sw.x, sw.inputs(), &pair, 0.0, sw.trot, sw.phase, sw.ph, 0.05, fb);
  EXPECT_LT(trot[3], 0.5 * closed[3]);
  // The plan's state between its knots; none outside its horizon.
  StateVec xp;
  ASSERT_TRUE(planned_state_at(prev, 0.05, &xp));
  EXPECT_NEAR(xp[3], 0.1, 1e-15);
  EXPECT_FALSE(planned_state_at(prev, 0.2, &xp));
}

TEST(DelayCompensation, PhasesAdvanceByDtOverPeriod) {
  const GaitDef& trot = *find_gait("trot");
  double ph[4] = {0.45, 0.95, 0.0, 0.5};
  predict_phases(trot, 0.03, ph, 4);  // + 0.06
  EXPECT_NEAR(ph[0], 0.51, 1e-12);
  EXPECT_NEAR(ph[1], 0.01, 1e-12);
  EXPECT_NEAR(ph[2], 0.06, 1e-12);
  EXPECT_NEAR(ph[3], 0.56, 1e-12);
  double st[4] = {0.5, 0.5, 0.5, 0.5};
  predict_phases(*find_gait("stand"), 0.03, st, 4);
  EXPECT_EQ(st[0], 0.5);
}

namespace {

// A two-segment plan for two legs: leg 0 in stance then swing, leg 1 in swing then stance.
RpcPlan small_plan(uint64_t id, double t_start, double fz) {
  RpcPlan p;
  p.id = id;
  p.status = SolveStatus::kSuccess;
  p.t_start = t_start;
  p.num_segments = 2;
  p.num_legs = 2;
  p.dt[0] = 0.1;
  p.dt[1] = 0.1;
  p.contact[0] = {1, 0};
  p.contact[1] = {0, 1};
  for (int k = 0; k < 3; ++k) p.x[k] = StateVec::Zero();
  p.x[1][0] = 0.05;
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 2; ++i) {
      p.f_W[k][i] = p.contact[k][i] ? Eigen::Vector3d(0, 0, fz) : Eigen::Vector3d::Zero();
      p.r_W[k][i] = Eigen::Vector3d(0.2, i ? 0.1 : -0.1, -0.29);
    }
  return p;
}

struct FilterRig {
  uint8_t sched[2] = {1, 0};
  Eigen::Vector3d hf[2] = {{0, 0, 44}, {0, 0, 44}};
  Eigen::Vector3d hs[2] = {{1, 1, 0}, {2, 2, 0}};
  LegTarget out[2];
  FilterInput in(double t) {
    FilterInput f;
    f.t = t;
    f.num_legs = 2;
    f.scheduled_stance = sched;
    f.heuristic_f_W = hf;
    f.heuristic_footstep_W = hs;
    return f;
  }
};

}  // namespace

TEST(SolutionFilter, UsesThePlanWhenModesAgree) {
  SolutionFilter filt(0.0, 0.0);
  FilterRig rig;
  const RpcPlan plan = small_plan(1, 0.0, 60.0);
  filt.update(&plan, rig.in(0.05), rig.out);
  EXPECT_EQ(rig.out[0].source, PlanSource::kRpc);
  EXPECT_EQ(rig.out[1].source, PlanSource::kRpc);
  EXPECT_NEAR(rig.out[0].f_W.z(), 60.0, 1e-12);
  EXPECT_EQ(rig.out[1].f_W.norm(), 0.0);
  // Swing leg 1: the plan's touchdown point is the CoM at knot 1 plus r in segment 1.
  EXPECT_LT((rig.out[1].footstep_W - Eigen::Vector3d(0.25, 0.1, -0.29)).norm(), 1e-12);
}

TEST(SolutionFilter, FallsBackPerLegOnModeMismatchUntilASynchronizedPlan) {
  SolutionFilter filt(0.0, 0.0);
  FilterRig rig;
  const RpcPlan plan = small_plan(1, 0.0, 60.0);
  rig.sched[1] = 1;  // the schedule already has leg 1 down; the plan says swing for "now"
  filt.update(&plan, rig.in(0.05), rig.out);
  EXPECT_EQ(rig.out[0].source, PlanSource::kRpc);
  EXPECT_EQ(rig.out[1].source, PlanSource::kHeuristic);
  EXPECT_NEAR(rig.out[1].f_W.z(), 44.0, 1e-12);
  EXPECT_EQ(filt.mismatch_count(), 1u);
  // Later in the same plan the modes agree again (segment 1 has leg 1 in stance), but the leg stays on the
  // heuristics until a newer plan arrives.
  filt.update(&plan, rig.in(0.15), rig.out);
  EXPECT_EQ(rig.out[1].source, PlanSource::kHeuristic);
  // A new plan that agrees for leg 1 now brings it back to the RPC.
  RpcPlan p2 = small_plan(2, 0.1, 70.0);
  p2.contact[0] = {0, 1};
  p2.f_W[0][1] = Eigen::Vector3d(0, 0, 70.0);
  rig.sched[0] = 0;
  filt.update(&p2, rig.in(0.15), rig.out);
  EXPECT_EQ(rig.out[1].source, PlanSource::kRpc);
  EXPECT_NEAR(rig.out[1].f_W.z(), 70.0, 1e-12);
}

TEST(SolutionFilter, HeuristicsWithoutAPlanOrAfterItsHorizon) {
  SolutionFilter filt(0.0, 0.0);
  FilterRig rig;
  filt.update(nullptr, rig.in(0.0), rig.out);
  EXPECT_EQ(rig.out[0].source, PlanSource::kHeuristic);
  EXPECT_NEAR(rig.out[0].f_W.z(), 44.0, 1e-12);
  EXPECT_EQ(rig.out[1].f_W.norm(), 0.0);  // scheduled swing: no force even from the heuristics
  EXPECT_LT((rig.out[1].footstep_W - rig.hs[1]).norm(), 1e-12);
  const RpcPlan plan = small_plan(1, 0.0, 60.0);
  filt.update(&plan, rig.in(0.5), rig.out);  // the plan ended at 0.2 s
  EXPECT_EQ(rig.out[0].source, PlanSource::kHeuristic);
}

TEST(SolutionFilter, SmoothsForcesAndFootstepsAcrossSolutions) {
  const double tau = 0.01;
  SolutionFilter filt(tau, tau);
  FilterRig rig;
  const RpcPlan p1 = small_plan(1, 0.0, 60.0);
  filt.update(&p1, rig.in(0.0), rig.out);
  EXPECT_NEAR(rig.out[0].f_W.z(), 60.0, 1e-12);  // the first command is taken as is
  RpcPlan p2 = small_plan(2, 0.0, 80.0);
  p2.r_W[1][1].y() = 0.2;  // the new plan moves leg 1's touchdown 0.1 m to the left
  double t = 0.0;
  double prev_f = 60.0, prev_y = 0.1;
  for (int j = 1; j <= 20; ++j) {
    t = 0.001 * j;
    filt.update(&p2, rig.in(t), rig.out);
    const double f = rig.out[0].f_W.z(), y = rig.out[1].footstep_W.y();
    EXPECT_GT(f, prev_f);
    EXPECT_LT(f - prev_f, 20.0 * 0.1 + 1e-12);  // no jump: one 1 ms step moves at most 1 - exp(-0.1) of the gap
    EXPECT_GT(y, prev_y);
    prev_f = f;
    prev_y = y;
  }
  EXPECT_NEAR(prev_f, 80.0 - 20.0 * std::exp(-0.02 / tau), 1e-9);
  EXPECT_NEAR(prev_y, 0.2 - 0.1 * std::exp(-0.02 / tau), 1e-9);
}

TEST(SolutionFilter, SwingLegForceDropsAtOnce) {
  SolutionFilter filt(0.05, 0.05);
  FilterRig rig;
  const RpcPlan p1 = small_plan(1, 0.0, 60.0);
  filt.update(&p1, rig.in(0.05), rig.out);
  rig.sched[0] = 0;
  filt.update(&p1, rig.in(0.11), rig.out);  // leg 0 lifts off at 0.1 s in both plan and schedule
  EXPECT_EQ(rig.out[0].f_W.norm(), 0.0);
  EXPECT_EQ(rig.out[0].source, PlanSource::kRpc);
}

namespace {
RpcConfig switch_config() {
  RpcConfig c;
  c.step_trigger_speed_mps = 0.3;
  c.step_trigger_tilt_rad = 0.25;
  c.settle_speed_mps = 0.1;
  c.settle_tilt_rad = 0.08;
  c.settle_time_s = 0.5;
  c.recovery_gait = "trot";
  c.recovery_period_s = 0.0;  // the gait's own period
  return c;
}
}  // namespace

TEST(GaitSwitchPolicy, PushedStandingRobotTrotsThenStandsAgain) {
  GaitSwitchPolicy pol(switch_config());
  const GaitDef* stand = find_gait("stand");
  StateVec x = StateVec::Zero();
  EXPECT_EQ(pol.update(stand, x, 0.0), stand);
  x[7] = 1.5;  // the push
  EXPECT_EQ(pol.update(stand, x, 0.1)->id, GaitId::kTrot);
  EXPECT_TRUE(pol.recovering());
  x[7] = 0.2;  // slowing, but above the settle speed: keep trotting (hysteresis)
  EXPECT_EQ(pol.update(stand, x, 0.5)->id, GaitId::kTrot);
  x[7] = 0.05;
  EXPECT_EQ(pol.update(stand, x, 0.6)->id, GaitId::kTrot);   // calm since 0.6 s ...
  EXPECT_EQ(pol.update(stand, x, 1.0)->id, GaitId::kTrot);
  x[4] = 0.1;                                             // ... a pitch excursion restarts the settle clock
  EXPECT_EQ(pol.update(stand, x, 1.05)->id, GaitId::kTrot);
  x[4] = 0.0;
  EXPECT_EQ(pol.update(stand, x, 1.1)->id, GaitId::kTrot);
  EXPECT_EQ(pol.update(stand, x, 1.5)->id, GaitId::kTrot);
  EXPECT_EQ(pol.update(stand, x, 1.61), stand);            // 0.51 s calm
  EXPECT_FALSE(pol.recovering());
  EXPECT_EQ(pol.num_triggers(), 1);
}

TEST(GaitSwitchPolicy, TiltTriggersAndOperatorGaitsPassThrough) {
  GaitSwitchPolicy pol(switch_config());
  StateVec x = StateVec::Zero();
  x[3] = -0.3;
  EXPECT_EQ(pol.update(find_gait("stand"), x, 0.0)->id, GaitId::kTrot);
  EXPECT_EQ(pol.update(find_gait("bound"), x, 0.01)->id, GaitId::kBound);
  EXPECT_FALSE(pol.recovering());
  x[3] = NAN;  // never trigger on garbage
  EXPECT_EQ(pol.update(find_gait("stand"), x, 0.02)->id, GaitId::kStand);
  RpcConfig bad = switch_config();
  bad.recovery_gait = "stand";
  EXPECT_THROW(GaitSwitchPolicy{bad}, std::invalid_argument);
  bad = switch_config();
  bad.settle_speed_mps = 0.5;
  EXPECT_THROW(GaitSwitchPolicy{bad}, std::invalid_argument);
}

// The recovery trot steps at the configured period (its offsets and duty factor from Table 6.1); 0 keeps the
// table's period.
TEST(GaitSwitchPolicy, RecoveryGaitRunsAtTheConfiguredPeriod) {
  RpcConfig c = switch_config();
  StateVec x = StateVec::Zero();
  x[6] = 1.0;
  const GaitDef* trot = find_gait("trot");
  EXPECT_EQ(GaitSwitchPolicy(c).update(find_gait("stand"), x, 0.0)->period_s, trot->period_s);
  c.recovery_period_s = 0.3;
  GaitSwitchPolicy pol(c);
  const GaitDef* g = pol.update(find_gait("stand"), x, 0.0);
  EXPECT_EQ(g->id, GaitId::kTrot);
  EXPECT_DOUBLE_EQ(g->period_s, 0.3);
  EXPECT_DOUBLE_EQ(g->switching_phase, trot->switching_phase);
  EXPECT_EQ(g->offset, trot->offset);
  EXPECT_DOUBLE_EQ(trot->period_s, 0.5);  // the table itself is untouched
  c.recovery_period_s = NAN;
  EXPECT_THROW(GaitSwitchPolicy{c}, std::invalid_argument);
}

TEST(WarmStart, ShiftsThePreviousSolutionAndFillsWithHeuristics) {
  const RpcBuilderContext ctx = make_builder_context(load_robot_model("config/robots/mini_cheetah.yaml"),
                                                     load_rpc_config("config/rpc/rpc.yaml"),
                                                     load_heuristic_params("config/heuristics/mini_cheetah.yaml"));
  RpcBuildInput in;
  in.gait = find_gait("trot");
  in.leg_phase = leg_phases(*in.gait, 0.1);
  in.x[2] = 0.29;
  for (const auto& hip : ctx.physics.hip_B) in.p_foot_W.push_back(Eigen::Vector3d(hip.x(), hip.y(), 0));
  const RpcProblem p1 = build_rpc_problem(ctx, in);
  // A previous "solution" with a recognisable state: x(t) = t along every coordinate, forces 1..4 by leg.
  PreviousSolve prev;
  prev.valid = true;
  prev.t_start = 10.0;
  prev.dt = p1.dt;
  prev.contact = p1.contact;
  heuristic_guess(p1, &prev.solution);
  double t = 0.0;
  for (int k = 0; k <= p1.num_segments(); ++k) {
    prev.solution.x[k] = StateVec::Constant(t);
    if (k < p1.num_segments()) {
      for (int i = 0; i < 4; ++i) prev.solution.f_W[k][i] = Eigen::Vector3d(0, 0, i + 1.0);
      t += p1.dt[k];
    }
  }
  // The next problem starts 0.07 s later (phases moved on by 0.14).
  in.leg_phase = leg_phases(*in.gait, 0.24);
  const RpcProblem p2 = build_rpc_problem(ctx, in);
  RpcSolution g;
  const int used = shifted_warm_start(prev, p2, 10.07, &g);
  EXPECT_GT(used, 0);
  EXPECT_EQ((g.x[0] - p2.x0).norm(), 0.0);
  double tk = 0.0;
  for (int k = 0; k < p2.num_segments(); ++k) {
    tk += p2.dt[k];
    if (tk + 0.07 < 0.5 - 1e-9) {
      EXPECT_NEAR(g.x[k + 1][3], tk + 0.07, 1e-12) << k;
      for (int i = 0; i < 4; ++i)
        if (p2.contact[k][i]) {
          EXPECT_NEAR(g.f_W[k][i].z(), i + 1.0, 1e-12) << k << " " << i;
        }
    } else if (tk + 0.07 > 0.5 + 1e-9) {
      EXPECT_EQ((g.x[k + 1] - p2.x_ref[k]).norm(), 0.0) << k;  // beyond the old horizon: the reference
    }
  }
  // No previous solve: the heuristic guess.
  RpcSolution h;
  EXPECT_EQ(shifted_warm_start(PreviousSolve{}, p2, 0.0, &h), 0);
  EXPECT_EQ((h.x[3] - p2.x_ref[2]).norm(), 0.0);
}
