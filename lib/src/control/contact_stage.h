// Stage 1 of a balancing tick: which legs carry force now.
// A leg is in stance when the gait schedule says so and it is not in late contact (thesis Fig. 2-9: a
// scheduled contact that has not happened yet; the controller does not rely on that leg).  A foot that loses
// the ground after it touched down in this stance (a slip) keeps its force: pressing on finds the ground
// again sooner than reaching down would.  A stance touches down after 10 ms of estimated contact (at the
// start of a stance the schedule's prior alone can lift the fused probability over its threshold for a few
// ticks).  No allocation.
#pragma once

#include <array>
#include <cstdint>

#include "estimation/state_estimator.h"
#include "rpc/rpc_plan.h"

namespace cheetah::control {

constexpr int kControlMaxLegs = rpc::kPlanMaxLegs;

struct ContactDecision {
  int num_legs = 0;
  int n_stance = 0;
  std::array<uint8_t, kControlMaxLegs> scheduled{};  // the gait schedule's stance
  std::array<uint8_t, kControlMaxLegs> stance{};     // carrying force: scheduled and not late
  std::array<uint8_t, kControlMaxLegs> late{};       // scheduled, not touched down, the FSM says late contact
  std::array<uint8_t, kControlMaxLegs> early{};      // scheduled swing, the FSM says early contact
};

class ContactStage {
 public:
  static constexpr double kTouchdownTime_s = 0.01;

  // scheduled[i]: the schedule's stance; est: this tick's estimate (contact flags and FSM events).
  void update(int num_legs, const bool* scheduled, const StateEstimate& est, double dt, ContactDecision* out);
  // The schedule's stance as of the last update (persists across modes, as the schedule does).
  bool was_scheduled(int i) const { return prev_scheduled_[i] != 0; }

 private:
  std::array<uint8_t, kControlMaxLegs> prev_scheduled_{};
  // Estimated contact so far in the current stance [s]; restarted on the first scheduled tick of a stance
  // (prev_scheduled_ starts false, so the first balancing tick restarts it too).
  std::array<double, kControlMaxLegs> contact_time_s_{};
};

}  // namespace cheetah::control
