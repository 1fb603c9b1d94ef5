#include "apps/operator/command_message.h"

namespace cheetah {
namespace operator_app {

operator_command_t CommandMessageBuilder::build(const OperatorCommand& cmd, int64_t utime_us) {
    operator_command_t m{};
    m.utime = utime_us;
    m.seq = next_seq_++;
    m.v_des_B[0] = cmd.vx_mps;
    m.v_des_B[1] = cmd.vy_mps;
    m.yaw_rate_des = cmd.yaw_rate_radps;
    m.body_height = cmd.body_height_m;
    m.gait = cmd.gait;
    m.mode = static_cast<int8_t>(cmd.estop ? Mode::damping : cmd.mode);
    m.estop = cmd.estop;
    return m;
}

}  // namespace operator_app
}  // namespace cheetah
