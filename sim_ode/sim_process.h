// The cheetah-sim process loop: a Simulator served over LCM.
//
// Every physics step k it publishes SIM_IMU (imu_t) and SIM_LEG_<FR|FL|BR|BL> (motor_state_t with step = k),
// SIM_TRUTH (sim_truth_t) at a lower rate, and takes LEG_TORQUE_<leg> (motor_torque_t) answers.
//  - realtime (default): paced to the wall clock on an absolute grid (step k at start + k dt, waited for
//    with an absolute clock_nanosleep, then the messages that arrived meanwhile) with the latest torques of each leg; each step's lateness after its
//    time is kept (stats_json: p50 / p99 / max), steps over 5 ms late are counted as behind and reported on
//    stderr at most once a second, and after a stall of over 100 ms the grid restarts (no catch-up burst).
//  - lockstep: step k runs only when all four legs answered step k (answers for other steps are counted as
//    stale and ignored); on a timeout the missing legs keep their last torques and the timeout is counted.
//    Until every leg has answered once, the state of step 0 is re-sent each timeout and nothing advances.
// Malformed torque messages (decode failure, non-finite values) are counted and dropped; magnitudes are
// clamped at tau_max by the simulator.  With a plant_url the leg channels are there and the rest on lcm_url.
// SIM_CONTROL (sim_control_t) pauses, resumes, resets, pushes, quits.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "sim_ode/simulator.h"

namespace cheetah {
namespace sim {

struct ProcessOptions {
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  // The motors' link (SIM_LEG_<leg> out, LEG_TORQUE_<leg> in) when not empty and not lcm_url: on the robot
  // these are the motors' wires, not its network, and a URL of their own keeps the 8 messages per step off
  // every other process on the bus (docs/multiprocess.md, "Real time on two cores").
  std::string plant_url;
  bool lockstep = false;
  double lockstep_timeout_s = 0.1;
  double truth_rate_hz = 100.0;
  double duration_s = 0.0;        // stop after this much simulated time (0: run until told to stop)
};

struct ProcessStats {
  int64_t steps = 0;
  int64_t timeouts = 0;           // lockstep: steps advanced without every leg's answer
  int64_t malformed = 0;          // torque or control messages that failed to decode or were not finite
  int64_t stale = 0;              // lockstep: answers for another step
  int64_t behind = 0;             // realtime: steps that started late by more than 5 ms (see stats_json)
  int64_t clamped = 0;            // torques clamped at tau_max
  double real_time_factor = 0.0;  // recent
};

class SimProcess {
 public:
  // Throws SimError when LCM cannot start on the URL.
  SimProcess(Simulator& sim, const ProcessOptions& options);
  ~SimProcess();
  SimProcess(const SimProcess&) = delete;
  SimProcess& operator=(const SimProcess&) = delete;

  // Serves until quit, the duration, a readable stop_fd (e.g. a signalfd; -1: none) or a divergence.
  // Prints READY on stdout once subscribed.  Returns 0 on a clean stop, 4 when the physics diverged.
  int run(int stop_fd);
  const ProcessStats& stats() const;
  std::string stats_json() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sim
}  // namespace cheetah
