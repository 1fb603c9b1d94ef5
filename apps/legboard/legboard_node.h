// The leg-board process: one or four boards, each on its own CAN bus, fed shaft state by the simulator
// over LCM (SIM_LEG_<leg>, cheetah::motor_state_t, on the plant URL when one is given) and answering every physics step with its joint
// torques (LEG_TORQUE_<leg>, cheetah::motor_torque_t, same step number), plus diagnostics at 10 Hz
// (LEGBOARD_STATUS_<leg>).  With lockstep_wait_s the answer waits for the controller's commands, so a
// lockstep simulator advances with the controller in the loop.  Without simulator messages the boards keep ticking at 1 kHz on the wall clock,
// with the last shaft state (still shafts), so a bus can be tested on its own.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "apps/hw_bridge/actuator_config.h"

namespace cheetah::legboard_app {

struct NodeOptions {
  std::vector<int> legs;               // 0..3
  std::vector<std::string> can;        // one address per leg
  std::string robot_file = "mini_cheetah";  // a name (config search path) or a file
  std::string lcm_url;                 // empty: no LCM
  // The simulator's link (SIM_LEG_<leg> in, LEG_TORQUE_<leg> out) when not empty and not lcm_url, which then
  // carries only LEGBOARD_STATUS_<leg>: on the robot the motors' wires are not its network.
  std::string plant_url;
  bool lcm_optional = false;           // the default URL: run on without LCM when it cannot open
  hw::ActuatorOptions actuators;
  double free_run_dt_s = 0.001;        // tick without a simulator
  double sim_silence_s = 0.05;         // simulator considered gone after this
  double status_period_s = 0.1;
  // Lockstep (> 0): a simulator step is answered only once the controller's command frames for it (three
  // since the previous answer) have arrived, or after this long; without frames for 0.5 s it answers at once.
  double lockstep_wait_s = 0.0;
};

// Buses of `--leg all` from one address: a trailing number N gives N..N+3 (can0 -> can0..can3); a
// comma-separated list of four is taken as is.  Throws std::invalid_argument.
std::vector<std::string> expand_bus_addresses(const std::string& address, int count);

class Node {
 public:
  explicit Node(const NodeOptions& opt);  // throws std::runtime_error with one line
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // One line describing what runs, after "READY ".
  std::string describe() const;
  // Runs until stop_fd is readable.  Returns 0, or 1 after a fatal bus error (message on stderr).
  int run(int stop_fd);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cheetah::legboard_app
