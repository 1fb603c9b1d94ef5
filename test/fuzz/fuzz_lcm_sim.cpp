// cheetah-sim's subscriptions: LEG_TORQUE_<leg> (motor_torque_t) and SIM_CONTROL (sim_control_t).
#include <cmath>

#include "test/fuzz/fuzz_lcm.h"

FUZZ_TARGET {
  static cheetah::fuzz::LcmProcess* process = [] {
    auto* p = new cheetah::fuzz::LcmProcess;
    for (const char* leg : {"FR", "FL", "BR", "BL"})
      p->subscribe<cheetah::motor_torque_t>(std::string("LEG_TORQUE_") + leg, [](const cheetah::motor_torque_t& m) {
        for (double t : m.tau)
          if (!std::isfinite(t)) cheetah::fuzz::fail("lcm_sim", "non-finite torque accepted");
      });
    p->subscribe<cheetah::sim_control_t>("SIM_CONTROL", [](const cheetah::sim_control_t& c) {
      if (c.command < cheetah::sim_control_t::CMD_PAUSE || c.command > cheetah::sim_control_t::CMD_QUIT)
        cheetah::fuzz::fail("lcm_sim", "unknown command accepted");
    });
    return p;
  }();
  process->run(data, size);
  return 0;
}
