// The leg-board process logic (see legboard_node.h).
#include "config/data_files.h"
#include "apps/legboard/legboard_node.h"

#include <poll.h>

#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "apps/common/clock.h"
#include "apps/common/validated_subscription.h"
#include "cheetah/legboard_status_t.hpp"
#include "cheetah/motor_state_t.hpp"
#include "cheetah/motor_torque_t.hpp"
#include "model/robot_model.h"

extern "C" {
#include "legboard/can_transport.h"
#include "legboard/legboard.h"
}

namespace cheetah::legboard_app {

std::vector<std::string> expand_bus_addresses(const std::string& address, int count) {
  std::vector<std::string> out;
  if (address.find(',') != std::string::npos) {
    size_t start = 0;
    while (start <= address.size()) {
      const size_t comma = address.find(',', start);
      out.push_back(address.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (static_cast<int>(out.size()) != count)
      throw std::invalid_argument("--can: a list needs " + std::to_string(count) + " addresses, got " +
                                  std::to_string(out.size()));
    return out;
  }
  if (count == 1) return {address};
  if (address.rfind("udp:", 0) == 0 && address.find('@') != std::string::npos &&
      address.find(':', address.find('@')) != std::string::npos) {
    for (int k = 0; k < count; ++k) {  // udp:can0@<host>:<port>[/<bind>[:<bport>]] -> can0.., ports count up
      char a[160], err[256];
      if (can_udp_address_plus(address.c_str(), k, a, sizeof a, err, sizeof err) != 0)
        throw std::invalid_argument("--can " + std::string(err));
      out.push_back(a);
    }
    return out;
  }
  size_t i = address.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(address[i - 1]))) --i;
  if (i == address.size() || address.find('@') != std::string::npos)
    throw std::invalid_argument("--can " + address + ": for --leg all give a bus ending in a number (can0 -> can0..can3) or four addresses separated by commas");
  const int first = std::stoi(address.substr(i));
  for (int k = 0; k < count; ++k) out.push_back(address.substr(0, i) + std::to_string(first + k));
  return out;
}

struct Board {
  int leg = 0;
  can_transport* bus = nullptr;
  legboard* board = nullptr;
  double last_sim_wall_s = -1.0;   // wall time of the last simulator message
  int64_t last_sim_utime = -1;
  double last_tick_wall_s = 0.0;
  // lockstep: the step waiting for the controller's commands
  bool pending = false;
  double pending_since_s = 0.0, pending_dt = 0.0, last_frames_wall_s = -1.0;
  int64_t pending_utime = 0, pending_step = 0;
  uint64_t frames_at_answer = 0, frames_seen = 0;
};

struct Node::Impl {
  NodeOptions opt;
  std::vector<Board> boards;
  std::unique_ptr<lcm::LCM> lcm;        // LEGBOARD_STATUS_<leg>, and the simulator link without a plant URL
  std::unique_ptr<lcm::LCM> plant_own;  // the simulator link on its own URL
  lcm::LCM* plant = nullptr;            // where SIM_LEG_<leg> arrive and LEG_TORQUE_<leg> go
  // SIM_LEG_<leg> per board, decoded and checked by apps/common's validated subscription (declared after the
  // LCM objects, so destroyed before them).
  std::vector<std::unique_ptr<apps::ValidatedSubscription<cheetah::motor_state_t>>> sim_subs;

  ~Impl() {
    for (Board& b : boards) {
      legboard_destroy(b.board);
      can_transport_close(b.bus);
    }
  }

  static double now_s() { return static_cast<double>(apps::monotonic_ns()) * 1e-9; }

  void on_sim(Board& b, const cheetah::motor_state_t& m) {
    legboard_set_shaft_state(b.board, m.q, m.qd);  // refuses and counts non-finite values
    double dt = opt.free_run_dt_s;
    if (b.last_sim_utime >= 0 && m.utime > b.last_sim_utime)
      dt = std::min(static_cast<double>(m.utime - b.last_sim_utime) * 1e-6, opt.sim_silence_s);
    b.last_sim_utime = m.utime;
    b.last_sim_wall_s = now_s();
    b.last_tick_wall_s = b.last_sim_wall_s;
    if (opt.lockstep_wait_s > 0.0) {
      b.pending = true;
      b.pending_since_s = b.last_sim_wall_s;
      b.pending_dt = dt;
      b.pending_utime = m.utime;
      b.pending_step = m.step;
      try_answer(b, b.last_sim_wall_s);
      return;
    }
    step(b, dt);
    answer(b, m.utime, m.step);
  }

  void answer(Board& b, int64_t utime, int64_t step_no) {
    cheetah::motor_torque_t out{};
    out.utime = utime;
    out.step = step_no;
    legboard_joint_torque(b.board, out.tau);
    plant->publish("LEG_TORQUE_" + std::string(hw::leg_name(b.leg)), &out);
  }

  // Lockstep: answers the pending step once three frames came since the last answer, after the wait, or at
  // once when no controller has been heard for 0.5 s.
  void try_answer(Board& b, double now) {
    if (!b.pending) return;
    legboard_status s;
    legboard_get_status(b.board, &s);
    if (s.frames_rx != b.frames_seen) {
      b.frames_seen = s.frames_rx;
      b.last_frames_wall_s = now;
    }
    const bool commanded = s.frames_rx >= b.frames_at_answer + 3;
    const bool controller_gone = b.last_frames_wall_s < 0 || now - b.last_frames_wall_s > 0.5;
    if (!commanded && !controller_gone && now - b.pending_since_s < opt.lockstep_wait_s) return;
    b.pending = false;
    step(b, b.pending_dt);
    legboard_get_status(b.board, &s);
    b.frames_at_answer = b.frames_seen = s.frames_rx;
    answer(b, b.pending_utime, b.pending_step);
  }

  bool bus_failed = false;
  void step(Board& b, double dt) {
    if (legboard_step(b.board, dt) != 0) report_bus_error(b);
  }
  void report_bus_error(Board& b) {
    std::fprintf(stderr, "cheetah-legboard: %s: %s\n", can_transport_address(b.bus), can_transport_last_error(b.bus));
    bus_failed = true;
  }

  void publish_status(const Board& b) {
    legboard_status s;
    legboard_get_status(b.board, &s);
    cheetah::legboard_status_t m{};
    m.utime = apps::wall_utime_us();
    m.leg = static_cast<int8_t>(b.leg);
    for (int j = 0; j < 3; ++j) {
      m.mode[j] = static_cast<int8_t>(s.mode[j]);
      m.winding_temp_C[j] = s.winding_C[j];
      m.torque_limit[j] = s.torque_limit_joint_Nm[j];
      m.fault[j] = static_cast<int8_t>(s.fault[j]);
    }
    m.frames_rx = static_cast<int64_t>(s.frames_rx);
    m.frames_bad = static_cast<int64_t>(s.frames_bad);
    m.watchdog_trips = static_cast<int64_t>(s.watchdog_trips);
    lcm->publish("LEGBOARD_STATUS_" + std::string(hw::leg_name(b.leg)), &m);
  }
};

Node::Node(const NodeOptions& opt) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.opt = opt;
  if (opt.legs.size() != opt.can.size() || opt.legs.empty()) throw std::runtime_error("one CAN address per leg is needed");
  RobotModel model;
  try {
    model = load_robot_model(config::find_data_file("robots", opt.robot_file));
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("--robot: ") + e.what());
  }
  if (model.num_legs() != 4) throw std::runtime_error("--robot " + opt.robot_file + ": a leg board needs a 4-legged robot");
  can_transport_options topt;
  can_transport_options_default(&topt);
  for (int j = 0; j < 3; ++j) topt.filter_ids[j] = static_cast<uint32_t>(MC_ID_ABAD + j);
  topt.num_filter_ids = 3;
  hw::ActuatorConfig actuators;
  try {
    actuators = hw::load_actuator_config(model, opt.actuators);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("--robot: ") + e.what());
  }
  I.boards.reserve(opt.legs.size());
  for (size_t k = 0; k < opt.legs.size(); ++k) {
    Board b;
    b.leg = opt.legs[k];
    char err[256];
    if (can_transport_open(opt.can[k].c_str(), &topt, &b.bus, err, sizeof err) != 0) throw std::runtime_error(err);
    legboard_params p;
    try {
      p = hw::legboard_params_for_leg(model.legs[b.leg], b.leg, actuators);
    } catch (const std::exception& e) {
      can_transport_close(b.bus);
      throw std::runtime_error(std::string("--robot: ") + e.what());
    }
    if (legboard_create(&p, b.bus, &b.board, err, sizeof err) != 0) {
      can_transport_close(b.bus);
      throw std::runtime_error(err);
    }
    b.last_tick_wall_s = Impl::now_s();
    I.boards.push_back(b);
  }
  if (!opt.lcm_url.empty()) {
    auto l = std::make_unique<lcm::LCM>(opt.lcm_url);
    std::unique_ptr<lcm::LCM> p;
    const bool own_plant = !opt.plant_url.empty() && opt.plant_url != opt.lcm_url;
    if (l->good() && own_plant) {
      p = std::make_unique<lcm::LCM>(opt.plant_url);
      if (!p->good()) throw std::runtime_error("--plant-url " + opt.plant_url + ": LCM could not be opened");
    }
    if (!l->good()) {
      if (!opt.lcm_optional) throw std::runtime_error("--lcm-url " + opt.lcm_url + ": LCM could not be opened");
      std::fprintf(stderr, "cheetah-legboard: LCM %s unavailable; running without the simulator link\n",
                   opt.lcm_url.c_str());
    } else {
      I.lcm = std::move(l);
      I.plant_own = std::move(p);
      I.plant = I.plant_own ? I.plant_own.get() : I.lcm.get();
    }
  }
  if (I.plant) {
    for (Board& b : I.boards) {
      Board* board = &b;  // boards no longer grows: the address is stable
      I.sim_subs.push_back(std::make_unique<apps::ValidatedSubscription<cheetah::motor_state_t>>(
          *I.plant, "SIM_LEG_" + std::string(hw::leg_name(b.leg)),
          [&I, board](const cheetah::motor_state_t& m) { I.on_sim(*board, m); }));
    }
  }
}

Node::~Node() = default;

std::string Node::describe() const {
  std::string s = "cheetah-legboard";
  for (const Board& b : impl_->boards)
    s += std::string(" ") + hw::leg_name(b.leg) + "=" + can_transport_address(b.bus);
  s += impl_->lcm ? " lcm=" + impl_->opt.lcm_url : std::string(" lcm=off");
  if (impl_->plant_own) s += " plant=" + impl_->opt.plant_url;
  return s;
}

int Node::run(int stop_fd) {
  Impl& I = *impl_;
  std::vector<pollfd> fds;
  fds.push_back({stop_fd, POLLIN, 0});
  const size_t first_bus = fds.size();
  for (const Board& b : I.boards) fds.push_back({can_transport_fd(b.bus), POLLIN, 0});
  const size_t lcm_index = fds.size();
  if (I.lcm) fds.push_back({I.lcm->getFileno(), POLLIN, 0});
  const size_t plant_index = fds.size();
  if (I.plant_own) fds.push_back({I.plant_own->getFileno(), POLLIN, 0});
  double next_status = Impl::now_s() + I.opt.status_period_s;
  while (!I.bus_failed) {
    // wake for the next free-running tick of any board without a simulator
    double now = Impl::now_s();
    double next_tick = now + 1.0;
    for (const Board& b : I.boards)
      if (b.last_sim_wall_s < 0 || now - b.last_sim_wall_s > I.opt.sim_silence_s)
        next_tick = std::min(next_tick, b.last_tick_wall_s + I.opt.free_run_dt_s);
    if (I.lcm) next_tick = std::min(next_tick, next_status);
    for (const Board& b : I.boards)
      if (b.pending) next_tick = std::min(next_tick, b.pending_since_s + I.opt.lockstep_wait_s);
    const int wait_ms = std::max(0, static_cast<int>(std::ceil((next_tick - now) * 1000.0)));
    const int pr = poll(fds.data(), fds.size(), wait_ms);
    if (pr < 0 && errno != EINTR) {
      std::perror("cheetah-legboard: poll");
      return 1;
    }
    if (fds[0].revents & POLLIN) return 0;
    if (I.lcm && (fds[lcm_index].revents & POLLIN)) I.lcm->handleTimeout(0);
    if (I.plant_own && (fds[plant_index].revents & POLLIN)) I.plant_own->handleTimeout(0);
    now = Impl::now_s();
    for (size_t k = 0; k < I.boards.size(); ++k) {
      Board& b = I.boards[k];
      const bool sim_alive = b.last_sim_wall_s >= 0 && now - b.last_sim_wall_s <= I.opt.sim_silence_s;
      const double elapsed = now - b.last_tick_wall_s;
      if (!sim_alive && elapsed + 1e-6 >= I.opt.free_run_dt_s) {
        // A due tick reads the waiting frames itself, after advancing the watchdog: frames that queued
        // up while this process was not scheduled are not aged by the gap.
        I.step(b, std::min(elapsed, I.opt.sim_silence_s));
        b.last_tick_wall_s = now;
      } else if (fds[first_bus + k].revents & (POLLIN | POLLERR)) {
        if (legboard_poll(b.board) < 0) I.report_bus_error(b);
      }
      I.try_answer(b, now);
    }
    if (I.lcm && now >= next_status) {
      for (const Board& b : I.boards) I.publish_status(b);
      next_status = now + I.opt.status_period_s;
    }
  }
  return 1;
}

}  // namespace cheetah::legboard_app
