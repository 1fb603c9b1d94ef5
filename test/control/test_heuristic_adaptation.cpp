// The adaptation law (thesis 4.33-4.34) on synthetic error signals: the sign (an integral action), the step
// size, the switch between a0 and a1 at v_min, the per-cycle step bound, the parameter bounds, and that
// nothing changes before a full gait cycle; the stage's cycles from the overall phase, and its stepping error.
#include <gtest/gtest.h>

#include <cmath>

#include "control/heuristic_adaptation.h"

namespace cheetah::control {
namespace {

LinearLawParams law() {
  LinearLawParams p;
  p.k0 = 0.5;
  p.k1 = 0.4;
  p.v_min = 0.3;
  p.max_step_a0 = 0.01;
  p.max_step_a1 = 0.02;
  p.range_a0 = 0.05;
  p.range_a1 = 0.1;
  return p;
}

TEST(LinearHeuristicLaw, A0StepIsTheGainTimesTheCycleMeanErrorBelowVmin) {
  LinearHeuristicLaw l(law(), 0.02, 0.0);
  for (int k = 0; k < 100; ++k) l.add(0.004 + 0.002 * std::sin(2 * M_PI * k / 100.0), 0.1);  // mean 0.004
  EXPECT_EQ(l.end_cycle(), LinearHeuristicLaw::Update::kA0);
  EXPECT_NEAR(l.a0(), 0.5 * 0.004, 1e-12);
  EXPECT_EQ(l.a1(), 0.02);  // untouched
  EXPECT_NEAR(l.last_error(), 0.004, 1e-12);
  EXPECT_EQ(l.samples(), 0);  // the next cycle starts empty
}

TEST(LinearHeuristicLaw, SignFollowsTheErrorLikeAnIntegralTerm) {
  LinearHeuristicLaw l(law(), 0.0, 0.0);
  // desired - actual < 0 (the actual value is too high): the parameter goes down, cycle after cycle.
  double prev = 0.0;
  for (int c = 0; c < 3; ++c) {
    for (int k = 0; k < 10; ++k) l.add(-0.002, 0.0);
    l.end_cycle();
    EXPECT_LT(l.a0(), prev);
    prev = l.a0();
  }
  EXPECT_NEAR(l.a0(), -3 * 0.5 * 0.002, 1e-12);
}

TEST(LinearHeuristicLaw, A1StepIsNormalisedByTheCycleMeanVelocityAboveVmin) {
  LinearHeuristicLaw l(law(), 0.02, 0.01);
  for (int k = 0; k < 50; ++k) l.add(0.01, k % 2 ? 1.9 : 2.1);  // v_j mean 2.0
  EXPECT_EQ(l.end_cycle(), LinearHeuristicLaw::Update::kA1);
  EXPECT_NEAR(l.a1(), 0.02 + 0.4 * 0.01 / 2.0, 1e-12);
  EXPECT_EQ(l.a0(), 0.01);
  // Backwards: the same error raises the heuristic's output at v = -2 by the same k1 S, so a1 goes down.
  LinearHeuristicLaw b(law(), 0.02, 0.01);
  for (int k = 0; k < 50; ++k) b.add(0.01, -2.0);
  b.end_cycle();
  EXPECT_NEAR(b.a1(), 0.02 - 0.4 * 0.01 / 2.0, 1e-12);
  EXPECT_NEAR(b.a1() * -2.0 - 0.02 * -2.0, 0.4 * 0.01, 1e-12);
}

TEST(LinearHeuristicLaw, ThresholdSwitchIsOnTheMagnitudeOfTheMeanVelocity) {
  LinearHeuristicLaw below(law(), 0.0, 0.0), at(law(), 0.0, 0.0), neg(law(), 0.0, 0.0);
  below.add(0.001, 0.2999);
  at.add(0.001, 0.3);
  neg.add(0.001, -0.3);
  EXPECT_EQ(below.end_cycle(), LinearHeuristicLaw::Update::kA0);
  EXPECT_EQ(at.end_cycle(), LinearHeuristicLaw::Update::kA1);
  EXPECT_EQ(neg.end_cycle(), LinearHeuristicLaw::Update::kA1);
  // Opposite velocities within one cycle average out: a0 adapts.
  LinearHeuristicLaw mixed(law(), 0.0, 0.0);
  mixed.add(0.001, 1.0);
  mixed.add(0.001, -1.0);
  EXPECT_EQ(mixed.end_cycle(), LinearHeuristicLaw::Update::kA0);
}

TEST(LinearHeuristicLaw, StepPerCycleIsBounded) {
  LinearHeuristicLaw l(law(), 0.0, 0.0);
  l.add(1.0, 0.0);  // k0 S = 0.5, far over max_step_a0
  l.end_cycle();
  EXPECT_NEAR(l.a0(), 0.01, 1e-15);
  l.add(-1.0, 0.0);
  l.end_cycle();
  EXPECT_NEAR(l.a0(), 0.0, 1e-15);
  l.add(-1.0, 1.0);  // k1 S / v = -0.4, bounded by max_step_a1
  l.end_cycle();
  EXPECT_NEAR(l.a1(), -0.02, 1e-15);
}

TEST(LinearHeuristicLaw, ParametersStayWithinTheirRangeOfTheFileValues) {
  LinearHeuristicLaw l(law(), 0.125, 0.01);
  for (int c = 0; c < 100; ++c) {  // a persistent error: the law would wind up without the bounds
    l.add(1.0, 0.0);
    l.end_cycle();
    l.add(1.0, 2.0);
    l.end_cycle();
  }
  EXPECT_NEAR(l.a0(), 0.01 + 0.05, 1e-12);
  EXPECT_NEAR(l.a1(), 0.125 + 0.1, 1e-12);
  for (int c = 0; c < 100; ++c) {
    l.add(-1.0, 0.0);
    l.end_cycle();
  }
  EXPECT_NEAR(l.a0(), 0.01 - 0.05, 1e-12);
}

TEST(LinearHeuristicLaw, NoSamplesNoUpdateAndNonFiniteSamplesIgnored) {
  LinearHeuristicLaw l(law(), 0.02, 0.0);
  EXPECT_EQ(l.end_cycle(), LinearHeuristicLaw::Update::kNone);
  l.add(NAN, 0.0);
  l.add(0.01, INFINITY);
  EXPECT_EQ(l.samples(), 0);
  EXPECT_EQ(l.end_cycle(), LinearHeuristicLaw::Update::kNone);
  l.add(0.01, 0.0);
  l.drop_cycle();
  EXPECT_EQ(l.end_cycle(), LinearHeuristicLaw::Update::kNone);
  EXPECT_EQ(l.a0(), 0.0);
  EXPECT_EQ(l.a1(), 0.02);
}

TEST(AdaptationList, ParsesAndRefuses) {
  AdaptationConfig c;
  parse_adaptation_list("pitch,stepping", &c);
  EXPECT_TRUE(c.pitch && c.stepping);
  EXPECT_EQ(c.names(), "pitch,stepping");
  parse_adaptation_list("stepping", &c);
  EXPECT_TRUE(!c.pitch && c.stepping);
  parse_adaptation_list("none", &c);
  EXPECT_FALSE(c.any());
  for (const char* bad : {"pich", "pitch,pitch", "pitch,", ",pitch", ""}) {
    try {
      parse_adaptation_list(bad, &c);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(bad).empty() ? "empty" : ""), std::string::npos);
    }
  }
}

// The stage: a trot-like overall phase at 2 Hz sampled at 1 kHz, a constant estimated pitch bias.
struct StageRun {
  HeuristicAdaptation stage;
  double t = 0.0, phi0 = 0.0;
  std::array<uint8_t, 4> sched{};
  std::array<Eigen::Vector3d, 4> target{}, contact{};

  StageRun(const AdaptationConfig& c, const HeuristicParams& hp, double phase0 = 0.0) : stage(c, hp), phi0(phase0) {}
  // Runs for `seconds` (phase phi0 at t = 0; legs 0, 3 in stance for phase < 0.5, legs 1, 2 after).
  void run(double seconds, double pitch, double vx, bool cycling = true) {
    for (int k = 0; k < static_cast<int>(std::lround(seconds * 1000)); ++k) {
      const double phase = std::fmod(phi0 + 2.0 * t, 1.0);
      for (int i = 0; i < 4; ++i) {
        const bool first_pair = i == 0 || i == 3;
        sched[i] = (phase < 0.5) == first_pair ? 1 : 0;
      }
      AdaptationInput in;
      in.cycling = cycling;
      in.gait_id = 3;
      in.overall_phase = phase;
      in.pitch_est = pitch;
      in.v_cmd_H = Eigen::Vector2d(vx, 0.0);
      in.num_legs = 4;
      in.scheduled = sched.data();
      in.footstep_W = target.data();
      in.p_foot_W = contact.data();
      stage.update(in);
      t += 0.001;
    }
  }
};

HeuristicParams heuristics() {
  HeuristicParams hp;
  hp.orient_a1 = Eigen::Vector2d(-0.05, 0.02);
  hp.orient_a0 = Eigen::Vector2d(0.0, 0.0);
  return hp;
}

TEST(HeuristicAdaptation, NoUpdateBeforeAFullCycleThenOnePerCycle) {
  AdaptationConfig c;
  c.pitch = true;
  StageRun r(c, heuristics(), 0.5);
  // Starts mid-cycle: the partial cycle up to the first wrap (0.25 s) is dropped, the first full one ends at
  // 0.75 s.
  r.run(0.74, 0.01, 0.0);
  EXPECT_EQ(r.stage.values().cycles, 0u);
  EXPECT_EQ(r.stage.values().pitch_a0, 0.0);
  r.run(0.02, 0.01, 0.0);
  EXPECT_EQ(r.stage.values().cycles, 1u);
  // Error 0 - 0.01 rad: a0 steps down by k0 S = 0.005 (= max_step_a0: not clipped).
  EXPECT_NEAR(r.stage.values().pitch_a0, -0.005, 1e-9);
  EXPECT_EQ(r.stage.values().pitch_a1, 0.02);
  r.run(1.0, 0.01, 0.0);
  EXPECT_EQ(r.stage.values().cycles, 3u);
  EXPECT_NEAR(r.stage.values().pitch_a0, -0.015, 1e-9);
  // A stop drops the cycle in progress and waits for a fresh full one.
  r.run(0.3, 0.01, 0.0, /*cycling=*/false);
  r.run(0.4, 0.01, 0.0);
  EXPECT_EQ(r.stage.values().cycles, 3u);
}

TEST(HeuristicAdaptation, OffLawsKeepTheFileValues) {
  AdaptationConfig c;  // both off
  HeuristicParams hp = heuristics();
  hp.step_trans_a1 = Eigen::Vector3d(0.125, 0.125, 0.0);
  StageRun r(c, hp);
  r.run(3.0, 0.05, 1.0);
  EXPECT_GE(r.stage.values().cycles, 4u);  // cycles are counted ...
  EXPECT_FALSE(r.stage.values().pitch || r.stage.values().stepping);
  EXPECT_EQ(r.stage.values().pitch_a1, 0.02);  // ... but nothing is learned
  EXPECT_EQ(r.stage.values().pitch_a0, 0.0);
  EXPECT_EQ(r.stage.values().step_a1, Eigen::Vector2d(0.125, 0.125));
}

TEST(HeuristicAdaptation, SteppingLearnsTheLandingOffsetAgainstTheNominalFootstep) {
  AdaptationConfig c;
  c.stepping = true;
  c.stepping_law.k0 = 0.5;
  c.stepping_law.max_step_a0 = 0.01;
  HeuristicParams hp = heuristics();
  StageRun r(c, hp);
  // Every foot lands 2 cm short of (behind) its target in x and 1 cm to the left, at a zero command.
  for (int i = 0; i < 4; ++i) {
    r.target[i] = Eigen::Vector3d(0.2 * i, 0.1, 0.0);
    r.contact[i] = r.target[i] + Eigen::Vector3d(-0.02, 0.01, 0.0);
  }
  r.run(0.6, 0.0, 0.0);  // the first wrap (0.5 s) arms the stage
  r.run(0.5, 0.0, 0.0);
  ASSERT_EQ(r.stage.values().cycles, 1u);
  // desired (nominal = target) - actual = (+0.02, -0.01): a0 forward by k0 S = 0.01, right by 0.005.
  EXPECT_NEAR(r.stage.values().step_a0.x(), 0.01, 1e-12);
  EXPECT_NEAR(r.stage.values().step_a0.y(), -0.005, 1e-12);
  int touchdowns = 0;
  for (int i = 0; i < 4; ++i) touchdowns += r.stage.touchdown(i).touchdown;
  EXPECT_LE(touchdowns, 2);
  // The foot keeps landing 2 cm behind the commanded target, which now includes the learned shift: measured
  // against the nominal (target - shift) the error shrinks, and the law settles where the feet land on it.
  for (int c2 = 0; c2 < 12; ++c2) {
    const Eigen::Vector2d a0 = r.stage.values().step_a0;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d nominal(0.2 * i, 0.1, 0.0);
      r.target[i] = nominal + Eigen::Vector3d(a0.x(), a0.y(), 0.0);
      r.contact[i] = r.target[i] + Eigen::Vector3d(-0.02, 0.01, 0.0);
    }
    r.run(0.5, 0.0, 0.0);
  }
  EXPECT_NEAR(r.stage.values().step_a0.x(), 0.02, 1e-3);
  EXPECT_NEAR(r.stage.values().step_a0.y(), -0.01, 1e-3);
}

}  // namespace
}  // namespace cheetah::control
