// The operator's configuration (config/operator/limits.yaml): command ranges, the publish rate, keyboard
// steps and the gamepad mapping.  Every command leaves the app clamped to these ranges; a non-finite value
// is refused, never clamped.
#pragma once

#include <string>

#include "apps/operator/operator_command.h"

namespace cheetah {
namespace operator_app {

struct Range {
    double min = 0.0;
    double max = 0.0;
    double clamp(double v) const { return v < min ? min : (v > max ? max : v); }
};

struct KeyboardSteps {
    double vx_mps = 0.1;
    double vy_mps = 0.05;
    double yaw_rate_radps = 0.1;
};

// Linux joystick numbering (jsN): axes and buttons.  Defaults fit Xbox-style pads with the xpad driver.
struct GamepadMap {
    int axis_vx = 1;       // left stick up/down (up is negative)
    int axis_vy = 0;       // left stick left/right
    int axis_yaw = 3;      // right stick left/right
    double deadband = 0.1; // fraction of full stick travel treated as zero
    int button_stand_up = 0;
    int button_estop = 1;
    int button_stand = 2;
    int button_locomotion = 3;
    int button_gait_prev = 4;
    int button_gait_next = 5;
    int button_quit = 6;
    int button_release_estop = 7;
};

struct OperatorConfig {
    Range vx_mps{-1.0, 1.5};
    Range vy_mps{-0.5, 0.5};
    Range yaw_rate_radps{-1.5, 1.5};
    Range body_height_m{0.0, 0.4};  // 0 means "nominal"
    double publish_rate_hz = 50.0;
    KeyboardSteps keyboard;
    GamepadMap gamepad;
};

// Loads and checks the file; throws ConfigError naming file, line and key.  Missing keys keep the defaults.
OperatorConfig load_operator_config(const std::string& path);
// Same, from YAML text; `origin` names the source in error messages.
OperatorConfig parse_operator_config(const std::string& yaml_text, const std::string& origin);

// Clamps the command to the configured ranges.  Returns an empty string when the command may be sent, else
// why it is refused (a non-finite field, an unknown gait); `clamped` says whether any value was changed.
std::string clamp_command(const OperatorConfig& config, OperatorCommand* cmd, bool* clamped);

}  // namespace operator_app
}  // namespace cheetah
