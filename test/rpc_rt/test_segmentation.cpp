#include <gtest/gtest.h>

#include <cmath>

#include "gait/gait_table.h"
#include "rpc/segmentation.h"

using namespace cheetah;
using namespace cheetah::rpc;

namespace {

// Checks the invariants of Algorithm 1 against an independent sampling of the schedule: every segment has
// one contact mode throughout (sampled at interior points), modes change only at segment ends, long modes
// are split evenly near the nominal step, and flight segments have every foot in swing.
void check_against_schedule(const GaitDef& gait, double phi0, const Segmentation& s, double dt_nom) {
  const int F = gait.num_legs;
  double t = 0.0;
  for (int k = 0; k < s.num_segments(); ++k) {
    ASSERT_GT(s.dt[k], 1e-6) << gait.name() << " k=" << k;
    EXPECT_NEAR(s.t_start[k], t, 1e-12);
    for (double frac : {0.01, 0.5, 0.99}) {
      const double tau = t + frac * s.dt[k];
      for (int i = 0; i < F; ++i) {
        const double ph = std::fmod(phi0 + gait.offset[i] + tau / gait.period_s, 1.0);
        const bool stance = gait.is_static() || ph < gait.switching_phase;
        EXPECT_EQ(stance, s.contact[k][i] != 0) << gait.name() << " k=" << k << " leg " << i << " frac " << frac;
      }
    }
    int n_swing = 0;
    for (int i = 0; i < F; ++i) n_swing += !s.contact[k][i];
    EXPECT_EQ(s.flight[k] != 0, n_swing == F) << gait.name() << " k=" << k;
    if (!s.flight[k]) {
      EXPECT_LE(s.dt[k], 1.5 * dt_nom + 1e-12) << gait.name() << " k=" << k;
    }
    t += s.dt[k];
  }
}

}  // namespace

TEST(Segmentation, TrotHasTwoSwitchesOverTheNominalHorizon) {
  // Thesis Fig. 5-3b: N = 10, dt = 0.05 s, trot T_P = 0.5 s.  Starting 0.05 s into a stance, the diagonal pairs
  // switch at 0.2 s and 0.45 s: modes of 0.2, 0.25 and the rest, split into nominal steps.
  const GaitDef& trot = *find_gait("trot");
  const Segmentation s = segment_horizon(trot, leg_phases(trot, 0.1), 0.05, 10);
  ASSERT_EQ(s.num_segments(), 10);
  EXPECT_EQ(s.num_switches(), 2);
  EXPECT_TRUE(s.mode_switch[4]);
  EXPECT_TRUE(s.mode_switch[9]);
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(s.dt[k], 0.05, 1e-12) << k;
  EXPECT_NEAR(s.horizon(), 0.5, 1e-12);
  EXPECT_EQ(s.contact[0], (std::vector<uint8_t>{1, 0, 0, 1}));
  EXPECT_EQ(s.contact[4], (std::vector<uint8_t>{0, 1, 1, 0}));
  check_against_schedule(trot, 0.1, s, 0.05);
}

TEST(Segmentation, TrotModesSplitEvenlyWhenNotAMultiple) {
  const GaitDef& trot = *find_gait("trot");
  // phi0 = 0.03: first mode 0.235 s -> round(4.7) = 5 steps of 0.047 s.
  const Segmentation s = segment_horizon(trot, leg_phases(trot, 0.03), 0.05, 10);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(s.dt[k], 0.047, 1e-12) << k;
  EXPECT_TRUE(s.mode_switch[5]);
  EXPECT_NEAR(s.dt[5], 0.05, 1e-12);
  check_against_schedule(trot, 0.03, s, 0.05);
}

TEST(Segmentation, AmbleShortensTheHorizon) {
  // Thesis Fig. 5-3a: 8 switches per 0.75 s cycle, one every 93.75 ms: each mode becomes two 46.9 ms steps, so
  // the same N covers less time than N * dt_nominal, and a switch ends every second segment.
  const GaitDef& amble = *find_gait("amble");
  const Segmentation s = segment_horizon(amble, leg_phases(amble, 0.0), 0.05, 10);
  EXPECT_LT(s.horizon(), 0.5 - 1e-3);
  EXPECT_NEAR(s.horizon(), 10 * 0.09375 / 2, 1e-9);
  EXPECT_GE(s.num_switches(), 4);
  EXPECT_GT(s.num_switches(), segment_horizon(*find_gait("trot"), leg_phases(*find_gait("trot"), 0.0), 0.05, 10).num_switches());
  check_against_schedule(amble, 0.0, s, 0.05);
}

TEST(Segmentation, StandIsNominalFullStance) {
  const GaitDef& stand = *find_gait("stand");
  const Segmentation s = segment_horizon(stand, leg_phases(stand, 0.3), 0.04, 8);
  ASSERT_EQ(s.num_segments(), 8);
  EXPECT_NEAR(s.horizon(), 0.32, 1e-12);
  EXPECT_EQ(s.num_switches(), 0);
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(s.contact[k], (std::vector<uint8_t>{1, 1, 1, 1}));
    EXPECT_FALSE(s.flight[k]);
  }
}

TEST(Segmentation, EveryGaitOfTable61AtManyPhases) {
  for (const GaitDef& g : standard_gaits()) {
    bool any_flight = false;
    for (int j = 0; j < 40; ++j) {
      const double phi0 = j / 40.0 + 0.0013;
      const Segmentation s = segment_horizon(g, leg_phases(g, phi0), 0.05, 12);
      ASSERT_EQ(s.num_segments(), 12);
      check_against_schedule(g, phi0, s, 0.05);
      for (auto f : s.flight) any_flight = any_flight || f;
    }
    const std::string n = g.name();
    const bool has_flight = n == "pronk" || n == "running_trot" || n == "bound" || n == "rotary_gallop";
    EXPECT_EQ(any_flight, has_flight) << n;
  }
}

TEST(Segmentation, PronkFlightIsOneSegment) {
  const GaitDef& pronk = *find_gait("pronk");
  // All feet in stance for 0.12 s then 0.28 s of flight: stance split 2 x 0.06, flight one 0.28 s segment.
  const Segmentation s = segment_horizon(pronk, leg_phases(pronk, 0.0), 0.05, 4);
  EXPECT_NEAR(s.dt[0], 0.06, 1e-12);
  EXPECT_NEAR(s.dt[1], 0.06, 1e-12);
  EXPECT_TRUE(s.flight[2]);
  EXPECT_NEAR(s.dt[2], 0.28, 1e-12);
  EXPECT_FALSE(s.flight[3]);
}

TEST(Segmentation, PhasesExactlyAtSwitchesMakeNoSlivers) {
  const GaitDef& trot = *find_gait("trot");
  for (double phi0 : {0.0, 0.5, 1.0 - 1e-12, 0.5 - 1e-12, 0.5 + 1e-12}) {
    const Segmentation s = segment_horizon(trot, leg_phases(trot, phi0), 0.05, 10);
    for (double dt : s.dt) EXPECT_GT(dt, 0.04) << phi0;
  }
}

TEST(Segmentation, RefusesBadInput) {
  const GaitDef& trot = *find_gait("trot");
  EXPECT_THROW(segment_horizon(trot, {0.0, 0.5}, 0.05, 10), std::invalid_argument);
  EXPECT_THROW(segment_horizon(trot, leg_phases(trot, 0.0), 0.0, 10), std::invalid_argument);
  EXPECT_THROW(segment_horizon(trot, leg_phases(trot, 0.0), 0.05, 0), std::invalid_argument);
  EXPECT_THROW(segment_horizon(trot, {0.0, NAN, 0.5, 0.0}, 0.05, 10), std::invalid_argument);
}
