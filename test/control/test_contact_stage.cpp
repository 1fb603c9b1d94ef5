// Stage 1 of a balancing tick (lib/src/control/contact_stage.h), on estimates made by hand: a stance counts
// as touched down after 10 ms of estimated contact, late contact before that takes the leg's force away,
// a slip after it does not, an early contact in a scheduled swing is reported, and every new stance starts
// the touchdown clock again.
#include <gtest/gtest.h>

#include "control/contact_stage.h"

namespace cheetah::control {
namespace {

constexpr double kDt = 0.001;

struct Legs {
  bool scheduled[4] = {true, true, true, true};
  StateEstimate est;
  void set(int i, bool contact, GaitEvent event) {
    est.contact[i].contact = contact;
    est.events[i].event = event;
  }
};

ContactDecision tick(ContactStage* stage, const Legs& legs) {
  ContactDecision c;
  stage->update(4, legs.scheduled, legs.est, kDt, &c);
  return c;
}

TEST(ContactStage, LateContactBeforeTouchdownTakesTheForceAway) {
  ContactStage stage;
  Legs legs;
  legs.set(0, false, GaitEvent::kLateContact);
  const ContactDecision c = tick(&stage, legs);
  EXPECT_TRUE(c.scheduled[0]);
  EXPECT_TRUE(c.late[0]);
  EXPECT_FALSE(c.stance[0]) << "a late leg carries no force";
  EXPECT_FALSE(c.early[0]);
  EXPECT_EQ(c.n_stance, 3);
  EXPECT_EQ(c.num_legs, 4);
}

// The touchdown needs 10 ms of estimated contact, counted only while contact is estimated.
TEST(ContactStage, TouchdownAfterTenMillisecondsOfContact) {
  for (int contact_ticks : {0, 5, 9, 11, 20}) {
    ContactStage stage;
    Legs legs;
    // A few ticks without contact first: they do not count.
    for (int k = 0; k < 4; ++k) {
      legs.set(0, false, GaitEvent::kNormal);
      tick(&stage, legs);
    }
    for (int k = 0; k < contact_ticks; ++k) {
      legs.set(0, true, GaitEvent::kNormal);
      const ContactDecision c = tick(&stage, legs);
      EXPECT_TRUE(c.stance[0]);
    }
    // The foot loses the ground and the FSM says late contact.
    legs.set(0, false, GaitEvent::kLateContact);
    const ContactDecision c = tick(&stage, legs);
    const bool touched_down = contact_ticks * kDt > ContactStage::kTouchdownTime_s;
    EXPECT_EQ(c.late[0] != 0, !touched_down) << contact_ticks << " ms of contact";
    EXPECT_EQ(c.stance[0] != 0, touched_down) << contact_ticks << " ms of contact";
  }
}

// Contact estimated while the FSM still says late (its own hysteresis): late until the 10 ms are reached.
TEST(ContactStage, LateEventCountsUntilTouchdownTime) {
  ContactStage stage;
  Legs legs;
  legs.set(1, true, GaitEvent::kLateContact);
  for (int k = 1; k <= 9; ++k) {
    const ContactDecision c = tick(&stage, legs);
    EXPECT_TRUE(c.late[1]) << "tick " << k;
    EXPECT_FALSE(c.stance[1]) << "tick " << k;
  }
  tick(&stage, legs);  // 10 ms: the boundary itself is left to rounding
  const ContactDecision c = tick(&stage, legs);
  EXPECT_FALSE(c.late[1]);
  EXPECT_TRUE(c.stance[1]);
}

TEST(ContactStage, SlipAfterTouchdownKeepsStance) {
  ContactStage stage;
  Legs legs;
  for (int k = 0; k < 30; ++k) {
    legs.set(2, true, GaitEvent::kNormal);
    tick(&stage, legs);
  }
  for (int k = 0; k < 50; ++k) {  // the foot slips: no contact, late contact, for the rest of the stance
    legs.set(2, false, GaitEvent::kLateContact);
    const ContactDecision c = tick(&stage, legs);
    EXPECT_TRUE(c.stance[2]) << "tick " << k;
    EXPECT_FALSE(c.late[2]) << "tick " << k;
    EXPECT_EQ(c.n_stance, 4);
  }
}

TEST(ContactStage, NewStanceRestartsTheTouchdownClock) {
  ContactStage stage;
  Legs legs;
  for (int k = 0; k < 30; ++k) {
    legs.set(3, true, GaitEvent::kNormal);
    tick(&stage, legs);
  }
  legs.scheduled[3] = false;  // a swing ...
  legs.set(3, false, GaitEvent::kNormal);
  ContactDecision c = tick(&stage, legs);
  EXPECT_FALSE(c.stance[3]);
  EXPECT_FALSE(c.scheduled[3]);
  EXPECT_FALSE(stage.was_scheduled(3));
  legs.scheduled[3] = true;  // ... and the next stance, whose foot has not found the ground
  legs.set(3, false, GaitEvent::kLateContact);
  c = tick(&stage, legs);
  EXPECT_TRUE(c.late[3]) << "the previous stance's touchdown does not carry over";
  EXPECT_FALSE(c.stance[3]);
  EXPECT_TRUE(stage.was_scheduled(3));
  // Contact during the swing does not count towards the next stance's touchdown either.
  ContactStage stage2;
  Legs legs2;
  legs2.scheduled[3] = false;
  for (int k = 0; k < 30; ++k) {
    legs2.set(3, true, GaitEvent::kEarlyContact);
    tick(&stage2, legs2);
  }
  legs2.scheduled[3] = true;
  legs2.set(3, false, GaitEvent::kLateContact);
  c = tick(&stage2, legs2);
  EXPECT_TRUE(c.late[3]);
}

TEST(ContactStage, EarlyContactInScheduledSwing) {
  ContactStage stage;
  Legs legs;
  legs.scheduled[1] = legs.scheduled[2] = false;  // a trot pair in swing
  legs.set(1, true, GaitEvent::kEarlyContact);
  legs.set(2, false, GaitEvent::kNormal);
  ContactDecision c = tick(&stage, legs);
  EXPECT_TRUE(c.early[1]);
  EXPECT_FALSE(c.stance[1]) << "an early contact is not a scheduled stance";
  EXPECT_FALSE(c.late[1]);
  EXPECT_FALSE(c.early[2]);
  EXPECT_FALSE(c.stance[2]);
  EXPECT_EQ(c.n_stance, 2);
  // The events only count in the phase they belong to: early contact in a stance, late contact in a swing.
  legs.set(0, true, GaitEvent::kEarlyContact);
  legs.set(2, false, GaitEvent::kLateContact);
  c = tick(&stage, legs);
  EXPECT_FALSE(c.early[0]);
  EXPECT_TRUE(c.stance[0]);
  EXPECT_FALSE(c.late[2]);
  EXPECT_FALSE(c.stance[2]);
}

TEST(ContactStage, CountsStanceLegs) {
  ContactStage stage;
  Legs legs;
  legs.scheduled[0] = false;                      // swing
  legs.set(1, false, GaitEvent::kLateContact);    // late: scheduled, not counted
  legs.set(2, true, GaitEvent::kNormal);          // stance
  legs.set(3, false, GaitEvent::kNormal);         // stance (contact not yet estimated, not late)
  ContactDecision c = tick(&stage, legs);
  EXPECT_EQ(c.n_stance, 2);
  EXPECT_EQ(c.stance[0] + c.stance[1] + c.stance[2] + c.stance[3], 2);
  legs.scheduled[0] = true;
  legs.set(1, false, GaitEvent::kNormal);
  c = tick(&stage, legs);
  EXPECT_EQ(c.n_stance, 4);
  // Only num_legs legs are looked at and counted.
  ContactDecision two;
  stage.update(2, legs.scheduled, legs.est, kDt, &two);
  EXPECT_EQ(two.num_legs, 2);
  EXPECT_EQ(two.n_stance, 2);
}

}  // namespace
}  // namespace cheetah::control
