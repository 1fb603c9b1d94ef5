// A solved RPC plan in fixed-capacity storage, for the control thread: copying or reading one never
// allocates.  Times are on the controller's clock.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>

#include "rpc/rpc_problem.h"

namespace cheetah::rpc {

constexpr int kPlanMaxSegments = 32;
constexpr int kPlanMaxLegs = 8;

struct RpcPlan {
  uint64_t id = 0;              // increases with every published plan; 0 = none
  SolveStatus status = SolveStatus::kNotSolved;
  int ipopt_status = kNoIpoptStatus;  // IPOPT ApplicationReturnStatus, the detail
  int iterations = 0;
  double cost = 0.0;
  double solve_time_s = 0.0;    // measured wall time of the solve
  double t_request = 0.0;       // controller time of the request
  double t_start = 0.0;         // controller time the plan's knot 0 refers to (request + predicted delay)
  double predicted_delay_s = 0.0;
  int num_segments = 0;
  int num_legs = 0;
  std::array<double, kPlanMaxSegments> dt{};
  std::array<std::array<uint8_t, kPlanMaxLegs>, kPlanMaxSegments> contact{};
  std::array<StateVec, kPlanMaxSegments + 1> x;
  std::array<std::array<Eigen::Vector3d, kPlanMaxLegs>, kPlanMaxSegments> r_W;
  std::array<std::array<Eigen::Vector3d, kPlanMaxLegs>, kPlanMaxSegments> f_W;

  double horizon() const {
    double h = 0.0;
    for (int k = 0; k < num_segments; ++k) h += dt[k];
    return h;
  }
  // Segment containing time tau after t_start; -1 before the start or after the horizon.
  int segment_at(double tau) const;
  // The planned state at time tau after t_start, linear between knot points (clamped to the first and last
  // knot outside the horizon).  False for an empty plan.
  bool state_at(double tau, StateVec* x_out) const;
};

// Fills a plan from a problem and its solution.  Returns false when they do not fit the capacity or do not
// match each other.
bool make_plan(const RpcProblem& problem, const RpcSolution& solution, RpcPlan* out);

}  // namespace cheetah::rpc
