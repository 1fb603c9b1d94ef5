// Collisions of the robot's bodies other than the feet: the thigh and shank capsules and the trunk against the
// ground (what the fall criterion reads), and the legs against each other (self-collisions).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim_test_util.h"

using namespace cheetah;
using namespace cheetah::sim;
using cheetah::sim::testing::cheetah3;
using cheetah::sim::testing::hold_stance;
using cheetah::sim::testing::mini_cheetah;

namespace {
const double kZero[12] = {0};

// The front legs swung inward under the trunk by constant abad torques (FR positive, FL negative: towards
// each other), fixed base, no gravity: returns the largest amount by which the FR foot passed to the left of
// the FL foot [m] (negative: it never reached it) and the steps with robot-robot contacts.
std::pair<double, int> swing_front_legs_together(bool self_collisions) {
  SimOptions o;
  o.fixed_base = true;
  o.gravity = false;
  o.self_collisions = self_collisions;
  Simulator sim(mini_cheetah(), Scenario{}, 1, o);
  double tau[12] = {0};
  tau[0] = 4.0;   // FR abad
  tau[3] = -4.0;  // FL abad
  double crossed = -1.0;
  int contact_steps = 0;
  for (int k = 0; k < 1500; ++k) {
    EXPECT_EQ(sim.step(tau), StepStatus::kOk) << sim.last_error();
    const Truth& t = sim.truth();
    crossed = std::max(crossed, t.p_foot_W[0].y() - t.p_foot_W[1].y());
    if (t.self_contacts > 0) ++contact_steps;
  }
  return {crossed, contact_steps};
}
}  // namespace

TEST(SimCollisions, StandingRobotsTouchTheGroundOnlyWithTheirFeet) {
  for (const RobotModel* m : {&mini_cheetah(), &cheetah3()}) {
    Simulator sim(*m, Scenario{}, 1);
    hold_stance(sim, 2000);
    ASSERT_TRUE(sim.ok()) << sim.last_error();
    const Truth& t = sim.truth();
    for (int l = 0; l < 4; ++l) EXPECT_TRUE(t.contact[l]) << m->name << " leg " << l;
    EXPECT_FALSE(t.body_ground_contact()) << m->name << ": " << ground_contact_name(t, *m);
    EXPECT_EQ(ground_contact_name(t, *m), "");
    EXPECT_EQ(t.self_contacts, 0) << m->name;
  }
}

TEST(SimCollisions, ALimpRobotComesToRestOnItsLinksAndTrunk) {
  Simulator sim(mini_cheetah(), Scenario{}, 1);
  bool touched = false;
  for (int k = 0; k < 3000; ++k) {
    ASSERT_EQ(sim.step(kZero), StepStatus::kOk) << sim.last_error();
    touched = touched || sim.truth().body_ground_contact();
  }
  const Truth& t = sim.truth();
  EXPECT_TRUE(touched);
  EXPECT_TRUE(t.body_ground_contact());
  EXPECT_NE(ground_contact_name(t, mini_cheetah()), "");
  // The links hold it up: the knees fold onto the ground instead of passing through it (the trunk's centre stays
  // at least half the trunk's height above the ground, and no shank is below the ground).
  EXPECT_GT(t.p_W.z(), 0.5 * mini_cheetah().trunk_size.z() - 0.005);
  for (int l = 0; l < 4; ++l) EXPECT_GT(t.p_foot_W[l].z(), 0.0) << "foot " << l;
}

TEST(SimCollisions, TrunkOnTheGroundIsNamed) {
  SimOptions o;
  o.with_legs = false;
  Scenario sc;
  sc.initial.drop_height_m = 0.05;
  Simulator sim(mini_cheetah(), sc, 1, o);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(sim.step(kZero), StepStatus::kOk);
  EXPECT_TRUE(sim.truth().trunk_ground_contact);
  EXPECT_EQ(ground_contact_name(sim.truth(), mini_cheetah()), "trunk");
}

TEST(SimCollisions, LegsDoNotPassThroughEachOther) {
  const auto [crossed_on, contacts_on] = swing_front_legs_together(true);
  const auto [crossed_off, contacts_off] = swing_front_legs_together(false);
  std::printf("crossed on %.3f (%d contact steps), off %.3f\n", crossed_on, contacts_on, crossed_off);
  // Without self-collisions the feet swing past each other (the check below can fail) ...
  EXPECT_GT(crossed_off, 0.05);
  EXPECT_EQ(contacts_off, 0);
  // ... with them, the legs meet and stop: the FR foot stays to the right of the FL foot.
  EXPECT_GT(contacts_on, 0);
  EXPECT_LT(crossed_on, 0.0);
}
