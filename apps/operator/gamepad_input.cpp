#include "apps/operator/gamepad_input.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <unistd.h>

namespace cheetah {
namespace operator_app {

namespace {
// Positive stick deflection `s` (in [-1, 1]) maps to `positive_limit`, negative to `negative_limit`.
double scale(double s, double negative_limit, double positive_limit) {
    return s >= 0.0 ? s * positive_limit : -s * negative_limit;
}
}  // namespace

double GamepadMapper::shaped_axis(int16_t raw) const {
    double a = static_cast<double>(raw) / 32767.0;
    a = a < -1.0 ? -1.0 : (a > 1.0 ? 1.0 : a);
    const double db = config_.gamepad.deadband;
    if (std::fabs(a) <= db) return 0.0;
    return (a > 0 ? 1.0 : -1.0) * (std::fabs(a) - db) / (1.0 - db);
}

KeyEffect GamepadMapper::apply(const js_event& event, OperatorCommand* cmd) {
    const GamepadMap& m = config_.gamepad;
    const int type = event.type & ~JS_EVENT_INIT;
    if (type == JS_EVENT_AXIS) {
        // Up and left are negative on the joystick interface; forward, left and counter-clockwise are positive.
        const double s = -shaped_axis(event.value);
        if (event.number == m.axis_vx) {
            cmd->vx_mps = scale(s, config_.vx_mps.min, config_.vx_mps.max);
        } else if (event.number == m.axis_vy) {
            cmd->vy_mps = scale(s, config_.vy_mps.min, config_.vy_mps.max);
        } else if (event.number == m.axis_yaw) {
            cmd->yaw_rate_radps = scale(s, config_.yaw_rate_radps.min, config_.yaw_rate_radps.max);
        } else {
            return KeyEffect::none;
        }
    } else if (type == JS_EVENT_BUTTON) {
        if ((event.type & JS_EVENT_INIT) || event.value == 0) return KeyEffect::none;  // act on presses only
        const int b = event.number;
        if (b == m.button_estop) {
            cmd->estop = true;
            cmd->mode = Mode::damping;
        } else if (b == m.button_release_estop) {
            if (cmd->estop) {
                cmd->estop = false;
                cmd->mode = Mode::passive;
            }
        } else if (b == m.button_quit) {
            return KeyEffect::quit;
        } else if (cmd->estop) {
            return KeyEffect::none;  // nothing but the release leaves an e-stop
        } else if (b == m.button_stand_up) {
            cmd->mode = Mode::stand_up;
        } else if (b == m.button_stand) {
            cmd->mode = Mode::stand;
            cmd->gait = "stand";
        } else if (b == m.button_locomotion) {
            cmd->mode = Mode::locomotion;
            cmd->gait = kGaitNames[gait_];
        } else if (b == m.button_gait_prev || b == m.button_gait_next) {
            gait_ = (gait_ + (b == m.button_gait_next ? 1 : kGaitCount - 1)) % kGaitCount;
            cmd->gait = kGaitNames[gait_];
        } else {
            return KeyEffect::none;
        }
    } else {
        return KeyEffect::none;
    }
    if (cmd->estop) cmd->vx_mps = cmd->vy_mps = cmd->yaw_rate_radps = 0.0;
    bool clamped = false;
    clamp_command(config_, cmd, &clamped);
    return KeyEffect::changed;
}

JoystickDevice::JoystickDevice(const std::string& path) {
    fd_ = open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error("cannot open gamepad " + path + ": " + std::strerror(errno));
}

JoystickDevice::~JoystickDevice() {
    if (fd_ >= 0) close(fd_);
}

int JoystickDevice::read_events(js_event* events, int max_events) {
    const ssize_t n = read(fd_, events, sizeof(js_event) * static_cast<size_t>(max_events));
    if (n > 0) return static_cast<int>(n / static_cast<ssize_t>(sizeof(js_event)));
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
    return -1;  // n == 0 (writer closed) or ENODEV: the pad is gone
}

}  // namespace operator_app
}  // namespace cheetah
