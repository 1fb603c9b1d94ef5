// Stand test and solver bench: the robot holds its nominal stance with joint PD (plus the weight
// feed-forward) on a scenario, and we measure height, penetration, contact-force balance and speed.
#pragma once

#include <string>

#include "model/robot_model.h"
#include "sim_ode/scenario.h"
#include "sim_ode/simulator.h"

namespace cheetah {
namespace sim {

struct StandTestResult {
  double trunk_height_m = 0.0;        // mean trunk CoM height above the ground over the last half
  double nominal_height_m = 0.0;
  double max_penetration_m = 0.0;     // deepest foot contact over the whole run
  double force_balance_error = 0.0;   // |sum f_z - m g| / (m g), mean over the last half
  double real_time_factor = 0.0;      // simulated time / wall time of the stepping loop
  double cpu_real_time_factor = 0.0;  // simulated time / CPU time of this thread (load-independent)
  double max_joint_error_m = 0.0;     // worst |foot from ODE bodies - foot from the joint angles| (constraint drift)
  double wall_s = 0.0;
  bool ok = false;                    // no divergence
  std::string error;
};

// `steps` physics steps of the stance hold.
StandTestResult run_stand_test(const RobotModel& model, const Scenario& scenario, const SimOptions& options,
                               double duration_s, uint64_t seed = 1);
// {"trunk_height_m":..,"max_penetration_m":..,"real_time_factor":..} plus the extra fields.
std::string stand_test_json(const StandTestResult& r);
// dWorldStep vs dWorldQuickStep (50 and 20 iterations) side by side at dt_s, and dWorldStep vs QuickStep-50 at
// half of it, one JSON line each, then the speed ratios measured in this run; returns the text.
std::string run_solver_bench(const RobotModel& model, const Scenario& scenario, double dt_s, double duration_s);

}  // namespace sim
}  // namespace cheetah
