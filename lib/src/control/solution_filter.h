// Asynchronous solution filtering (thesis 5.3, 5.5).  Runs in the control loop: per leg it picks the force
// and footstep to execute from the newest RPC plan, or from the heuristics when the plan's contact mode for
// "now" disagrees with the gait schedule (or there is no plan, or it has run out).  A leg that fell back
// stays on the heuristics until a newer plan agrees with the schedule for that leg.  Forces and footsteps are
// smoothed by first-order filters so that a new solution does not make them jump; a scheduled swing leg's
// force is zero at once (nothing to smooth into the air).  No allocation.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>

#include "rpc/rpc_plan.h"

namespace cheetah::control {

using rpc::kPlanMaxLegs;
using rpc::RpcPlan;

enum class PlanSource : uint8_t { kNone = 0, kRpc = 1, kHeuristic = 2 };

struct LegTarget {
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();         // force to apply (stance) [N]
  Eigen::Vector3d footstep_W = Eigen::Vector3d::Zero();  // where the foot should land (swing) [m]
  PlanSource source = PlanSource::kNone;
};

struct FilterInput {
  double t = 0.0;                                 // controller time [s]
  int num_legs = 0;
  const uint8_t* scheduled_stance = nullptr;      // [leg] the gait schedule now
  const Eigen::Vector3d* heuristic_f_W = nullptr;       // [leg] heuristic force (stance)
  const Eigen::Vector3d* heuristic_footstep_W = nullptr;  // [leg] heuristic touchdown point
};

class SolutionFilter {
 public:
  // Time constants of the force and footstep smoothing [s]; 0 = no smoothing.
  SolutionFilter(double force_tau_s, double footstep_tau_s);

  // plan may be nullptr (no solution yet).  Writes num_legs commands.
  void update(const RpcPlan* plan, const FilterInput& in, LegTarget* out);
  void reset();
  // Number of leg-ticks that used the heuristics because of a mode mismatch (not for lack of a plan).
  uint64_t mismatch_count() const { return mismatches_; }

 private:
  double force_tau_, step_tau_;
  double t_last_ = 0.0;
  bool started_ = false;
  uint64_t plan_id_ = 0;
  uint64_t mismatches_ = 0;
  std::array<uint8_t, kPlanMaxLegs> fallback_{};
  std::array<Eigen::Vector3d, kPlanMaxLegs> f_{}, step_{};
  std::array<uint8_t, kPlanMaxLegs> have_step_{};
};

}  // namespace cheetah::control
