// Host-side conformance check of the motors on one CAN bus: enters motor mode, sweeps commands over ids
// 1..3 and checks that every reply decodes to what a Mini Cheetah motor controller must answer with the
// configured ranges (a reply whose torque does not follow the impedance law is measured against a pure
// damping probe, and a motor whose torque range differs from the configured one is named with the range
// it appears to have).  Prints `PASS name` / `FAIL name: why` lines.  Assumes still shafts (a board without
// a simulator, or a motor on the bench held still) and a cold motor (no thermal derating).
#pragma once

#include <array>
#include <cstdio>
#include <string>

#include "apps/hw_bridge/leg_can_driver.h"

extern "C" {
#include "legboard/can_transport.h"
#include "legboard/mc_protocol.h"
}

namespace cheetah::hw {

struct CanCheckOptions {
  std::array<mc_ranges, 3> ranges = LegCanConfig::default_ranges();  // per motor, as configured
  int reply_dlc = MC_REPLY_DLC_EXT;
  std::array<double, 3> torque_limit_frame{17.0, 17.0, 26.0 / (9.33 / 6.0)};  // actuator-output side [N m]
  int timeout_ms = 200;       // per reply
  int settle_ms = 2;          // between repeats of a command until its torque settled (feed-forward filter)
  int sweep_per_motor = 12;
  // > 0: the gentle check for motors on a robot (legs in the air): every command asks at most this torque
  // [N m at the actuator], stays near the present position, nothing saturates, and the law is checked on
  // the position and velocity each reply reports (the shafts may move).  0: the full check (still shafts).
  double gentle_torque_Nm = 0.0;
  double watchdog_wait_s = 0.06;
  std::FILE* log = nullptr;            // when set: every frame sent and received, in `candump -L` format
  std::string log_interface = "can0";  // interface name written in the log
};

// One `candump -L` line: "(sec.usec) iface III#DDDD..." for a standard frame.
void write_candump_line(std::FILE* f, double wall_s, const std::string& iface, const struct can_frame& cf);

// Runs every check on `bus`; returns the number of failed checks (0: all passed).
int run_can_check(can_transport* bus, const CanCheckOptions& opt, std::FILE* out);

}  // namespace cheetah::hw
