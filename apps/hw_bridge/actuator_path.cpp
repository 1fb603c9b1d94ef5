// The in-process actuator path (see actuator_path.h).
#include "apps/hw_bridge/actuator_path.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cheetah::hw {

namespace {
constexpr int kQueueFrames = 64;
}

ActuatorPath::ActuatorPath(const RobotModel& model, const ActuatorPathOptions& opt) : opt_(opt) {
  num_legs_ = model.num_legs();
  if (num_legs_ != 4) throw std::invalid_argument("ActuatorPath: the robot must have 4 legs");
  for (int l = 0; l < num_legs_; ++l)
    for (int j = 0; j < kMotorsPerLeg; ++j) tau_max_[3 * l + j] = model.legs[l].tau_max[j];
  data_.valid.fill(opt_.ideal);
  if (opt_.ideal) return;
  const ActuatorConfig actuators = load_actuator_config(model, opt_.actuators);
  hub_ = can_mem_hub_create(num_legs_, 2, kQueueFrames);
  if (!hub_) throw std::runtime_error("ActuatorPath: out of memory");
  can_transport_options board_opt, host_opt;
  can_transport_options_default(&board_opt);
  board_opt.mem_hub = hub_;
  host_opt = board_opt;
  for (int j = 0; j < kMotorsPerLeg; ++j) board_opt.filter_ids[j] = static_cast<uint32_t>(MC_ID_ABAD + j);
  board_opt.num_filter_ids = kMotorsPerLeg;
  host_opt.filter_ids[0] = MC_ID_MASTER;
  host_opt.num_filter_ids = 1;
  try {
    for (int l = 0; l < num_legs_; ++l) {
      const std::string addr = "mem:can" + std::to_string(l);
      char err[256];
      can_transport *b = nullptr, *h = nullptr;
      if (can_transport_open(addr.c_str(), &board_opt, &b, err, sizeof err) != 0) throw std::runtime_error(err);
      board_bus_.push_back(b);
      if (can_transport_open(addr.c_str(), &host_opt, &h, err, sizeof err) != 0) throw std::runtime_error(err);
      host_bus_.push_back(h);
      const legboard_params p = legboard_params_for_leg(model.legs[l], l, actuators);
      legboard* board = nullptr;
      if (legboard_create(&p, b, &board, err, sizeof err) != 0) throw std::invalid_argument(err);
      boards_.push_back(board);
      hosts_.push_back(std::make_unique<LegCanDriver>(h, leg_can_config_for_leg(model.legs[l], l, actuators)));
    }
  } catch (...) {
    release();
    throw;
  }
}

ActuatorPath::~ActuatorPath() { release(); }

void ActuatorPath::release() {
  hosts_.clear();
  for (legboard* b : boards_) legboard_destroy(b);
  for (can_transport* t : board_bus_) can_transport_close(t);
  for (can_transport* t : host_bus_) can_transport_close(t);
  boards_.clear();
  board_bus_.clear();
  host_bus_.clear();
  can_mem_hub_destroy(hub_);
  hub_ = nullptr;
}

void ActuatorPath::start(double t_s) {
  t_s_ = t_s;
  for (auto& h : hosts_) h->enter_motor_mode(t_s, 0);
}

void ActuatorPath::stop(double t_s) {
  t_s_ = t_s;
  for (auto& h : hosts_) h->exit_motor_mode(t_s, 0);
  for (size_t l = 0; l < boards_.size(); ++l) legboard_poll(boards_[l]);
  for (auto& h : hosts_) h->receive(t_s, 0);
}

bool ActuatorPath::command(const JointCommands12& cmd, double t_s) {
  t_s_ = t_s;
  for (int i = 0; i < 3 * num_legs_; ++i)
    if (!std::isfinite(cmd.q_des[i]) || !std::isfinite(cmd.qd_des[i]) || !std::isfinite(cmd.kp[i]) ||
        !std::isfinite(cmd.kd[i]) || !std::isfinite(cmd.tau_ff[i]))
      return false;
  if (opt_.ideal) {
    ideal_cmd_ = cmd;
    return true;
  }
  bool ok = true;
  for (int l = 0; l < num_legs_; ++l) {
    LegCommand lc;
    for (int j = 0; j < kMotorsPerLeg; ++j) {
      const int i = 3 * l + j;
      lc[j] = JointCommand{cmd.q_des[i], cmd.qd_des[i], cmd.kp[i], cmd.kd[i], cmd.tau_ff[i]};
    }
    ok = hosts_[l]->send_command(lc, t_s) && ok;
  }
  return ok;
}

void ActuatorPath::actuate(const std::array<double, kMaxJoints>& q, const std::array<double, kMaxJoints>& qd,
                           double dt, std::array<double, kMaxJoints>* tau) {
  if (opt_.ideal) {
    for (int i = 0; i < 3 * num_legs_; ++i) {
      const JointCommands12& c = ideal_cmd_;
      double t = c.kp[i] * (c.q_des[i] - q[i]) + c.kd[i] * (c.qd_des[i] - qd[i]) + c.tau_ff[i];
      if (!std::isfinite(t)) t = 0.0;
      (*tau)[i] = std::clamp(t, -tau_max_[i], tau_max_[i]);
      data_.q[i] = q[i];
      data_.qd[i] = qd[i];
      data_.tau[i] = (*tau)[i];
    }
    t_s_ += dt;
    return;
  }
  t_s_ += dt;
  for (int l = 0; l < num_legs_; ++l) {
    legboard_set_shaft_state(boards_[l], &q[3 * l], &qd[3 * l]);
    legboard_step(boards_[l], dt);
    legboard_joint_torque(boards_[l], &(*tau)[3 * l]);
    LegCanDriver& h = *hosts_[l];
    h.receive(t_s_, 0);
    const LegFeedback& fb = h.feedback();
    for (int j = 0; j < kMotorsPerLeg; ++j) {
      data_.q[3 * l + j] = fb.motor[j].q;
      data_.qd[3 * l + j] = fb.motor[j].qd;
      data_.tau[3 * l + j] = fb.motor[j].tau;
    }
    data_.valid[l] = fb.valid;
  }
}

legboard_status ActuatorPath::board_status(int leg) const {
  legboard_status s{};
  if (leg >= 0 && leg < static_cast<int>(boards_.size())) legboard_get_status(boards_[leg], &s);
  return s;
}

const LegFeedback& ActuatorPath::host_feedback(int leg) const {
  static const LegFeedback kNone{};
  if (leg < 0 || leg >= static_cast<int>(hosts_.size())) return kNone;
  return hosts_[leg]->feedback();
}

}  // namespace cheetah::hw
