// The state estimator's parameters from a parameter file: the optional `estimator:` section of a controller
// file (config/controller/*.yaml).  Every key is optional and defaults to the compiled-in value of the
// parameter structs (orientation_filter.h, position_velocity_kf.h, contact_estimator.h, gait_event_fsm.h,
// leg_force_observer.h, state_estimator.h), the one place the defaults live; an absent section gives
// StateEstimatorParams{} exactly.
#pragma once

#include "config/config_reader.h"
#include "estimation/state_estimator.h"

namespace cheetah {

// Reads `key` of `parent` (absent: the defaults).  Unknown keys and bad values are errors of the parent's file.
StateEstimatorParams read_estimator_params(const config::Map& parent, const std::string& key);

}  // namespace cheetah
