#include "control/gait_switch_policy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cheetah::control {

GaitSwitchPolicy::GaitSwitchPolicy(const RpcConfig& c)
    : trigger_speed_(c.step_trigger_speed_mps),
      trigger_tilt_(c.step_trigger_tilt_rad),
      settle_speed_(c.settle_speed_mps),
      settle_tilt_(c.settle_tilt_rad),
      settle_time_(c.settle_time_s) {
  const GaitDef* g = find_gait(c.recovery_gait);
  if (!g || g->is_static())
    throw std::invalid_argument("gait switch: recovery gait '" + c.recovery_gait + "' is not a stepping gait");
  if (!(c.recovery_period_s >= 0.0) || !std::isfinite(c.recovery_period_s))
    throw std::invalid_argument("gait switch: the recovery period must be finite and >= 0");
  recovery_ = *g;
  if (c.recovery_period_s > 0.0) recovery_.period_s = c.recovery_period_s;
  if (!(settle_speed_ < trigger_speed_) || !(settle_tilt_ < trigger_tilt_))
    throw std::invalid_argument("gait switch: settle thresholds must be below the triggers");
}

void GaitSwitchPolicy::reset() {
  recovering_ = false;
  settling_ = false;
}

const GaitDef* GaitSwitchPolicy::update(const GaitDef* commanded, const StateVec& x, double t) {
  if (!commanded || !commanded->is_static()) {  // the operator asked for a stepping gait: not ours to change
    reset();
    return commanded;
  }
  const double speed = std::hypot(x[6], x[7]);
  const double tilt = std::max(std::abs(x[3]), std::abs(x[4]));
  const bool finite = std::isfinite(speed) && std::isfinite(tilt);
  if (!recovering_) {
    if (finite && (speed > trigger_speed_ || tilt > trigger_tilt_)) {
      recovering_ = true;
      settling_ = false;
      ++triggers_;
    }
  } else {
    const bool calm = finite && speed < settle_speed_ && tilt < settle_tilt_;
    if (!calm) {
      settling_ = false;
    } else if (!settling_) {
      settling_ = true;
      settle_since_ = t;
    } else if (t - settle_since_ >= settle_time_) {
      recovering_ = false;
      settling_ = false;
    }
  }
  return recovering_ ? &recovery_ : commanded;
}

}  // namespace cheetah::control
