#include "apps/operator/operator_command.h"

#include <cstdio>

namespace cheetah {
namespace operator_app {

namespace {
struct ModeName {
    Mode mode;
    const char* name;
};
constexpr ModeName kModeNames[] = {{Mode::passive, "passive"},
                                   {Mode::stand_up, "stand_up"},
                                   {Mode::stand, "stand"},
                                   {Mode::locomotion, "locomotion"},
                                   {Mode::damping, "damping"}};
}  // namespace

bool parse_mode(const std::string& name, Mode* out) {
    for (const auto& m : kModeNames) {
        if (name == m.name) {
            *out = m.mode;
            return true;
        }
    }
    return false;
}

const char* mode_name(Mode mode) {
    for (const auto& m : kModeNames) {
        if (m.mode == mode) return m.name;
    }
    return "?";
}

int gait_index(const std::string& name) {
    for (int i = 0; i < kGaitCount; ++i) {
        if (name == kGaitNames[i]) return i;
    }
    return -1;
}

OperatorCommand stop_and_stand(const OperatorCommand& from) {
    OperatorCommand c = from;
    c.vx_mps = c.vy_mps = c.yaw_rate_radps = 0.0;
    c.gait = "stand";
    if (!c.estop && c.mode != Mode::passive && c.mode != Mode::damping) c.mode = Mode::stand;
    return c;
}

std::string describe(const OperatorCommand& cmd) {
    char line[160];
    char height[24];
    if (cmd.body_height_m > 0.0) {
        std::snprintf(height, sizeof(height), "%.3f m", cmd.body_height_m);
    } else {
        std::snprintf(height, sizeof(height), "nominal");
    }
    std::snprintf(line, sizeof(line), "%s%-10s %-13s vx %+5.2f vy %+5.2f m/s  yaw %+5.2f rad/s  h %s",
                  cmd.estop ? "E-STOP " : "", mode_name(cmd.mode), cmd.gait.c_str(), cmd.vx_mps, cmd.vy_mps,
                  cmd.yaw_rate_radps, height);
    return line;
}

}  // namespace operator_app
}  // namespace cheetah
