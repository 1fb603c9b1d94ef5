// Phase-based gait scheduler (thesis 2.25-2.27) running the gaits of Table 6.1 (gait_table.h).
//
// State, readable at every tick:
//  - the overall phase Phi_0 in [0, 1), advancing at 1 / T_P (frozen in stand);
//  - per leg a phase phi_i in [0, 1), which advances at (1 + c_i) / T_P where c_i is a bounded correction
//    (|c_i| <= max_phase_correction < 1) pulling phi_i towards mod(Phi_0 + offset_i, 1).  After a gait switch the
//    legs therefore glide to the new offsets: phases never jump and never run backwards;
//  - per leg the switching phase in force, which changes only at the leg's next touchdown (phi_i wrapping
//    through 1 -> 0) so that a switch never flips a leg between stance and swing in mid-step.
// Leg i is scheduled in stance iff phi_i <= switching_phase_i (2.26).  Stance subphase = phi_i / sw_i, swing
// subphase = (phi_i - sw_i) / (1 - sw_i), both in [0, 1].
//
// Stand: legs in stance freeze; legs in swing finish their step at the previous period, then freeze in stance.
// Leaving stand (where phase has no meaning): the legs start at mod(offset_i, 1) of the new gait.
//
// No allocation after construction; update() is the 1 kHz call.
#pragma once

#include <array>
#include <string>

#include "gait/gait_table.h"

namespace cheetah {



struct GaitSchedulerParams {
  double max_phase_correction = 0.5;   // bound on c_i: phase rate stays within [0.5, 1.5] / T_P
  double phase_correction_gain = 4.0;  // c_i = gain * wrapped offset error [1/cycle]
  // Period adaptation (2.27): T_P = 2 h tan(alpha_max) / |v + psi_dot x r| + T_swing, clamped.
  double alpha_max_rad = 0.35;         // maximum leg angle hip -> foot
  double period_min_s = 0.25;
  double period_max_s = 0.8;
};

struct LegSchedule {
  bool stance = true;          // s_Phi (2.26)
  double phase = 0.0;          // phi_i in [0, 1)
  double subphase = 0.0;       // progress through the current stance or swing, [0, 1]
  double switching_phase = 1.0;
  double time_remaining_s = 0.0;  // until the end of the current stance/swing (+inf in stand)
  double stance_duration_s = 0.0; // of the current/next stance at the current period (+inf in stand)
  double swing_duration_s = 0.0;  // of the current/next swing at the current period
};

class GaitScheduler {
 public:
  explicit GaitScheduler(int num_legs, const GaitSchedulerParams& params = {});

  // Selects a gait by name (stand, amble, walking_trot, trot, running_trot, pace, bound, rotary_gallop, pronk).
  // Returns false (and keeps the current gait) for an unknown name.
  bool set_gait(const std::string& name);
  // Selects a gait definition (must have num_legs offsets; throws std::invalid_argument otherwise).
  void set_gait(const GaitDef& gait);
  // Sets the period used from now on (not for stand), clamped to [period_min_s, period_max_s] unless
  // `clamp` is false.  The phase rate changes, the phase does not jump.
  void set_period(double period_s, bool clamp = true);
  // Period from (2.27): h body height, v_xy_W body velocity, yaw rate and the hip vectors r_i (body frame,
  // rotated by yaw into the world by the caller or taken as body-aligned) -- the largest foot speed over legs
  // sets the period.  Clamped to [period_min_s, period_max_s].  Does not change the scheduler.
  double adapted_period(double height_m, const double v_xy_W[2], double yaw_rate, const double* r_xy_legs,
                        double swing_time_s) const;

  // Advances by dt [s] (dt >= 0, finite; throws std::invalid_argument otherwise).
  void update(double dt);

  const GaitDef& gait() const { return gait_; }
  double period_s() const { return period_s_; }  // +inf in stand
  double overall_phase() const { return phase0_; }
  int num_legs() const { return num_legs_; }
  LegSchedule leg(int i) const;
  bool in_stance(int i) const { return leg(i).stance; }

  // Predicted scheduled contact of leg i at t_ahead seconds from now, assuming the current gait and period and
  // the present phase rate correction held.  Before the leg's next touchdown its current switching phase
  // applies, after it the gait's.
  bool contact_at(double t_ahead_s, int leg) const;
  // Predicted phase of leg i at t_ahead seconds from now (same assumptions).
  double phase_at(double t_ahead_s, int leg) const;

 private:
  double phase_rate(int i) const;  // d phi_i / dt [1/s]

  int num_legs_;
  GaitSchedulerParams params_;
  GaitDef gait_;
  GaitDef previous_;  // timing used by swinging legs while entering stand
  double period_s_;
  double moving_period_s_;  // the last finite period (used by legs finishing a step into stand)
  double phase0_ = 0.0;
  std::array<double, kGaitMaxLegs> phase_{};
  std::array<double, kGaitMaxLegs> sw_{};
  std::array<double, kGaitMaxLegs> correction_{};
};

}  // namespace cheetah
