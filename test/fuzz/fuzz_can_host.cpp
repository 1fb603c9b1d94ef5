// The host side of the CAN path: frames from a leg's bus to the controller's driver (apps/hw_bridge/
// leg_can_driver: mc_unpack_reply, the motor id check, joint-side conversion, timeouts).  Before each frame the
// driver sends its three commands, as in a control tick; the feedback it keeps must stay finite.
#include <cmath>

#include "apps/hw_bridge/leg_can_driver.h"
#include "test/fuzz/fuzz_can.h"
#include "test/fuzz/fuzz_util.h"

namespace {
struct Rig {
  can_mem_hub* hub = nullptr;
  can_transport* host = nullptr;
  can_transport* board_bus = nullptr;
};

Rig* make_rig() {
  auto* r = new Rig;
  char err[256];
  r->hub = can_mem_hub_create(1, 2, 64);
  can_transport_options opt;
  can_transport_options_default(&opt);
  opt.mem_hub = r->hub;
  if (can_transport_open("mem:leg", &opt, &r->board_bus, err, sizeof err) != 0) cheetah::fuzz::fail("can_host", err);
  // No id filter on the host's end: every frame reaches the driver, which must sort them out itself.
  if (can_transport_open("mem:leg", &opt, &r->host, err, sizeof err) != 0) cheetah::fuzz::fail("can_host", err);
  return r;
}
}  // namespace

FUZZ_TARGET {
  static Rig* rig = make_rig();
  // Input: one byte for the firmware generation (bit 0: v1), then frame records.
  if (size < 1) return 0;
  cheetah::hw::LegCanConfig cfg;
  if (data[0] & 1) {  // the v1 firmware's ranges (its velocity range differs)
    mc_ranges r1;
    mc_ranges_for_firmware(MC_FIRMWARE_V1, &r1);
    cfg.ranges.fill(r1);
  }
  ++data;
  --size;
  cheetah::hw::LegCanDriver driver(rig->host, cfg);
  cheetah::hw::LegCommand cmd{};
  double now_s = 0.0;
  for (size_t k = 0; k < cheetah::fuzz::can_record_count(size); ++k) {
    driver.send_command(cmd, now_s);
    struct can_frame sent;
    while (can_transport_recv(rig->board_bus, &sent, 0) == 1) {
    }
    const struct can_frame f = cheetah::fuzz::can_record(data, k);
    can_transport_send(rig->board_bus, &f);
    driver.receive(now_s, 0);
    for (const cheetah::hw::MotorFeedback& m : driver.feedback().motor)
      if (!std::isfinite(m.q) || !std::isfinite(m.qd) || !std::isfinite(m.tau))
        cheetah::fuzz::fail("can_host", "feedback not finite");
    now_s += 0.001;
  }
  struct can_frame rest;
  while (can_transport_recv(rig->host, &rest, 0) == 1) {
  }
  return 0;
}
