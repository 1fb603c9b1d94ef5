// The cheetah-ctrl process: the locomotion controller between LCM (IMU, operator command in; state
// estimate, contact estimate, RPC plan and controller status out) and the four legs on CAN.
//  - real time (default): a PeriodicLoop at rate_hz on the monotonic clock (clock_nanosleep to absolute
//    deadlines), SCHED_FIFO asked for the loop thread, the controller's clock is the wall clock.  The RPC
//    solver thread gets the lowest SCHED_FIFO priority by default: below every 1 kHz thread, so a solver
//    busy all the time cannot delay them (a solve the loop's work slows past max_solve_time is dropped and
//    the heuristics carry on), above ordinary jobs, so a shared machine does not take its CPU; both threads
//    can be placed on CPU lists;
//  - lockstep: one tick per simulator IMU sample, the controller's clock is the IMU's utime (the simulator
//    clock), RPC plans are released after their measured latency on that clock (SimClockRpcScheduler).
// The silence timeouts (a leg, the IMU) run on the loop's running time in real time (a stall of the
// controller's own thread or host, visible as ticks it lost whole, is not the leg's or the IMU's silence)
// and on the simulator clock in lockstep.
// Channels: SIM_IMU (imu_t), OPERATOR_CMD (operator_command_t) in, both validated and bad ones counted;
// STATE_ESTIMATE and CONTACT_ESTIMATE at estimate_rate_hz of controller time, RPC_PLAN per new plan,
// CONTROLLER_STATUS at status_rate_hz of wall time.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "apps/controller/control_core.h"
#include "apps/hw_bridge/actuator_config.h"

namespace cheetah::ctrl_app {

struct NodeOptions {
  std::string robot_file = "mini_cheetah";  // a name (config search path) or a file
  std::string controller_file;           // empty: config/controller/<robot name>.yaml
  std::vector<std::string> can;          // four bus addresses, FR FL BR BL
  std::string lcm_url;
  bool lockstep = false;
  double rpc_latency_s = -1.0;  // lockstep: >= 0 forces the plan latency (runs repeat); < 0: each solve's CPU time
  double rate_hz = 1000.0;
  double estimate_rate_hz = 250.0;
  double status_rate_hz = 10.0;
  int rt_priority = 90;                  // 0: do not ask for SCHED_FIFO
  int solver_priority = 0;               // SCHED_FIFO of the RPC solver thread (0: normal; needs rt_priority)
  std::string loop_cpus;                 // CPU list of the loop thread (and LCM's receive thread); "": any
  std::string solver_cpus;               // CPU list of the RPC solver thread; "": any
  double duration_s = 0.0;               // > 0: stop after this much controller time (tests)
  CoreOptions core;
  hw::ActuatorOptions actuators;
  can_mem_hub* mem_hub = nullptr;        // for mem: CAN addresses (tests)
};

class ControllerNode {
 public:
  explicit ControllerNode(const NodeOptions& opt);  // throws std::runtime_error with one line
  ~ControllerNode();
  ControllerNode(const ControllerNode&) = delete;
  ControllerNode& operator=(const ControllerNode&) = delete;

  // What runs, after "READY ".
  std::string describe() const;
  // Runs until stop_fd is readable (or the duration).  Returns 0, or 1 on a fatal error (one line on stderr).
  int run(int stop_fd);
  // After run(): one JSON object with the loop's timing over the whole run (ticks, deadline_misses,
  // ticks_skipped, lateness_us_p50/p99/max; null lateness in lockstep, where ticks follow the simulator)
  // and the RPC counts.  cheetah-ctrl prints it as its last stdout line, "STATS {...}".
  std::string stats_json() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cheetah::ctrl_app
