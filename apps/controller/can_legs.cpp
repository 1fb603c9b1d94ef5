// The controller's legs on CAN (see can_legs.h).
#include "apps/controller/can_legs.h"

#include <poll.h>

#include <cctype>
#include <cmath>
#include <stdexcept>

#include "apps/common/clock.h"

namespace cheetah::ctrl_app {

std::vector<std::string> leg_bus_addresses(const std::string& spec) {
  std::vector<std::string> out;
  if (spec.find(',') != std::string::npos) {
    size_t start = 0;
    for (;;) {
      const size_t comma = spec.find(',', start);
      out.push_back(spec.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (out.size() != kLegs) throw std::invalid_argument("--can: a list needs 4 addresses (FR,FL,BR,BL), got " + std::to_string(out.size()));
    for (const auto& a : out)
      if (a.empty()) throw std::invalid_argument("--can: empty address in the list");
    return out;
  }
  std::string base = spec;
  long port = -1;
  const size_t at = spec.find('@');
  if (at != std::string::npos && spec.find(':', at) != std::string::npos) {
    // udp:<bus>@<host>:<port>[/<bind>[:<bport>]]: the bus number, the peer's port and the listening port
    // count up per leg
    for (int k = 0; k < kLegs; ++k) {
      char a[160], err[256];
      if (can_udp_address_plus(spec.c_str(), k, a, sizeof a, err, sizeof err) != 0)
        throw std::invalid_argument("--can " + std::string(err));
      out.push_back(a);
    }
    return out;
  }
  if (at != std::string::npos) {
    base = spec.substr(0, at);
    const std::string p = spec.substr(at + 1);
    if (p.empty() || p.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("--can " + spec + ": the port after @ must be a number");
    port = std::stol(p);
  }
  size_t i = base.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(base[i - 1]))) --i;
  if (i == base.size() || i == 0)
    throw std::invalid_argument("--can " + spec + ": give the first bus ending in a number (udp:can0 -> can0..can3) or four addresses separated by commas");
  const long first = std::stol(base.substr(i));
  for (int k = 0; k < kLegs; ++k) {
    std::string a = base.substr(0, i) + std::to_string(first + k);
    if (port >= 0) a += "@" + std::to_string(port + k);
    out.push_back(a);
  }
  return out;
}

CanLegs::CanLegs(const RobotModel& model, const std::vector<std::string>& addresses,
                 const hw::ActuatorOptions& actuators, can_mem_hub* mem_hub)
    : addresses_(addresses) {
  if (model.num_legs() != kLegs) throw std::runtime_error("the controller needs a four-legged robot");
  if (addresses.size() != kLegs) throw std::runtime_error("one CAN address per leg is needed");
  can_transport_options opt;
  can_transport_options_default(&opt);
  opt.filter_ids[0] = MC_ID_MASTER;  // replies only
  opt.num_filter_ids = 1;
  opt.mem_hub = mem_hub;
  const hw::ActuatorConfig config = hw::load_actuator_config(model, actuators);
  for (int leg = 0; leg < kLegs; ++leg) {
    std::string why;
    if (!hw::motor_protocol_carries(model.legs[leg], leg, config, &why))
      throw std::runtime_error("the motors' ranges do not carry the robot: " + why);
  }
  try {
    for (int leg = 0; leg < kLegs; ++leg) {
      char err[256];
      if (can_transport_open(addresses[leg].c_str(), &opt, &buses_[leg], err, sizeof err) != 0)
        throw std::runtime_error(std::string("--can: leg ") + hw::leg_name(leg) + ": " + err);
      drivers_[leg] = std::make_unique<hw::LegCanDriver>(buses_[leg], hw::leg_can_config_for_leg(model.legs[leg], leg, config));
    }
  } catch (...) {
    for (auto& d : drivers_) d.reset();
    for (can_transport* b : buses_) can_transport_close(b);
    throw;
  }
}

CanLegs::~CanLegs() {
  for (auto& d : drivers_) d.reset();
  for (can_transport* b : buses_) can_transport_close(b);
}

std::array<bool, kLegs> CanLegs::start(double now_s, int timeout_ms) {
  std::array<bool, kLegs> ok{};
  for (int leg = 0; leg < kLegs; ++leg) {
    ok[leg] = drivers_[leg]->enter_motor_mode(now_s, timeout_ms);
    ++stats_.motor_mode_entries;
  }
  update(now_s);
  return ok;
}

void CanLegs::stop(double now_s, int timeout_ms) {
  for (auto& d : drivers_) d->exit_motor_mode(now_s, timeout_ms);
}

void CanLegs::collect(double now_s, double wait_s) {
  for (auto& d : drivers_) d->receive(now_s, 0);
  if (wait_s > 0.0) {
    const int64_t end_ns = apps::monotonic_ns() + static_cast<int64_t>(wait_s * 1e9);
    for (;;) {
      pollfd fds[kLegs];
      int n = 0;
      for (int leg = 0; leg < kLegs; ++leg) {
        bool awaiting = false;
        for (const auto& m : drivers_[leg]->feedback().motor) awaiting |= m.awaiting;
        const int fd = can_transport_fd(buses_[leg]);
        if (awaiting && fd >= 0) fds[n++] = {fd, POLLIN, 0};
      }
      const int64_t left_ns = end_ns - apps::monotonic_ns();
      if (n == 0 || left_ns <= 0) break;
      if (poll(fds, n, static_cast<int>(std::ceil(left_ns * 1e-6))) <= 0) break;
      for (auto& d : drivers_) d->receive(now_s, 0);
    }
  }
  update(now_s);
}

void CanLegs::update(double now_s) {
  if (!started_clock_) {
    last_valid_s_.fill(now_s);
    started_clock_ = true;
  }
  for (int leg = 0; leg < kLegs; ++leg) {
    hw::LegCanDriver& d = *drivers_[leg];
    d.update_status(now_s);
    const hw::LegFeedback& fb = d.feedback();
    for (int j = 0; j < hw::kMotorsPerLeg; ++j) {
      data_.q[3 * leg + j] = fb.motor[j].q;
      data_.qd[3 * leg + j] = fb.motor[j].qd;
      data_.tau[3 * leg + j] = fb.motor[j].tau;
    }
    data_.valid[leg] = fb.valid;
    if (fb.valid) {
      // A leg back after silence: its board may have restarted in rest mode.
      if (ever_valid_[leg] && !was_valid_[leg] && now_s - last_valid_s_[leg] > d.config().stale_after_s) {
        d.enter_motor_mode(now_s, 0);
        ++stats_.motor_mode_entries;
      }
      last_valid_s_[leg] = now_s;
      ever_valid_[leg] = true;
    }
    was_valid_[leg] = fb.valid;
  }
}

bool CanLegs::send(const hw::JointCommands12& cmd, double now_s) {
  bool ok = true;
  for (int leg = 0; leg < kLegs; ++leg) {
    hw::LegCommand lc;
    for (int j = 0; j < hw::kMotorsPerLeg; ++j) {
      const int k = 3 * leg + j;
      lc[j] = hw::JointCommand{cmd.q_des[k], cmd.qd_des[k], cmd.kp[k], cmd.kd[k], cmd.tau_ff[k]};
    }
    if (!drivers_[leg]->send_command(lc, now_s)) {
      ok = false;
      if (drivers_[leg]->last_error().find("non-finite") != std::string::npos)
        ++stats_.refused_commands;
      else
        ++stats_.send_errors;
    }
  }
  return ok;
}

CanLegsStats CanLegs::stats() const {
  CanLegsStats s = stats_;
  s.timeouts = 0;
  s.unexpected_frames = 0;
  for (const auto& d : drivers_) {
    for (const auto& m : d->feedback().motor) s.timeouts += m.timeouts;
    s.unexpected_frames += d->feedback().unexpected_frames;
  }
  return s;
}

}  // namespace cheetah::ctrl_app
