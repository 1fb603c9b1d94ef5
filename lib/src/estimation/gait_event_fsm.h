// Event-based gait modification (thesis Fig. 2-9): per leg, compares the scheduled contact with the estimated
// one and reports normal operation, an early contact (touchdown during scheduled swing) or a late contact (no
// touchdown although stance is scheduled).
//
//   NORMAL --(scheduled swing, swing subphase >= early_min_swing_subphase, contact)--> EARLY_CONTACT
//   NORMAL --(scheduled stance, no contact for late_grace_s)-----------------------> LATE_CONTACT
//   EARLY_CONTACT --(scheduled stance begins, or contact lost)--> NORMAL
//   LATE_CONTACT  --(contact, or scheduled swing begins)--------> NORMAL
//
// What the leg does (LegAction): NORMAL follows the schedule; EARLY_CONTACT stops swinging and stands (it can
// now produce ground force); LATE_CONTACT keeps reaching down for the ground and carries no force.
#pragma once

namespace cheetah {

enum class GaitEvent { kNormal = 0, kEarlyContact = 1, kLateContact = 2 };
enum class LegAction { kSwing = 0, kStance = 1, kSeekGround = 2 };

struct GaitEventParams {
  double early_min_swing_subphase = 0.25;  // ignore contact right after lift-off
  double late_grace_s = 0.015;             // estimated contact may trail the schedule by this much [s]
};

struct GaitEventState {
  GaitEvent event = GaitEvent::kNormal;
  LegAction action = LegAction::kStance;
  bool use_for_force = true;     // whether the leg may carry ground reaction force now
  double time_in_event_s = 0.0;  // since the last transition
};

class GaitEventFsm {
 public:
  explicit GaitEventFsm(const GaitEventParams& params = {}) : params_(params) {}
  // One tick of dt [s] for one leg.
  void update(double dt, bool scheduled_stance, double subphase, bool contact_estimated);
  const GaitEventState& state() const { return s_; }
  void reset() { s_ = GaitEventState{}; stance_no_contact_s_ = 0.0; was_stance_ = true; }

 private:
  void enter(GaitEvent e);
  GaitEventParams params_;
  GaitEventState s_;
  double stance_no_contact_s_ = 0.0;
  bool was_stance_ = true;
};

const char* gait_event_name(GaitEvent e);

}  // namespace cheetah
