#include "estimation/gait_event_fsm.h"

namespace cheetah {

const char* gait_event_name(GaitEvent e) {
  switch (e) {
    case GaitEvent::kNormal: return "normal";
    case GaitEvent::kEarlyContact: return "early_contact";
    case GaitEvent::kLateContact: return "late_contact";
  }
  return "unknown";
}

void GaitEventFsm::enter(GaitEvent e) {
  s_.event = e;
  s_.time_in_event_s = 0.0;
}

void GaitEventFsm::update(double dt, bool sched_stance, double subphase, bool contact) {
  if (!(dt >= 0.0)) dt = 0.0;
  s_.time_in_event_s += dt;
  const bool stance_began = sched_stance && !was_stance_;
  const bool swing_began = !sched_stance && was_stance_;
  was_stance_ = sched_stance;
  if (sched_stance && !contact)
    stance_no_contact_s_ += dt;
  else
    stance_no_contact_s_ = 0.0;

  switch (s_.event) {
    case GaitEvent::kNormal:
      if (!sched_stance && contact && subphase >= params_.early_min_swing_subphase)
        enter(GaitEvent::kEarlyContact);
      else if (sched_stance && stance_no_contact_s_ > params_.late_grace_s)
        enter(GaitEvent::kLateContact);
      break;
    case GaitEvent::kEarlyContact:
      if (stance_began || !contact) enter(GaitEvent::kNormal);
      break;
    case GaitEvent::kLateContact:
      if (contact || swing_began) enter(GaitEvent::kNormal);
      break;
  }
  switch (s_.event) {
    case GaitEvent::kNormal:
      s_.action = sched_stance ? LegAction::kStance : LegAction::kSwing;
      s_.use_for_force = sched_stance;
      break;
    case GaitEvent::kEarlyContact:
      s_.action = LegAction::kStance;
      s_.use_for_force = true;
      break;
    case GaitEvent::kLateContact:
      s_.action = LegAction::kSeekGround;
      s_.use_for_force = false;
      break;
  }
}

}  // namespace cheetah
