#include "control/contact_stage.h"

namespace cheetah::control {

void ContactStage::update(int num_legs, const bool* scheduled, const StateEstimate& est, double dt,
                          ContactDecision* out) {
  out->num_legs = num_legs;
  out->n_stance = 0;
  for (int i = 0; i < num_legs; ++i) {
    const bool sched = scheduled[i];
    if (sched && !prev_scheduled_[i]) contact_time_s_[i] = 0.0;
    if (sched && est.contact[i].contact) contact_time_s_[i] += dt;
    const bool touched_down = contact_time_s_[i] >= kTouchdownTime_s;
    prev_scheduled_[i] = sched ? 1 : 0;
    out->scheduled[i] = prev_scheduled_[i];
    out->late[i] = sched && !touched_down && est.events[i].event == GaitEvent::kLateContact ? 1 : 0;
    out->early[i] = !sched && est.events[i].event == GaitEvent::kEarlyContact ? 1 : 0;
    out->stance[i] = sched && !out->late[i] ? 1 : 0;
    out->n_stance += out->stance[i];
  }
}

}  // namespace cheetah::control
