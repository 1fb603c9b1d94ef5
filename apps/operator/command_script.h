// A timeline of operator commands from YAML (config/operator/*.yaml):
//
//   duration: 30.0              # optional end [s]; default: the last entry's time plus its ramp
//   timeline:
//     - {t: 0.0, mode: stand_up}
//     - {t: 2.5, mode: locomotion, gait: trot}
//     - {t: 3.0, vx: 1.0, ramp: 3.0}     # vx goes linearly from its value at 3.0 s to 1.0 at 6.0 s
//     - {t: 12.0, yaw_rate: 0.8, ramp: 0.5}
//
// Entry keys: t (required, seconds from the start, non-decreasing), ramp (>= 0, applies to the numeric keys
// of that entry), vx, vy, yaw_rate, body_height, gait, mode (passive, stand_up, stand, locomotion, damping),
// estop (true/false).  Values hold until changed.  Unknown keys, NaN, infinities, unknown gaits or modes
// and times out of order are refused with "file:line: key 'k': reason".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "apps/operator/operator_command.h"

namespace cheetah {
namespace operator_app {

struct ScriptEntry {
    double t_s = 0.0;
    double ramp_s = 0.0;
    std::optional<double> vx_mps, vy_mps, yaw_rate_radps, body_height_m;
    std::optional<std::string> gait;
    std::optional<Mode> mode;
    std::optional<bool> estop;
    int line = 0;  // 1-based line in the file
};

class CommandScript {
public:
    // Throws ConfigError (yaml_fields.h) naming file, line and key.
    static CommandScript load_file(const std::string& path);
    static CommandScript parse(const std::string& yaml_text, const std::string& name);

    // The command in effect at `t_s` seconds from the start (ramps interpolated).  Before the first entry,
    // and for anything not yet set, the defaults of OperatorCommand hold.
    OperatorCommand command_at(double t_s) const;
    double duration_s() const { return duration_s_; }
    const std::vector<ScriptEntry>& entries() const { return entries_; }

private:
    static CommandScript from_node(const void* root_node, const std::string& name);
    std::vector<ScriptEntry> entries_;
    double duration_s_ = 0.0;
};

}  // namespace operator_app
}  // namespace cheetah
