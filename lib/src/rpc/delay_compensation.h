// Prediction delay compensation (thesis 5.2, equations 5.1-5.3).
//
// The solver is handed the state and leg phases the robot is expected to have when the solution comes back:
// the measured solve times are averaged by a first-order filter (dt_bar), the state is integrated forward
// over dt_bar (5.1) and every leg phase is advanced by dt_bar / T_P (5.2-5.3).  The thesis holds the inputs
// being applied now; predict_state_scheduled integrates those the loop will apply (the previous plan's, with
// the schedule's contact changes and the loop's feedback), which a 20-50 ms delay needs (docs/rpc.md).
// No allocation; usable in any thread.
#pragma once

#include <Eigen/Dense>
#include <cstdint>

#include "gait/gait_table.h"
#include "rpc/rpc_problem.h"
#include "rpc/tracking_feedback.h"
#include "rpc/warm_start.h"

namespace cheetah::rpc {

// First-order filter of the solve time: dt_bar <- dt_bar + alpha (dt - dt_bar).
class SolveTimeFilter {
 public:
  SolveTimeFilter(double alpha, double initial_s);
  void update(double measured_s);   // non-finite or negative measurements are ignored
  double value() const { return value_; }
  int count() const { return count_; }

 private:
  double alpha_, value_;
  int count_ = 0;
};

// The inputs applied during the prediction: per leg the world force and the foot position; legs with
// stance == 0 apply no force.
struct AppliedInputs {
  int num_legs = 0;
  const Eigen::Vector3d* f_W = nullptr;       // [leg] [N]
  const Eigen::Vector3d* p_foot_W = nullptr;  // [leg] [m]
  const uint8_t* stance = nullptr;            // [leg]
};

// (5.1): the state after dt seconds of the simplified dynamics of the NLP (3.4-3.6) with the inputs held
// constant: pddot = sum f / m + g, Thetaddot = I_B^-1 Rz(psi)^T sum (p_foot - p) x f, integrated exactly for
// constant accelerations (evaluated at the current state).
StateVec predict_state(const StateVec& x, const AppliedInputs& u, const RpcPhysics& physics, double dt);

// The previous plan's state at controller time t, linear between its knots (as RpcPlan::state_at); false
// outside its horizon or without a plan.
bool planned_state_at(const PreviousSolve& prev, double t, StateVec* x);

// (5.1) over a delay that may span contact changes and is long against the body's dynamics (a plan applied
// 1/rate after its request, 50 ms at 20 Hz): the body model integrated in steps of at most kPredictionStep_s
// with the inputs the control loop will apply until the new plan arrives, instead of those applied now.
// Per leg and step: no force where the gait schedule (leg_phase advanced with time) says swing; in stance
// the previous plan's force where that plan covers the step and has the leg in contact (what the solution
// filter executes), at its planned foot position for a foot that lands during the delay; else the force
// applied now (a leg in stance now) or an equal share of the weight (a leg that lands).  With the loop's
// plan tracking enabled (feedback, the controller's gains), plus its correction towards the previous plan's
// trajectory, computed as the loop computes it (rpc/tracking_feedback.h: capped per foot, in the pyramid).  prev may be nullptr or
// invalid (no plan yet): the held inputs of predict_state with the schedule's contact changes.  t_now is
// the controller time of x (prev's clock).
constexpr double kPredictionStep_s = 0.002;
StateVec predict_state_scheduled(const StateVec& x, const AppliedInputs& now, const PreviousSolve* prev,
                                 double t_now, const GaitDef& gait, const double* leg_phase,
                                 const RpcPhysics& physics, double dt, const TrackingGains& feedback = {});

// (5.2-5.3): Phi_i <- mod(Phi_i + dt / T_P, 1) for num_legs phases in place; a static gait is unchanged.
void predict_phases(const GaitDef& gait, double dt, double* leg_phase, int num_legs);

}  // namespace cheetah::rpc
