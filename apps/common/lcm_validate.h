// Plausibility checks for every message type of the project, used by ValidatedSubscription.
//
// Each `message_problem(msg)` returns nullptr when the message is usable and otherwise a short static
// reason ("non-finite value", "mode out of range", ...).  They check: every floating-point field finite,
// enums and indices in range, quaternions near unit norm, variable-length sizes consistent, magnitudes
// inside physical bounds wide enough never to reject a real robot's data (limits below).  No allocation.
#pragma once

#include "cheetah/contact_estimate_t.hpp"
#include "cheetah/controller_status_t.hpp"
#include "cheetah/imu_t.hpp"
#include "cheetah/legboard_status_t.hpp"
#include "cheetah/motor_state_t.hpp"
#include "cheetah/motor_torque_t.hpp"
#include "cheetah/operator_command_t.hpp"
#include "cheetah/rpc_plan_t.hpp"
#include "cheetah/sim_control_t.hpp"
#include "cheetah/sim_truth_t.hpp"
#include "cheetah/state_estimate_t.hpp"

namespace cheetah {
namespace apps {

// Bounds used by the checks (generous on purpose: they catch garbage, not aggressive driving).
struct MessageBounds {
    static constexpr double kSpeed_mps = 20.0;          // |velocity| components
    static constexpr double kRate_radps = 100.0;        // |angular rate|
    static constexpr double kAccel_mps2 = 1000.0;       // |specific force|
    static constexpr double kJointPos_rad = 100.0;      // |joint position| (multi-turn motors)
    static constexpr double kJointVel_radps = 1000.0;
    static constexpr double kTorque_Nm = 500.0;
    static constexpr double kPosition_m = 1.0e5;
    static constexpr double kForce_N = 1.0e5;
    static constexpr double kQuatNormTol = 0.1;         // | |q| - 1 | allowed
    static constexpr int kPlanSegmentsMax = 1000;
};

bool all_finite(const double* values, int count);
// True when `name` is one of the nine gaits (stand, amble, walking_trot, trot, running_trot, pace, bound,
// rotary_gallop, pronk).
bool is_known_gait(const char* name);

const char* message_problem(const operator_command_t& msg);
const char* message_problem(const imu_t& msg);
const char* message_problem(const sim_truth_t& msg);
const char* message_problem(const motor_state_t& msg);
const char* message_problem(const motor_torque_t& msg);
const char* message_problem(const sim_control_t& msg);
const char* message_problem(const state_estimate_t& msg);
const char* message_problem(const contact_estimate_t& msg);
const char* message_problem(const rpc_plan_t& msg);
const char* message_problem(const controller_status_t& msg);
const char* message_problem(const legboard_status_t& msg);

// Checks on the raw bytes before LCM's generated decoder runs, for what that decoder gets wrong: it reads a
// string's int32 length and computes length - 1 without checking the sign (INT_MIN overflows, and the result
// is used as a size: a 2 GB read).  nullptr when the bytes may be decoded.  Types without strings need none.
template <class Msg>
const char* raw_problem(const Msg*, const void*, int) { return nullptr; }
const char* raw_problem(const operator_command_t*, const void* data, int size);

}  // namespace apps
}  // namespace cheetah
