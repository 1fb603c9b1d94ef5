// Gait definitions (thesis Table 6.1) as data.  The scheduler (gait_scheduler.h) runs them.
//
// Phase convention (thesis 2.25-2.26): an overall phase Phi_0 in [0, 1) advances at 1 / T_P; leg i has
// Phi_i = mod(Phi_0 + offset_i, 1) and is scheduled in stance iff Phi_i <= switching_phase.
// Stand has an infinite period and switching phase 1: always in stance.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace cheetah {

struct GaitDef {
  std::string name;               // stand, amble, walking_trot, trot, running_trot, pace, bound, rotary_gallop, pronk
  double period_s = 0.5;          // T_P [s]; +infinity for stand
  double switching_phase = 0.5;   // Phi_{c->cbar}: fraction of the cycle in stance
  std::vector<double> offset;     // Phi_{o,i} per leg (FR, FL, BR, BL)

  bool is_static() const { return !(period_s < std::numeric_limits<double>::infinity()); }
};

// The nine gaits of Table 6.1, for a quadruped, in table order.
const std::vector<GaitDef>& standard_gaits();
// Looks a gait up by name; returns nullptr when unknown.
const GaitDef* find_gait(const std::string& name);

}  // namespace cheetah
