// Adaptive timestep segmentation (thesis 5.1, Algorithm 1).
//
// From the current leg phases of a gait, cut the prediction horizon into N segments: a segment ends at every
// scheduled contact switch, a mode longer than the nominal step is split evenly into round(T / dt_nominal)
// pieces, a mode shorter than it is one segment, and a segment with every foot in swing is a flight phase
// (one segment, not split).  The horizon therefore shortens for gaits with many switches (the amble) and
// stays near N * dt_nominal for the trot (thesis Fig. 5-3).
//
// Phase convention (gait/gait_table.h): leg i is in stance iff Phi_i <= switching_phase.  A segment takes the
// mode that holds just after its start, so a leg exactly at its switching phase starts swing.
#pragma once

#include <cstdint>
#include <vector>

#include "gait/gait_table.h"

namespace cheetah::rpc {

struct Segmentation {
  std::vector<double> dt;                       // [k] segment duration [s]
  std::vector<std::vector<uint8_t>> contact;    // [k][leg] 1 = stance in segment k
  std::vector<uint8_t> flight;                  // [k] 1 = every foot in swing
  std::vector<uint8_t> mode_switch;             // [k] 1 = the contact mode of segment k differs from k-1
  std::vector<std::vector<double>> phase;       // [k][leg] leg phase at the start of segment k
  std::vector<double> t_start;                  // [k] time of the start of segment k from now [s]

  int num_segments() const { return static_cast<int>(dt.size()); }
  double horizon() const { return t_start.empty() ? 0.0 : t_start.back() + dt.back(); }
  int num_switches() const;                     // number of segments k >= 1 with mode_switch
};

// Takes leg `leg` out of contact in segment k (a foot that has not found the ground: no force there), keeping
// the flight and mode-switch flags consistent.
void clear_contact(Segmentation* s, int k, int leg);

// Segments N = num_segments steps ahead from the leg phases (one per gait offset, in [0, 1)).  A static gait
// (stand) gives N nominal steps in full stance.  Throws std::invalid_argument on bad input (phase count,
// non-finite values, dt_nominal <= 0, N < 1).
Segmentation segment_horizon(const GaitDef& gait, const std::vector<double>& leg_phase, double dt_nominal,
                             int num_segments);
// Same, writing into `out` (reuses its storage).
void segment_horizon(const GaitDef& gait, const std::vector<double>& leg_phase, double dt_nominal,
                     int num_segments, Segmentation* out);

// Leg phases of a gait at overall phase phi0: Phi_i = mod(phi0 + offset_i, 1).
std::vector<double> leg_phases(const GaitDef& gait, double phi0);
// Scheduled stance of one leg (Phi <= switching_phase; a static gait is always in stance).
bool scheduled_stance(const GaitDef& gait, double leg_phase);

}  // namespace cheetah::rpc
