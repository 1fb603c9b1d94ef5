// Gait scheduler: Table 6.1 schedules, continuous switching, period adaptation, prediction.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "gait/gait_scheduler.h"

using namespace cheetah;

namespace {
constexpr double kDt = 0.001;
double frac(double x) { return x - std::floor(x); }
double wrapped_diff(double a, double b) {  // a - b on the circle, in [-0.5, 0.5)
  return frac(a - b + 0.5) - 0.5;
}
}  // namespace

TEST(GaitScheduler, EveryTableGaitMatchesItsScheduleOverACycle) {
  ASSERT_EQ(standard_gaits().size(), 9u);
  for (const GaitDef& g : standard_gaits()) {
    GaitScheduler s(4);
    ASSERT_TRUE(s.set_gait(g.name())) << g.name();
    if (g.is_static()) {
      for (int k = 0; k < 2000; ++k) {
        s.update(kDt);
        for (int i = 0; i < 4; ++i) ASSERT_TRUE(s.in_stance(i)) << g.name();
      }
      continue;
    }
    EXPECT_DOUBLE_EQ(s.period_s(), g.period_s) << g.name();
    const int n = static_cast<int>(std::lround(g.period_s / kDt));
    std::vector<int> stance_count(4, 0), mismatches(4, 0);
    for (int k = 0; k < n; ++k) {
      const double t = k * kDt;
      for (int i = 0; i < 4; ++i) {
        const double phi = frac(t / g.period_s + g.offset[i]);
        const bool expected = phi <= g.switching_phase;
        const bool got = s.in_stance(i);
        // Exactly at a switching instant rounding may put one tick on either side.
        const double to_edge = std::min({std::fabs(phi - g.switching_phase), phi, 1.0 - phi});
        if (got != expected && to_edge > 1.5 * kDt / g.period_s) ++mismatches[i];
        stance_count[i] += got;
        EXPECT_NEAR(wrapped_diff(s.leg(i).phase, phi), 0.0, 1e-9) << g.name() << " leg " << i;
      }
      s.update(kDt);
    }
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(mismatches[i], 0) << g.name() << " leg " << i;
      EXPECT_NEAR(stance_count[i] / static_cast<double>(n), g.switching_phase, 2.0 / n) << g.name();
    }
  }
}

TEST(GaitScheduler, TableOrderAndNames) {
  const char* names[] = {"stand", "amble", "walking_trot", "trot", "running_trot",
                         "pace", "bound", "rotary_gallop", "pronk"};
  for (int k = 0; k < 9; ++k) EXPECT_STREQ(standard_gaits()[k].name(), names[k]);
  GaitScheduler s(4);
  EXPECT_FALSE(s.set_gait("gallop_of_doom"));
  EXPECT_STREQ(s.gait().name(), "stand");
}

TEST(GaitScheduler, SwitchKeepsPhaseContinuousAndConverges) {
  const char* pairs[][2] = {{"trot", "bound"}, {"trot", "pace"}, {"bound", "rotary_gallop"},
                            {"amble", "walking_trot"}, {"pace", "pronk"}, {"running_trot", "trot"}};
  for (auto& pr : pairs) {
    GaitScheduler s(4);
    ASSERT_TRUE(s.set_gait(pr[0]));
    for (int k = 0; k < 637; ++k) s.update(kDt);  // mid-cycle
    double prev[4];
    bool prev_stance[4];
    for (int i = 0; i < 4; ++i) prev[i] = s.leg(i).phase, prev_stance[i] = s.in_stance(i);
    ASSERT_TRUE(s.set_gait(pr[1]));
    const GaitDef& g = s.gait();
    for (int i = 0; i < 4; ++i) {
      EXPECT_DOUBLE_EQ(s.leg(i).phase, prev[i]) << "phase jumped at the switch";
      EXPECT_EQ(s.in_stance(i), prev_stance[i]) << "contact flipped at the switch";
    }
    const double T = s.period_s();
    for (int k = 0; k < 4000; ++k) {
      s.update(kDt);
      for (int i = 0; i < 4; ++i) {
        const double step = wrapped_diff(s.leg(i).phase, prev[i]);
        ASSERT_GE(step, 0.5 * kDt / T - 1e-12) << pr[0] << "->" << pr[1];
        ASSERT_LE(step, 1.5 * kDt / T + 1e-12) << pr[0] << "->" << pr[1];
        prev[i] = s.leg(i).phase;
      }
    }
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(wrapped_diff(s.leg(i).phase, s.overall_phase() + g.offset[i]), 0.0, 1e-6)
          << pr[1] << " leg " << i;
    for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(s.leg(i).switching_phase, g.switching_phase);
  }
}

TEST(GaitScheduler, PeriodAdaptationStaysInBounds) {
  GaitSchedulerParams p;
  p.period_min_s = 0.3;
  p.period_max_s = 0.6;
  GaitScheduler s(4, p);
  const double r[8] = {0.19, -0.11, 0.19, 0.11, -0.19, -0.11, -0.19, 0.11};
  double last = 1e9;
  for (double v = 0.0; v <= 5.0; v += 0.05) {
    const double vxy[2] = {v, 0.0};
    const double T = s.adapted_period(0.29, vxy, 0.0, r, 0.2);
    EXPECT_GE(T, p.period_min_s);
    EXPECT_LE(T, p.period_max_s);
    EXPECT_LE(T, last + 1e-12) << "faster must not lengthen the period";
    last = T;
    if (v > 0.0) {
      const double raw = 2.0 * 0.29 * std::tan(p.alpha_max_rad) / v + 0.2;
      EXPECT_NEAR(T, std::clamp(raw, p.period_min_s, p.period_max_s), 1e-12);
    }
  }
  // A turn on the spot gives the outer feet a speed too.
  const double zero[2] = {0.0, 0.0};
  EXPECT_LT(s.adapted_period(0.29, zero, 3.0, r, 0.2), p.period_max_s);
  const double nan_v[2] = {NAN, 0.0};
  EXPECT_DOUBLE_EQ(s.adapted_period(0.29, nan_v, 0.0, r, 0.2), p.period_max_s);
  ASSERT_TRUE(s.set_gait("trot"));
  s.set_period(10.0);
  EXPECT_DOUBLE_EQ(s.period_s(), p.period_max_s);
  s.set_period(0.01);
  EXPECT_DOUBLE_EQ(s.period_s(), p.period_min_s);
  EXPECT_THROW(s.set_period(NAN), std::invalid_argument);
  EXPECT_THROW(s.update(-1.0), std::invalid_argument);
}

TEST(GaitScheduler, PeriodChangeDoesNotJumpPhase) {
  GaitScheduler s(4);
  ASSERT_TRUE(s.set_gait("trot"));
  for (int k = 0; k < 200; ++k) s.update(kDt);
  const double before = s.leg(0).phase;
  s.set_period(0.35);
  EXPECT_DOUBLE_EQ(s.leg(0).phase, before);
  s.update(kDt);
  EXPECT_NEAR(s.leg(0).phase - before, kDt / 0.35, 1e-9);
}

TEST(GaitScheduler, PredictionMatchesTheFuture) {
  for (const char* name : {"trot", "rotary_gallop", "amble"}) {
    GaitScheduler s(4);
    ASSERT_TRUE(s.set_gait(name));
    for (int k = 0; k < 123; ++k) s.update(kDt);
    GaitScheduler future = s;
    const int n = 1500;
    int mismatches = 0;
    for (int k = 1; k <= n; ++k) {
      future.update(kDt);
      for (int i = 0; i < 4; ++i) {
        if (future.in_stance(i) == s.contact_at(k * kDt, i)) continue;
        // Rounding may put the tick exactly at a switching instant on either side.
        const double p = frac(s.phase_at(k * kDt, i));
        const double sw = s.gait().switching_phase;
        if (std::min({std::fabs(p - sw), p, 1.0 - p}) > 1.5 * kDt / s.period_s()) ++mismatches;
      }
    }
    EXPECT_EQ(mismatches, 0) << name;
  }
  // During a switch the prediction follows the bounded phase correction.
  GaitScheduler s(4);
  ASSERT_TRUE(s.set_gait("trot"));
  for (int k = 0; k < 300; ++k) s.update(kDt);
  ASSERT_TRUE(s.set_gait("bound"));
  GaitScheduler future = s;
  int mismatches = 0;
  for (int k = 1; k <= 800; ++k) {
    future.update(kDt);
    for (int i = 0; i < 4; ++i) mismatches += future.in_stance(i) != s.contact_at(k * kDt, i);
  }
  EXPECT_LE(mismatches, 40);  // 1.25 % of samples: the correction's exponential tail is predicted as linear
}

TEST(GaitScheduler, RemainingTimeMatchesTheNextTransition) {
  GaitScheduler s(4);
  ASSERT_TRUE(s.set_gait("walking_trot"));
  for (int k = 0; k < 77; ++k) s.update(kDt);
  for (int i = 0; i < 4; ++i) {
    const LegSchedule ls = s.leg(i);
    GaitScheduler f = s;
    int k = 0;
    while (f.in_stance(i) == ls.stance && k < 5000) f.update(kDt), ++k;
    EXPECT_NEAR(k * kDt, ls.time_remaining_s, 1.5 * kDt) << "leg " << i;
    EXPECT_NEAR(ls.stance_duration_s, 0.6 * 0.6, 1e-12);
    EXPECT_NEAR(ls.swing_duration_s, 0.4 * 0.6, 1e-12);
  }
}

TEST(GaitScheduler, EnteringStandFinishesStepsThenHolds) {
  GaitScheduler s(4);
  ASSERT_TRUE(s.set_gait("trot"));
  for (int k = 0; k < 380; ++k) s.update(kDt);
  bool was_stance[4];
  for (int i = 0; i < 4; ++i) was_stance[i] = s.in_stance(i);
  ASSERT_TRUE(s.set_gait("stand"));
  for (int k = 0; k < 600; ++k) {
    s.update(kDt);
    for (int i = 0; i < 4; ++i) {
      if (was_stance[i]) {
        ASSERT_TRUE(s.in_stance(i)) << "a stance leg lifted off after the stand command";
      }
      was_stance[i] = s.in_stance(i);
    }
  }
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(s.in_stance(i));
  EXPECT_TRUE(std::isinf(s.leg(0).time_remaining_s));
  // And back to trotting from the offsets.
  ASSERT_TRUE(s.set_gait("trot"));
  EXPECT_NEAR(s.leg(1).phase, 0.5, 1e-12);
  s.update(2 * kDt);
  EXPECT_FALSE(s.in_stance(1));
  EXPECT_TRUE(s.in_stance(0));
}
