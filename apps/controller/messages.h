// What cheetah-ctrl publishes, built from the locomotion controller's objects: STATE_ESTIMATE,
// CONTACT_ESTIMATE, RPC_PLAN and CONTROLLER_STATUS (lcmtypes/*.lcm).  Every message built here passes the
// project's own validation (apps/common/lcm_validate.h).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "cheetah/contact_estimate_t.hpp"
#include "cheetah/controller_status_t.hpp"
#include "cheetah/rpc_plan_t.hpp"
#include "cheetah/state_estimate_t.hpp"
#include "control/locomotion_controller.h"

namespace cheetah::ctrl_app {

void fill_state_estimate(const StateEstimate& e, int64_t utime, state_estimate_t* out);
void fill_contact_estimate(const StateEstimate& e, const GaitScheduler& gait, const control::ControllerTelemetry& tel,
                           int64_t utime, contact_estimate_t* out);
// `utime` stamps the request time.  Reuses out's storage (no allocation once it has held a plan).
void fill_rpc_plan(const rpc::RpcPlan& plan, int64_t utime, rpc_plan_t* out);

// Timing of one report interval of the control loop (from PeriodicLoop, or measured per tick in lockstep).
struct LoopTiming {
  double period_us_mean = 0.0;
  double jitter_us_max = 0.0;
  int64_t deadline_misses_total = 0;
};

// Counters the status carries that come from elsewhere (CAN, LCM subscriptions, the RPC scheduler).
struct StatusInputs {
  int64_t utime = 0;
  LoopTiming loop;
  int64_t rpc_failures = 0;
  int64_t can_timeouts = 0;
  std::array<bool, 4> leg_ok{};
  int64_t bad_messages = 0;
  int64_t operator_messages = 0;  // the operator link's counts (operator_link.h)
  int64_t operator_seq_gaps = 0;
  std::string message;
};

// Per-interval statistics of the controller: solve rate and median solve time over controller time, the
// fallback share of balancing ticks.  Fixed capacity, no allocation per tick.
class StatusAccumulator {
 public:
  void add_tick(double t, const control::ControllerTelemetry& tel);
  void add_plan(double solve_ms);
  // Builds the status for the interval since the previous build and starts a new interval.
  void build(const control::ControllerTelemetry& tel, const StatusInputs& in, controller_status_t* out);

  double last_rpc_rate_hz() const { return last_rate_hz_; }

 private:
  static constexpr int kMaxPlans = 512;
  double t_first_ = -1.0, t_last_ = -1.0;
  int64_t ticks_ = 0, balancing_ticks_ = 0, fallback_ticks_ = 0;
  int plans_ = 0;
  std::array<double, kMaxPlans> solve_ms_{};
  double last_rate_hz_ = 0.0;
};

}  // namespace cheetah::ctrl_app
