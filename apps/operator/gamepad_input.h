// Gamepad control through the Linux joystick interface (/dev/input/jsN, struct js_event).
//
// Sticks set the velocities proportionally (full travel = the configured limit; a deadband around the
// centre reads as zero).  Buttons (numbers from config gamepad:, defaults for Xbox-style pads):
//   0 stand up, 1 e-stop (latched: damping), 2 stand, 3 locomotion in the selected gait,
//   4 / 5 previous / next gait, 6 quit, 7 release the e-stop (to passive).
// GamepadMapper is pure (events in, command out) so it can be tested without a device.
#pragma once

#include <linux/joystick.h>
#include <string>

#include "apps/operator/keyboard_input.h"
#include "apps/operator/operator_config.h"

namespace cheetah {
namespace operator_app {

class GamepadMapper {
public:
    explicit GamepadMapper(const OperatorConfig& config) : config_(config) {}
    // Applies one event; the command is clamped afterwards.
    KeyEffect apply(const js_event& event, OperatorCommand* cmd);
    // Stick position after the deadband, in [-1, 1].
    double shaped_axis(int16_t raw) const;

private:
    const OperatorConfig& config_;
    int gait_ = 3;  // trot
};

class JoystickDevice {
public:
    // Opens the device non-blocking; throws std::runtime_error with the path and reason.
    explicit JoystickDevice(const std::string& path);
    ~JoystickDevice();
    JoystickDevice(const JoystickDevice&) = delete;
    JoystickDevice& operator=(const JoystickDevice&) = delete;
    // Reads the events available now; returns the count, or -1 when the device is gone.
    int read_events(js_event* events, int max_events);

private:
    int fd_ = -1;
};

}  // namespace operator_app
}  // namespace cheetah
