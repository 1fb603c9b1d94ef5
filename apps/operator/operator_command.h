// The operator's command as the app holds it, before it becomes an operator_command_t on OPERATOR_CMD.
#pragma once

#include <cstdint>
#include <string>

namespace cheetah {
namespace operator_app {

// Values of operator_command_t.mode.
enum class Mode : int8_t { passive = 0, stand_up = 1, stand = 2, locomotion = 3, damping = 4 };

// The nine gaits, in the order of the keyboard keys 1..9.
inline constexpr int kGaitCount = 9;
inline constexpr const char* kGaitNames[kGaitCount] = {"stand", "amble",  "walking_trot",  "trot", "running_trot",
                                                      "pace",  "bound",  "rotary_gallop", "pronk"};

struct OperatorCommand {
    double vx_mps = 0.0;          // forward, body frame
    double vy_mps = 0.0;          // left, body frame
    double yaw_rate_radps = 0.0;  // counter-clockwise
    double body_height_m = 0.0;   // 0 = the robot's nominal height
    std::string gait = "stand";
    Mode mode = Mode::passive;
    bool estop = false;
};

// "passive", "stand_up", "stand", "locomotion", "damping"; false when unknown.
bool parse_mode(const std::string& name, Mode* out);
const char* mode_name(Mode mode);
// Index 0..8 in kGaitNames, -1 when unknown.
int gait_index(const std::string& name);
// The command with zero velocities, standing still: what is sent last and on any input loss.
OperatorCommand stop_and_stand(const OperatorCommand& from);
// One status line, e.g. "LOCOMOTION trot  vx +0.50 vy +0.00 m/s  yaw +0.00 rad/s  h nominal".
std::string describe(const OperatorCommand& cmd);

}  // namespace operator_app
}  // namespace cheetah
