// Command line of cheetah-ctrl (see ctrl_options.h).
#include "apps/controller/ctrl_options.h"

#include "apps/common/cli_args.h"
#include "apps/common/realtime.h"
#include "apps/hw_bridge/actuator_cli.h"
#include "apps/controller/can_legs.h"

#include <stdexcept>
#include <utility>

namespace cheetah::ctrl_app {

const char* const kCtrlUsage =
    "usage: cheetah-ctrl [--can ADDR] [options]\n"
    "  --can ADDR             first leg bus: udp:can0 (default; legs FR FL BR BL on can0..can3, the UDP\n"
    "                         fallback bus), socketcan:can0 or socketcan:vcan0, udp:bus4@17610, the boards\n"
    "                         on another host: udp:can0@HOST:PORT[/BIND[:BPORT]] (ports count up per leg),\n"
    "                         or four addresses separated by commas\n"
    "  --lcm-url URL          LCM URL (default udpm://239.255.76.67:7667?ttl=0)\n"
    "  --lockstep             one tick per SIM_IMU sample on the simulator clock (with cheetah-sim --lockstep)\n"
    "  --rpc-latency-ms X     with --lockstep: plans apply X ms of simulator time after their request (a forced\n"
    "                         latency: runs repeat); default: each solve's own CPU time\n"
    "  --robot NAME|FILE      default mini_cheetah (config/robots/NAME.yaml on the data search path)\n"
    "  --controller NAME|FILE default the robot's name (config/controller/NAME.yaml)\n"
    "  --rate-hz F            control loop rate (default 1000)\n"
    "  --rt-priority N        SCHED_FIFO priority asked for the loop (default 90, with --lockstep 0: a\n"
    "                         lockstep run does not depend on timing, and real-time processes spinning\n"
    "                         through the simulation would starve the operator; 0: do not ask)\n"
    "  --solver-priority N    SCHED_FIFO priority of the RPC solver thread (default 0: normal priority.  A\n"
    "                         solver busy all the time at any SCHED_FIFO priority keeps the real-time\n"
    "                         threads' share of both CPUs near 100 %, and the kernel's real-time throttling\n"
    "                         (sched_rt_runtime_us, 95 %) then stops every one of them for up to 50 ms\n"
    "                         (docs/multiprocess.md); with --rt-priority only)\n"
    "  --cpu LIST             CPUs of the loop thread, e.g. 1 or 0-1 (default: any)\n"
    "  --solver-cpu LIST      CPUs of the RPC solver thread (default: any)\n"
    "  --estimate-rate-hz F   STATE_ESTIMATE / CONTACT_ESTIMATE rate (default 250)\n"
    "  --status-rate-hz F     CONTROLLER_STATUS rate (default 10)\n"
    "  --heartbeat-timeout-s S  operator silence before stop-and-stand (default 0.5)\n"
    "  --leg-silent-ms N      a leg without replies this long -> damping (default 20, at most 50)\n"
    "  --imu-timeout-ms N     no IMU sample this long -> damping (default 50)\n"
    "  --firmware v1|v2       motor-controller firmware generation (default: the robot's actuator file, v2)\n"
    "  --duration S           stop after S s of controller time\n"
    "  -h, --help             print this help and exit\n"
    "Prints READY when running; SIGINT/SIGTERM stop it (damping, then motor mode off).\n";

NodeOptions parse_ctrl_options(int argc, const char* const* argv) {
  apps::CliArgs args(argc, argv);
  NodeOptions o;
  const std::string can = args.value("--can").value_or("udp:can0");
  try {
    o.can = leg_bus_addresses(can);
  } catch (const std::exception& e) {
    throw apps::CliError(e.what());
  }
  o.lcm_url = args.lcm_url();
  o.lockstep = args.flag("--lockstep");
  o.rpc_latency_s = args.number("--rpc-latency-ms", -1.0, -1.0, 1000.0) * 1e-3;
  o.robot_file = args.value("--robot").value_or(o.robot_file);
  o.controller_file = args.value("--controller").value_or("");
  o.rate_hz = args.number("--rate-hz", 1000.0, 50.0, 10000.0);
  o.rt_priority = static_cast<int>(args.integer("--rt-priority", o.lockstep ? 0 : 90, 0, 99));
  o.solver_priority = static_cast<int>(args.integer("--solver-priority", 0, 0, 99));
  for (auto [flag, field] : {std::pair{"--cpu", &o.loop_cpus}, std::pair{"--solver-cpu", &o.solver_cpus}}) {
    *field = args.value(flag).value_or("");
    try {
      apps::parse_cpu_list(*field);
    } catch (const std::invalid_argument& e) {
      throw apps::CliError(std::string(flag) + ": " + e.what());
    }
  }
  o.estimate_rate_hz = args.number("--estimate-rate-hz", 250.0, 1.0, 10000.0);
  o.status_rate_hz = args.number("--status-rate-hz", 10.0, 0.5, 1000.0);
  o.core.heartbeat_timeout_s = args.number("--heartbeat-timeout-s", 0.5, 0.05, 60.0);
  o.core.leg_silent_s = args.number("--leg-silent-ms", 20.0, 2.0, 50.0) * 1e-3;
  o.core.imu_timeout_s = args.number("--imu-timeout-ms", 50.0, 2.0, 10000.0) * 1e-3;
  o.actuators = hw::parse_actuator_options(args, false);
  o.duration_s = args.number("--duration", 0.0, 0.0, 1e6);
  args.finish();
  return o;
}

}  // namespace cheetah::ctrl_app
