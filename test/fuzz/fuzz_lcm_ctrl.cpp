// cheetah-ctrl's subscriptions: SIM_IMU (imu_t) and OPERATOR_CMD (operator_command_t).  An operator command
// that passes goes on to the controller's operator link (apps/controller/operator_link.h) as in the process.
#include <cmath>

#include "apps/controller/operator_link.h"
#include "test/fuzz/fuzz_lcm.h"

namespace {
cheetah::fuzz::LcmProcess* make() {
  static cheetah::ctrl_app::OperatorLink link;
  static double t_s = 0.0;
  auto* p = new cheetah::fuzz::LcmProcess;
  p->subscribe<cheetah::imu_t>("SIM_IMU", [](const cheetah::imu_t& m) {
    if (!std::isfinite(m.quat_WB[0] + m.accel_B[0] + m.gyro_B[0])) cheetah::fuzz::fail("lcm_ctrl", "non-finite IMU accepted");
  });
  p->subscribe<cheetah::operator_command_t>("OPERATOR_CMD", [](const cheetah::operator_command_t& m) {
    t_s += 0.02;
    link.on_message(m, t_s, t_s);
    const cheetah::control::OperatorInput in = link.input(t_s, t_s);
    if (!in.v_des_B.allFinite() || !std::isfinite(in.yaw_rate_des) || !std::isfinite(in.body_height))
      cheetah::fuzz::fail("lcm_ctrl", "non-finite operator input reached the controller");
  });
  return p;
}
}  // namespace

FUZZ_TARGET {
  static cheetah::fuzz::LcmProcess* process = make();
  process->run(data, size);
  return 0;
}
