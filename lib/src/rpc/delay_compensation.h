// Prediction delay compensation (thesis 5.2, equations 5.1-5.3).
//
// The solver is handed the state and leg phases the robot is expected to have when the solution comes back:
// the measured solve times are averaged by a first-order filter (dt_bar), the state is integrated forward
// over dt_bar with the inputs being applied now (5.1), and every leg phase is advanced by dt_bar / T_P
// (5.2-5.3).  No allocation; usable in any thread.
#pragma once

#include <Eigen/Dense>
#include <cstdint>

#include "gait/gait_table.h"
#include "rpc/rpc_problem.h"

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

// (5.2-5.3): Phi_i <- mod(Phi_i + dt / T_P, 1) for num_legs phases in place; a static gait is unchanged.
void predict_phases(const GaitDef& gait, double dt, double* leg_phase, int num_legs);

}  // namespace cheetah::rpc
