// Gait definitions (thesis Table 6.1) as data.  The scheduler (gait_scheduler.h) runs them.
//
// Phase convention (thesis 2.25-2.26): an overall phase Phi_0 in [0, 1) advances at 1 / T_P; leg i has
// Phi_i = mod(Phi_0 + offset_i, 1) and is scheduled in stance iff Phi_i <= switching_phase.
// Stand has an infinite period and switching phase 1: always in stance.
//
// A GaitDef is a fixed-size value (an id, the timing and the offsets): copying one allocates nothing, so a
// gait crosses to the solver thread by value and the control tick never looks a gait up by name.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace cheetah {

constexpr int kGaitMaxLegs = 8;

// Table 6.1 order; kCustom is any other gait (built by a caller, e.g. through the C API).
enum class GaitId : int8_t {
  kStand = 0, kAmble, kWalkingTrot, kTrot, kRunningTrot, kPace, kBound, kRotaryGallop, kPronk, kCustom
};

struct GaitDef {
  GaitId id = GaitId::kCustom;
  double period_s = 0.5;          // T_P [s]; +infinity for stand
  double switching_phase = 0.5;   // Phi_{c->cbar}: fraction of the cycle in stance
  int num_legs = 0;               // offsets used
  std::array<double, kGaitMaxLegs> offset{};  // Phi_{o,i} per leg (FR, FL, BR, BL)

  bool is_static() const { return !(period_s < std::numeric_limits<double>::infinity()); }
  // The Table 6.1 name ("trot"), or "custom"; a static string.
  const char* name() const;
};

// Builds a gait value from a list of offsets (at most kGaitMaxLegs; throws std::invalid_argument otherwise).
GaitDef make_gait(GaitId id, double period_s, double switching_phase, const std::vector<double>& offsets);

// The nine gaits of Table 6.1, for a quadruped, in table order (index = GaitId).
const std::vector<GaitDef>& standard_gaits();
// Looks a gait up by name; returns nullptr when unknown.  Not for the control tick: use gait(GaitId).
const GaitDef* find_gait(const std::string& name);
// The Table 6.1 gait of an id (not kCustom).
const GaitDef& standard_gait(GaitId id);
const char* gait_name(GaitId id);

}  // namespace cheetah
