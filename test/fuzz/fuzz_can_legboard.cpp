// The firmware side of the CAN path: frames from the host to one leg board (legboard/: id filter, DLC check,
// special frames, mc_unpack_command, the motor FSM and the control law), one tick after each frame.  The board's
// torques must stay finite and within its limits whatever arrives.
#include <cmath>

extern "C" {
#include "legboard/can_transport.h"
#include "legboard/legboard.h"
}
#include "test/fuzz/fuzz_can.h"
#include "test/fuzz/fuzz_util.h"

namespace {
struct Rig {
  can_mem_hub* hub = nullptr;
  can_transport* host = nullptr;
  can_transport* board_bus = nullptr;
  legboard* board = nullptr;
  legboard_params params;
};

Rig* make_rig() {
  auto* r = new Rig;
  char err[256];
  r->hub = can_mem_hub_create(1, 2, 64);
  can_transport_options opt;
  can_transport_options_default(&opt);
  opt.mem_hub = r->hub;
  if (can_transport_open("mem:leg", &opt, &r->host, err, sizeof err) != 0) cheetah::fuzz::fail("can_legboard", err);
  for (int j = 0; j < 3; ++j) opt.filter_ids[j] = static_cast<uint32_t>(MC_ID_ABAD + j);
  opt.num_filter_ids = 3;
  if (can_transport_open("mem:leg", &opt, &r->board_bus, err, sizeof err) != 0) cheetah::fuzz::fail("can_legboard", err);
  legboard_params_default(&r->params);
  return r;
}
}  // namespace

FUZZ_TARGET {
  static Rig* rig = make_rig();
  char err[256];
  // A fresh board per input (the FSM state of one input must not leak into the next).
  if (legboard_create(&rig->params, rig->board_bus, &rig->board, err, sizeof err) != 0)
    cheetah::fuzz::fail("can_legboard", err);
  const double q[3] = {0.1, -0.8, 1.6}, qd[3] = {0.0, 0.0, 0.0};
  for (size_t k = 0; k < cheetah::fuzz::can_record_count(size); ++k) {
    const struct can_frame f = cheetah::fuzz::can_record(data, k);
    can_transport_send(rig->host, &f);
    legboard_set_shaft_state(rig->board, q, qd);
    legboard_step(rig->board, 0.001);
    double tau[3];
    legboard_joint_torque(rig->board, tau);
    for (int j = 0; j < 3; ++j) {
      const double limit = rig->params.motor[j].tau_max_joint_Nm;
      if (!std::isfinite(tau[j]) || std::fabs(tau[j]) > limit + 1e-9)
        cheetah::fuzz::fail("can_legboard", "joint torque not finite or over the limit");
    }
    struct can_frame reply;
    while (can_transport_recv(rig->host, &reply, 0) == 1) {
    }
  }
  legboard_destroy(rig->board);
  rig->board = nullptr;
  return 0;
}
