// cheetah-legboard's subscription: SIM_LEG_<leg> (motor_state_t).  A state that passes is given to a leg board
// (legboard_set_shaft_state, then one tick) as the process does; the board's torques must stay finite.
#include <cmath>

extern "C" {
#include "legboard/can_transport.h"
#include "legboard/legboard.h"
}
#include "test/fuzz/fuzz_lcm.h"

namespace {
legboard* make_board() {
  static can_mem_hub* hub = can_mem_hub_create(1, 2, 64);
  can_transport_options opt;
  can_transport_options_default(&opt);
  opt.mem_hub = hub;
  can_transport* bus = nullptr;
  char err[256];
  if (can_transport_open("mem:leg", &opt, &bus, err, sizeof err) != 0) cheetah::fuzz::fail("lcm_legboard", err);
  legboard_params p;
  legboard_params_default(&p);
  legboard* b = nullptr;
  if (legboard_create(&p, bus, &b, err, sizeof err) != 0) cheetah::fuzz::fail("lcm_legboard", err);
  return b;
}
}  // namespace

FUZZ_TARGET {
  static cheetah::fuzz::LcmProcess* process = [] {
    static legboard* board = make_board();
    auto* p = new cheetah::fuzz::LcmProcess;
    for (const char* leg : {"FR", "FL", "BR", "BL"})
      p->subscribe<cheetah::motor_state_t>(std::string("SIM_LEG_") + leg, [](const cheetah::motor_state_t& m) {
        legboard_set_shaft_state(board, m.q, m.qd);
        legboard_step(board, 0.001);
        double tau[3];
        legboard_joint_torque(board, tau);
        for (double t : tau)
          if (!std::isfinite(t)) cheetah::fuzz::fail("lcm_legboard", "the board's torque is not finite");
      });
    return p;
  }();
  process->run(data, size);
  return 0;
}
