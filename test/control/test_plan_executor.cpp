// Stage 2 of a balancing tick (lib/src/control/plan_executor.h) with a scheduler that records the requests
// and hands out a plan made here, and the builder context of the shipped configuration: what a request
// carries, the heuristic fallback without a plan, the plan's targets where its contact mode agrees, no force
// for a late leg, the tracker on and off, and reset() forgetting the filter.
#include <gtest/gtest.h>

#include <cmath>

#include "control/plan_executor.h"
#include "heuristics/heuristics.h"
#include "stage_fixtures.h"

namespace cheetah::control {
namespace {

using testing::RecordingScheduler;
using testing::SchedulerLog;
using testing::ShippedConfig;

constexpr int kLegs = 4;

struct ExecBench {
  ShippedConfig cfg;
  SchedulerLog log;
  GaitDef gait = standard_gait(GaitId::kTrot);
  GaitScheduler schedule{kLegs};
  ContactDecision contacts;
  std::array<Eigen::Vector3d, kLegs> p_contact{};
  rpc::StateVec x = rpc::StateVec::Zero();
  rpc::RpcCommand cmd;
  double t = 2.0;
  std::unique_ptr<PlanExecutor> exec;

  explicit ExecBench(const PlanTrackingGains& gains) {
    exec = std::make_unique<PlanExecutor>(std::make_unique<RecordingScheduler>(cfg.context(), &log), cfg.rcfg,
                                          gains);
    schedule.set_gait(gait);
    schedule.update(0.06);  // FR, BL in stance (phase 0.12), FL, BR in swing (0.62)
    contacts.num_legs = kLegs;
    for (int i = 0; i < kLegs; ++i) {
      contacts.scheduled[i] = contacts.stance[i] = schedule.in_stance(i) ? 1 : 0;
      contacts.n_stance += contacts.stance[i];
    }
    x << 0.1, -0.05, 0.28, 0.01, -0.02, 0.3, 0.2, 0.05, 0.0, 0.0, 0.0, 0.1;
    const double sx[4] = {1, 1, -1, -1}, sy[4] = {-1, 1, -1, 1};
    for (int i = 0; i < kLegs; ++i) p_contact[i] = Eigen::Vector3d(0.1 + 0.19 * sx[i], -0.05 + 0.11 * sy[i], 0.0);
    cmd.v_des_B = Eigen::Vector3d(0.3, 0.0, 0.0);
    cmd.height_des = 0.29;
  }
  void make_late(int i) {
    ASSERT_TRUE(contacts.stance[i]);
    contacts.stance[i] = 0;
    contacts.late[i] = 1;
    --contacts.n_stance;
  }
  PlanStageInput input() const {
    PlanStageInput in;
    in.t = t;
    in.x = x;
    in.gait = &gait;
    in.schedule = &schedule;
    in.command = cmd;
    in.contacts = &contacts;
    in.p_contact_W = p_contact.data();
    return in;
  }
  PlanStageOutput step() {
    PlanStageOutput out;
    exec->step(input(), &out);
    return out;
  }
  // The heuristic stance force, computed here from the builder's functions.
  Eigen::Vector3d heuristic_force() const {
    const rpc::RpcBuilderContext ctx = cfg.context();
    const rpc::StateVec x_ref = rpc::reference_state(ctx, x, cmd, &gait, schedule.overall_phase(), 0.0);
    return rpc::heuristic_force_W(ctx, x_ref, heuristics::gait_impulse_factor(gait), contacts.n_stance);
  }
};

Eigen::Vector3d plan_force(int leg) { return Eigen::Vector3d(1.0 + leg, -2.0, 40.0 + leg); }
Eigen::Vector3d plan_footstep(int leg) { return Eigen::Vector3d(0.3 + 0.01 * leg, 0.02 * leg, 0.0); }

// A two-segment plan that started 10 ms ago: segment 0 has the contact mode of `stance`, segment 1 the
// opposite; its body is 2 cm higher than the bench's estimate (the tracker has something to correct).
rpc::RpcPlan make_plan(const ExecBench& b, const uint8_t* stance, uint64_t id) {
  rpc::RpcPlan p;
  p.id = id;
  p.status = rpc::SolveStatus::kSuccess;
  p.t_request = b.t - 0.02;
  p.t_start = b.t - 0.01;
  p.num_segments = 2;
  p.num_legs = kLegs;
  p.dt[0] = p.dt[1] = 0.05;
  for (int k = 0; k <= 2; ++k) {
    p.x[k] = b.x;
    p.x[k][2] = 0.30;
    p.x[k][0] += 0.015 * k;
  }
  for (int i = 0; i < kLegs; ++i) {
    p.contact[0][i] = stance[i];
    p.contact[1][i] = stance[i] ? 0 : 1;
    p.f_W[0][i] = stance[i] ? plan_force(i) : Eigen::Vector3d::Zero();
    p.f_W[1][i] = stance[i] ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0, 0, 45.0);
    p.r_W[0][i] = b.p_contact[i] - p.x[0].segment<3>(0);
    p.r_W[1][i] = stance[i] ? Eigen::Vector3d::Zero() : Eigen::Vector3d(plan_footstep(i) - p.x[1].segment<3>(0));
  }
  return p;
}

void expect_vec_eq(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol, const std::string& what) {
  EXPECT_LT((a - b).norm(), tol) << what << ": " << a.transpose() << " vs " << b.transpose();
}

TEST(PlanExecutor, NeedsAScheduler) {
  ShippedConfig cfg;
  EXPECT_THROW(PlanExecutor(nullptr, cfg.rcfg, PlanTrackingGains{}), std::invalid_argument);
}

TEST(PlanExecutor, RequestCarriesTheTick) {
  ExecBench b(PlanTrackingGains{});
  b.step();
  ASSERT_EQ(b.log.requests.size(), 1u);
  {
    const rpc::RpcRequest& r = b.log.requests[0];
    EXPECT_EQ(r.t, b.t);
    EXPECT_EQ(r.x_hat, b.x);
    EXPECT_EQ(r.gait.id, GaitId::kTrot);
    EXPECT_EQ(r.gait.period_s, b.gait.period_s);
    EXPECT_EQ(r.gait.switching_phase, b.gait.switching_phase);
    EXPECT_EQ(r.gait.num_legs, kLegs);
    EXPECT_EQ(r.num_legs, kLegs);
    EXPECT_EQ(r.ground_z, b.exec->context().physics.ground_z);
    EXPECT_EQ(r.command.v_des_B, b.cmd.v_des_B);
    EXPECT_EQ(r.command.height_des, b.cmd.height_des);
    for (int i = 0; i < kLegs; ++i) {
      EXPECT_EQ(r.gait.offset[i], b.gait.offset[i]);
      EXPECT_EQ(r.leg_phase[i], b.schedule.leg(i).phase) << "leg " << i;
      EXPECT_EQ(r.p_foot_W[i], b.p_contact[i]) << "leg " << i;
      EXPECT_EQ(r.foot_in_contact[i], b.contacts.stance[i]) << "leg " << i;
      EXPECT_EQ(r.foot_late[i], 0) << "leg " << i;
      EXPECT_EQ(r.f_applied_W[i], Eigen::Vector3d::Zero()) << "nothing applied before the first tick";
    }
  }
  // The gait went by value: the request does not see the caller's gait change.
  b.gait.period_s = 0.9;
  EXPECT_EQ(b.log.requests[0].gait.period_s, 0.5);
  b.gait.period_s = 0.5;

  // Next tick: FR (stance last tick, with a force) is late now; the request has the forces of last tick
  // for the stance legs only.
  const std::array<LegTarget, kControlMaxLegs> applied = b.exec->targets();
  ASSERT_GT(applied[0].f_W.z(), 1.0);
  ASSERT_GT(applied[3].f_W.z(), 1.0);
  b.make_late(0);
  b.t += 0.001;
  b.schedule.update(0.001);
  b.step();
  ASSERT_EQ(b.log.requests.size(), 2u);
  const rpc::RpcRequest& r = b.log.requests[1];
  EXPECT_EQ(r.t, b.t);
  EXPECT_EQ(r.foot_in_contact[0], 0);
  EXPECT_EQ(r.foot_late[0], 1);
  EXPECT_EQ(r.f_applied_W[0], Eigen::Vector3d::Zero()) << "a late leg applies no force";
  EXPECT_EQ(r.f_applied_W[3], applied[3].f_W) << "BL: the force the executor applied last tick";
  for (int i : {1, 2}) EXPECT_EQ(r.f_applied_W[i], Eigen::Vector3d::Zero()) << "swing leg " << i;
  for (int i = 0; i < kLegs; ++i) EXPECT_EQ(r.leg_phase[i], b.schedule.leg(i).phase);
}

TEST(PlanExecutor, NoRequestUnlessTheSchedulerWantsOne) {
  ExecBench b(PlanTrackingGains{});
  b.log.wants = false;
  for (int k = 0; k < 5; ++k) {
    b.step();
    b.t += 0.001;
  }
  EXPECT_TRUE(b.log.requests.empty());
  EXPECT_EQ(b.log.polls, 5) << "it polls every tick all the same";
  b.log.wants = true;
  b.step();
  EXPECT_EQ(b.log.requests.size(), 1u);
}

TEST(PlanExecutor, WithoutPlanStanceLegsGetTheHeuristicForce) {
  ExecBench b(PlanTrackingGains{});
  const PlanStageOutput out = b.step();
  EXPECT_EQ(out.plan, nullptr);
  EXPECT_FALSE(out.new_plan);
  EXPECT_FALSE(out.tracking);
  const Eigen::Vector3d f_h = b.heuristic_force();
  ASSERT_GT(f_h.z(), 0.5 * b.cfg.model.mass * 9.81 / 2) << "about half the weight on each trot foot";
  for (int i = 0; i < kLegs; ++i) {
    const LegTarget& tg = b.exec->target(i);
    EXPECT_EQ(tg.source, PlanSource::kHeuristic) << "leg " << i;
    EXPECT_TRUE(tg.footstep_W.allFinite());
    if (b.contacts.stance[i])
      expect_vec_eq(tg.f_W, f_h, 1e-9, "stance leg " + std::to_string(i));
    else
      EXPECT_EQ(tg.f_W, Eigen::Vector3d::Zero()) << "swing leg " << i;
  }
  // With one stance leg late the other one carries the whole share.
  ExecBench late(PlanTrackingGains{});
  late.make_late(0);
  late.step();
  EXPECT_EQ(late.exec->target(0).f_W, Eigen::Vector3d::Zero());
  expect_vec_eq(late.exec->target(3).f_W, late.heuristic_force(), 1e-9, "BL alone");
  EXPECT_GT(late.exec->target(3).f_W.z(), 1.5 * f_h.z());
}

TEST(PlanExecutor, AgreeingPlanGivesTheTargets) {
  ExecBench b(PlanTrackingGains{});
  const rpc::RpcPlan plan = make_plan(b, b.contacts.stance.data(), 7);
  b.log.plan = &plan;
  b.log.plan_is_new = true;
  const PlanStageOutput out = b.step();
  EXPECT_EQ(out.plan, &plan);
  EXPECT_TRUE(out.new_plan);
  for (int i = 0; i < kLegs; ++i) {
    const LegTarget& tg = b.exec->target(i);
    EXPECT_EQ(tg.source, PlanSource::kRpc) << "leg " << i;
    if (b.contacts.stance[i]) {
      expect_vec_eq(tg.f_W, plan_force(i), 1e-12, "stance leg " + std::to_string(i));
      expect_vec_eq(tg.footstep_W, b.p_contact[i], 1e-12, "stance leg's footstep: where it stands");
    } else {
      EXPECT_EQ(tg.f_W, Eigen::Vector3d::Zero()) << "swing leg " << i;
      expect_vec_eq(tg.footstep_W, plan_footstep(i), 1e-12, "swing leg's footstep: the plan's next stance");
    }
  }
  // A plan whose contact mode disagrees for a leg: that leg goes to the heuristics, the others keep the plan.
  ExecBench d(PlanTrackingGains{});
  std::array<uint8_t, kControlMaxLegs> mode = d.contacts.stance;
  mode[1] = 1;  // the plan has FL in stance, the schedule in swing
  const rpc::RpcPlan bad = make_plan(d, mode.data(), 8);
  d.log.plan = &bad;
  d.step();
  EXPECT_EQ(d.exec->target(1).source, PlanSource::kHeuristic);
  EXPECT_EQ(d.exec->target(1).f_W, Eigen::Vector3d::Zero());
  EXPECT_EQ(d.exec->target(0).source, PlanSource::kRpc);
  expect_vec_eq(d.exec->target(0).f_W, plan_force(0), 1e-12, "FR");
}

TEST(PlanExecutor, LateLegGetsNoForce) {
  ExecBench b(PlanTrackingGains{});
  const rpc::RpcPlan plan = make_plan(b, b.contacts.stance.data(), 3);  // plans FR in stance
  b.make_late(0);
  b.log.plan = &plan;
  b.step();
  EXPECT_EQ(b.exec->target(0).f_W, Eigen::Vector3d::Zero()) << "late, although the plan has a force for it";
  expect_vec_eq(b.exec->target(3).f_W, plan_force(3), 1e-12, "BL still on the plan");
  // With the tracker on too: the correction goes to the stance legs only.
  ExecBench t(shipped_tracking_gains());
  t.make_late(0);
  t.log.plan = &plan;
  const PlanStageOutput out = t.step();
  EXPECT_TRUE(out.tracking);
  EXPECT_EQ(t.exec->target(0).f_W, Eigen::Vector3d::Zero());
}

TEST(PlanExecutor, TrackingOnCorrectsOffLeaves) {
  const PlanTrackingGains on = shipped_tracking_gains();
  ASSERT_TRUE(on.enabled());
  ExecBench b_off(PlanTrackingGains{}), b_on(on);
  const rpc::RpcPlan plan = make_plan(b_off, b_off.contacts.stance.data(), 4);
  b_off.log.plan = b_on.log.plan = &plan;
  const PlanStageOutput out_off = b_off.step(), out_on = b_on.step();
  EXPECT_FALSE(out_off.tracking);
  EXPECT_TRUE(out_on.tracking);
  double fz_off = 0.0, fz_on = 0.0;
  for (int i = 0; i < kLegs; ++i) {
    const Eigen::Vector3d& f_off = b_off.exec->target(i).f_W;
    const Eigen::Vector3d& f_on = b_on.exec->target(i).f_W;
    if (b_off.contacts.stance[i]) {
      expect_vec_eq(f_off, plan_force(i), 1e-12, "off: the plan's force");
      EXPECT_GT((f_on - f_off).norm(), 1.0) << "on: corrected, leg " << i;
    } else {
      EXPECT_EQ(f_on, Eigen::Vector3d::Zero()) << "swing leg " << i;
    }
    fz_off += f_off.z();
    fz_on += f_on.z();
  }
  // The body is 2 cm below the plan: the correction pushes up.
  EXPECT_GT(fz_on, fz_off + 0.5 * b_on.cfg.model.mass * 50.0 * 0.02);
  // On the plan's own trajectory there is nothing to correct.
  ExecBench b_exact(on);
  rpc::StateVec x_plan;
  ASSERT_TRUE(plan.state_at(b_exact.t - plan.t_start, &x_plan));
  b_exact.x = x_plan;
  b_exact.log.plan = &plan;
  b_exact.step();
  for (int i : {0, 3}) expect_vec_eq(b_exact.exec->target(i).f_W, plan_force(i), 1e-6, "on plan");
}

TEST(PlanExecutor, ResetClearsTheFilter) {
  // Smoothing: a plan after a tick on the heuristics moves the force only part of the way ...
  ExecBench b(PlanTrackingGains{});
  b.step();
  const Eigen::Vector3d f_h = b.exec->target(0).f_W;
  const rpc::RpcPlan plan = make_plan(b, b.contacts.stance.data(), 9);
  b.log.plan = &plan;
  b.t += 0.001;
  b.step();
  const double a = 1.0 - std::exp(-0.001 / b.cfg.rcfg.force_smoothing_tau_s);
  expect_vec_eq(b.exec->target(0).f_W, f_h + a * (plan_force(0) - f_h), 1e-9, "smoothed");
  // ... after reset() the filter starts again at the plan's force.
  ExecBench r(PlanTrackingGains{});
  r.step();
  r.log.plan = &plan;
  r.t += 0.001;
  r.exec->reset();
  r.step();
  expect_vec_eq(r.exec->target(0).f_W, plan_force(0), 1e-12, "after reset");

  // A leg that fell back stays on the heuristics until a newer plan agrees; reset() forgets that too.
  ExecBench l(PlanTrackingGains{});
  std::array<uint8_t, kControlMaxLegs> mode = l.contacts.stance;
  mode[1] = 1;
  rpc::RpcPlan disagreeing = make_plan(l, mode.data(), 11);
  l.log.plan = &disagreeing;
  l.step();
  ASSERT_EQ(l.exec->target(1).source, PlanSource::kHeuristic);
  l.contacts.stance[1] = l.contacts.scheduled[1] = 1;  // the schedule now agrees with the same plan
  ++l.contacts.n_stance;
  l.t += 0.001;
  l.step();
  EXPECT_EQ(l.exec->target(1).source, PlanSource::kHeuristic) << "latched until a newer plan";
  l.exec->reset();
  l.t += 0.001;
  l.step();
  EXPECT_EQ(l.exec->target(1).source, PlanSource::kRpc);
}

}  // namespace
}  // namespace cheetah::control
