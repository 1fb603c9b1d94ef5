// Stand <-> step switch for push recovery (thesis 6.3.3-6.3.4).  A standing robot pushed hard has no good
// solution with every foot pinned, so when its horizontal CoM speed or its tilt passes a trigger it starts
// the recovery gait (a trot), and once speed and tilt have stayed below the (lower) settle thresholds for the
// settle time it stands again.  The recovery gait may run at a shorter period than its Table 6.1 entry.
// Only a stand command is overridden: a stepping gait the operator chose is passed through.  No allocation;
// call once per control tick.
#pragma once

#include "gait/gait_table.h"
#include "rpc/rpc_config.h"
#include "rpc/rpc_problem.h"

namespace cheetah::control {

using rpc::RpcConfig;
using rpc::StateVec;

class GaitSwitchPolicy {
 public:
  // Throws std::invalid_argument when the recovery gait is unknown or static or the thresholds have no
  // hysteresis.
  explicit GaitSwitchPolicy(const RpcConfig& config);

  // The gait to run at time t given the operator's gait and the estimated state.
  const GaitDef* update(const GaitDef* commanded, const StateVec& x, double t);
  bool recovering() const { return recovering_; }
  int num_triggers() const { return triggers_; }
  void reset();

 private:
  double trigger_speed_, trigger_tilt_, settle_speed_, settle_tilt_, settle_time_;
  GaitDef recovery_;  // the recovery gait of Table 6.1, at the configured period
  bool recovering_ = false;
  bool settling_ = false;
  double settle_since_ = 0.0;
  int triggers_ = 0;
};

}  // namespace cheetah::control
