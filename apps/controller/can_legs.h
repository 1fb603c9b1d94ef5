// The controller's four legs on CAN: one bus and one LegCanDriver per leg (FR, FL, BR, BL), the only way
// joint data come in and joint commands go out.  Per control tick:
//   legs.collect(now, 0)      drain the replies that arrived since the last tick (stamped now)
//   ... controller step on legs.joint_data() ...
//   legs.send(commands, now)  three command frames per leg
// A leg is `answering` while its three motors reply; `silent_s(leg, now)` says how long it has not.  A leg
// that answers again after being silent is put back into motor mode (its board may have restarted).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "apps/hw_bridge/actuator_config.h"
#include "apps/hw_bridge/actuator_path.h"
#include "apps/hw_bridge/leg_can_driver.h"
#include "model/robot_model.h"

extern "C" {
#include "legboard/can_transport.h"
}

namespace cheetah::ctrl_app {

constexpr int kLegs = 4;

struct CanLegsStats {
  uint64_t timeouts = 0;           // motor replies missed, all legs
  uint64_t send_errors = 0;        // frames the transport refused
  uint64_t refused_commands = 0;   // non-finite commands not sent (never expected)
  uint64_t unexpected_frames = 0;  // frames that were not replies of motors 1..3
  uint64_t motor_mode_entries = 0; // enter-motor-mode sequences sent
};

class CanLegs {
 public:
  // One address per leg (see legboard/can_transport.h), `mem_hub` for mem: addresses (tests), else null.
  // Throws std::runtime_error naming the address that cannot be opened.
  CanLegs(const RobotModel& model, const std::vector<std::string>& addresses, const hw::ActuatorOptions& actuators,
          can_mem_hub* mem_hub = nullptr);
  ~CanLegs();
  CanLegs(const CanLegs&) = delete;
  CanLegs& operator=(const CanLegs&) = delete;

  // Motor mode on every leg, waiting up to timeout_ms for the replies; returns the legs that answered.
  std::array<bool, kLegs> start(double now_s, int timeout_ms);
  // Motor mode off (best effort, waits up to timeout_ms).
  void stop(double now_s, int timeout_ms);

  // Reads the waiting replies; with wait_s > 0 waits up to that long for the awaited ones.
  void collect(double now_s, double wait_s);
  // Sends one command per joint (index 3*leg + joint).  Returns false when a leg's frames were not sent.
  bool send(const hw::JointCommands12& cmd, double now_s);

  const hw::JointData12& joint_data() const { return data_; }
  bool answering(int leg) const { return data_.valid[leg]; }
  // Time since the leg last had all three motors fresh (since construction when never).
  double silent_s(int leg, double now_s) const { return now_s - last_valid_s_[leg]; }
  bool ever_answered(int leg) const { return ever_valid_[leg]; }
  const hw::LegFeedback& feedback(int leg) const { return drivers_[leg]->feedback(); }
  const std::string& address(int leg) const { return addresses_[leg]; }
  CanLegsStats stats() const;

 private:
  void update(double now_s);

  std::vector<std::string> addresses_;
  std::array<can_transport*, kLegs> buses_{};
  std::array<std::unique_ptr<hw::LegCanDriver>, kLegs> drivers_;
  hw::JointData12 data_;
  std::array<double, kLegs> last_valid_s_{};
  std::array<bool, kLegs> ever_valid_{}, was_valid_{};
  bool started_clock_ = false;
  CanLegsStats stats_;
};

// "udp:can0" -> udp:can0..can3 (the trailing number counts up per leg; an "@port" counts up too, and so do
// the peer's and the listening port of "udp:can0@<host>:<port>[/<bind>[:<bport>]]"); four
// comma-separated addresses are taken as they are.  Throws std::invalid_argument.
std::vector<std::string> leg_bus_addresses(const std::string& first_or_list);

}  // namespace cheetah::ctrl_app
