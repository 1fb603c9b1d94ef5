// The cheetah-ctrl process logic (see controller_node.h).
#include "config/data_files.h"
#include "apps/controller/controller_node.h"

#include <poll.h>

#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "apps/common/clock.h"
#include "apps/common/periodic_loop.h"
#include "apps/common/rate_limited_log.h"
#include "apps/common/realtime.h"
#include "apps/common/validated_subscription.h"
#include "apps/controller/can_legs.h"
#include "apps/controller/messages.h"
#include "apps/controller/sim_clock_scheduler.h"
#include "cheetah/imu_t.hpp"
#include "heuristics/heuristic_params.h"
#include "rpc/rpc_config.h"

namespace cheetah::ctrl_app {
namespace {

constexpr const char* kProgram = "cheetah-ctrl";
constexpr int kStartTimeoutMs = 50;   // motor-mode replies at start
constexpr double kLockstepReplyWaitS = 0.005;
constexpr double kLockstepSolverWaitS = 0.02;  // per tick, below the leg boards' 50 ms lockstep wait
constexpr int kMaxMessagesPerTick = 200;  // a flood cannot starve the loop

double now_wall_s() { return static_cast<double>(apps::monotonic_ns()) * 1e-9; }

bool fd_readable(int fd) {
  if (fd < 0) return false;
  pollfd p{fd, POLLIN, 0};
  return poll(&p, 1, 0) > 0 && (p.revents & POLLIN);
}

// Loop timing measured per tick (lockstep: ticks follow the simulator, not a clock).
class TickTimer {
 public:
  explicit TickTimer(double period_s) : period_us_(period_s * 1e6) {}
  void tick_started(int64_t now_ns) {
    if (last_ns_ > 0) {
      const double p = (now_ns - last_ns_) * 1e-3;
      sum_ += p;
      ++n_;
      jitter_ = std::max(jitter_, std::abs(p - period_us_));
    }
    last_ns_ = now_ns;
  }
  void tick_done(int64_t now_ns) {
    if ((now_ns - last_ns_) * 1e-3 > period_us_) ++misses_;
  }
  long misses_total() const { return static_cast<long>(misses_); }
  LoopTiming take() {
    LoopTiming t;
    t.period_us_mean = n_ > 0 ? sum_ / n_ : 0.0;
    t.jitter_us_max = jitter_;
    t.deadline_misses_total = misses_;
    sum_ = jitter_ = 0.0;
    n_ = 0;
    return t;
  }

 private:
  double period_us_;
  int64_t last_ns_ = 0, misses_ = 0;
  double sum_ = 0.0, jitter_ = 0.0;
  long n_ = 0;
};

std::string controller_file_for(const NodeOptions& o, const RobotModel& m) {
  return config::find_data_file("controller", o.controller_file.empty() ? m.name : o.controller_file);
}

}  // namespace

struct ControllerNode::Impl {
  NodeOptions opt;
  RobotModel model;
  std::unique_ptr<ControlCore> core;
  std::unique_ptr<CanLegs> legs;
  std::unique_ptr<lcm::LCM> lcm;
  apps::RateLimitedLog log{kProgram, 1.0};
  std::unique_ptr<apps::ValidatedSubscription<imu_t>> imu_sub;
  std::unique_ptr<apps::ValidatedSubscription<operator_command_t>> op_sub;
  apps::RealtimeResult rt;
  control::RpcScheduler* scheduler = nullptr;

  ImuSample imu;
  bool imu_new = false;
  bool legs_started = false;
  double t_now = 0.0;
  // The clock of the silence timeouts (legs over CAN, the IMU): in real time the loop's running time
  // (PeriodicLoop::running_ns: periods the loop lost whole to a stall of its own thread or host do not
  // count, so a stall of the controller is not taken for a silent leg or IMU), in lockstep the simulator's.
  double watch_s = 0.0;
  double imu_watch_s = 0.0;  // watch_s when the newest IMU sample arrived

  // The loop's timing over the whole run, for stats_json().
  struct RunTiming {
    long ticks = 0, deadline_misses = 0, ticks_skipped = 0;
    bool lateness = false;  // realtime: the lateness quantiles below are measured
    double lateness_us_p50 = 0.0, lateness_us_p99 = 0.0, lateness_us_max = 0.0;
  } run_timing;

  StatusAccumulator acc;
  state_estimate_t est_msg{};
  contact_estimate_t contact_msg{};
  rpc_plan_t plan_msg{};
  controller_status_t status_msg{};
  uint64_t last_plan_id = 0;
  double next_estimate_t = -1.0;
  hw::JointCommands12 cmd;

  void on_imu(const imu_t& m) {
    imu.have = true;
    imu.utime = m.utime;
    imu.accel_B = Eigen::Vector3d(m.accel_B[0], m.accel_B[1], m.accel_B[2]);
    imu.gyro_B = Eigen::Vector3d(m.gyro_B[0], m.gyro_B[1], m.gyro_B[2]);
    imu.quat_WB = Eigen::Quaterniond(m.quat_WB[0], m.quat_WB[1], m.quat_WB[2], m.quat_WB[3]).normalized();
    imu_watch_s = watch_s;
    imu_new = true;
  }

  // The published messages' sensor time: the IMU sample's utime.
  int64_t sensor_utime() const { return imu.utime; }

  // Motor mode on every leg (waits up to kStartTimeoutMs for the replies).
  void start_legs() {
    const auto ok = legs->start(watch_s, kStartTimeoutMs);
    std::string missing;
    for (int l = 0; l < kLegs; ++l)
      if (!ok[l]) missing += std::string(" ") + hw::leg_name(l) + "(" + legs->address(l) + ")";
    if (!missing.empty())
      std::fprintf(stderr, "%s: no motor-mode reply from leg%s; waiting for it\n", kProgram, missing.c_str());
    legs_started = true;
  }

  void tick(double t) {
    t_now = t;
    if (opt.lockstep) watch_s = t;
    if (!legs_started) start_legs();
    legs->collect(watch_s, opt.lockstep ? kLockstepReplyWaitS : 0.0);
    LegsInput li;
    li.joints = legs->joint_data();
    for (int l = 0; l < kLegs; ++l) {
      li.silent_s[l] = legs->silent_s(l, watch_s);
      li.ever_answered[l] = legs->ever_answered(l);
    }
    const double imu_age = opt.lockstep ? 0.0 : watch_s - imu_watch_s;
    core->tick(t, now_wall_s(), imu, imu.have ? imu_age : 0.0, li, &cmd);
    legs->send(cmd, watch_s);
    if (const char* ev = core->take_new_event()) std::fprintf(stderr, "%s: %s\n", kProgram, ev);

    const control::ControllerTelemetry& tel = core->telemetry();
    if (core->started()) acc.add_tick(t, tel);
    publish_outputs(t, tel);
  }

  void publish_outputs(double t, const control::ControllerTelemetry& tel) {
    if (!core->started()) return;
    if (next_estimate_t < 0.0 || t + 1e-9 >= next_estimate_t) {
      const control::LocomotionController& c = core->controller();
      fill_state_estimate(c.estimate(), sensor_utime(), &est_msg);
      lcm->publish("STATE_ESTIMATE", &est_msg);
      fill_contact_estimate(c.estimate(), c.gait_scheduler(), tel, sensor_utime(), &contact_msg);
      lcm->publish("CONTACT_ESTIMATE", &contact_msg);
      const double period = 1.0 / opt.estimate_rate_hz;
      next_estimate_t = (next_estimate_t < 0.0 || t - next_estimate_t > period) ? t + period : next_estimate_t + period;
    }
    if (tel.plan && tel.plan->id != last_plan_id) {
      last_plan_id = tel.plan->id;
      const int64_t utime = sensor_utime() - static_cast<int64_t>(std::llround((t - tel.plan->t_request) * 1e6));
      fill_rpc_plan(*tel.plan, utime, &plan_msg);
      lcm->publish("RPC_PLAN", &plan_msg);
      acc.add_plan(tel.plan->solve_time_s * 1e3);
    }
  }

  void publish_status(const LoopTiming& timing) {
    StatusInputs in;
    in.utime = apps::wall_utime_us();
    in.loop = timing;
    in.rpc_failures = static_cast<int64_t>(scheduler->stats().failures);
    const CanLegsStats cs = legs->stats();
    in.can_timeouts = static_cast<int64_t>(cs.timeouts);
    for (int l = 0; l < kLegs; ++l) in.leg_ok[l] = legs->answering(l);
    in.bad_messages = imu_sub->counters().bad_total() + op_sub->counters().bad_total();
    in.operator_messages = static_cast<int64_t>(core->operator_link().stats().messages);
    in.operator_seq_gaps = static_cast<int64_t>(core->operator_link().stats().seq_gaps);
    if (!core->started()) {
      std::string waiting = imu.have ? "" : " IMU";
      for (int l = 0; l < kLegs; ++l)
        if (!legs->ever_answered(l)) waiting += std::string(" ") + hw::leg_name(l);
      in.message = "waiting for" + waiting;
    } else {
      in.message = core->event().empty() ? core->telemetry().message : core->event();
    }
    acc.build(core->telemetry(), in, &status_msg);
    lcm->publish("CONTROLLER_STATUS", &status_msg);
  }

  void drain_lcm() {
    for (int i = 0; i < kMaxMessagesPerTick && lcm->handleTimeout(0) > 0; ++i) {
    }
  }

  void shut_down() {
    // Damping for a few ticks, then motor mode off: the boards hold zero torque.
    hw::JointCommands12 damp;
    damp.kd.fill(core->controller().config().damping_kd);
    for (int i = 0; i < 3; ++i) {
      legs->send(damp, watch_s);
      legs->collect(watch_s, 0.001);
    }
    legs->stop(watch_s, 10);
  }
};

ControllerNode::ControllerNode(const NodeOptions& opt) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.opt = opt;
  if (!(opt.rate_hz > 0.0) || !(opt.estimate_rate_hz > 0.0) || !(opt.status_rate_hz > 0.0))
    throw std::runtime_error("rates must be positive");
  control::ControllerConfig ccfg;
  rpc::RpcConfig rcfg;
  HeuristicParams hp;
  try {
    I.model = load_robot_model(config::find_data_file("robots", opt.robot_file));
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("--robot: ") + e.what());
  }
  const std::string cfile = controller_file_for(opt, I.model);
  try {
    ccfg = control::load_controller_config(cfile);
    rcfg = rpc::load_rpc_config(ccfg.rpc_config);
    hp = load_heuristic_params(ccfg.heuristics);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("--controller ") + cfile + ": " + e.what());
  }
  if (opt.core.leg_silent_s > 0.05) throw std::runtime_error("--leg-silent-ms must be at most 50");
  I.legs = std::make_unique<CanLegs>(I.model, opt.can, opt.actuators, opt.mem_hub);

  // Placement (docs/multiprocess.md, "Real time on two cores").  A thread inherits the scheduling policy and the CPU
  // mask of the thread that creates it: this thread takes the solver's, creates the solver thread, then
  // takes the loop's before LCM starts its receive thread (which thereby runs like the loop).
  std::string solver_note;
  if (opt.rt_priority > 0 && opt.solver_priority > 0) {
    solver_note = apps::try_realtime(opt.solver_priority, false).note;
  } else {
    solver_note = apps::set_normal_priority();
    if (opt.solver_priority > 0) solver_note += " (--solver-priority needs --rt-priority)";
  }
  solver_note += ", " + apps::pin_thread(opt.solver_cpus);
  std::unique_ptr<control::RpcScheduler> sched;
  if (opt.lockstep) {
    // Solve times on the solver thread's CPU clock: a loaded host slows the simulation, not the plans.
    sched = std::make_unique<SimClockRpcScheduler>(
        control::make_rpc_solver(I.model, rcfg, hp, true, 1.0, /*simulated_time=*/true, opt.rpc_latency_s),
        rcfg.max_solve_time_s, kLockstepSolverWaitS, nullptr, opt.rpc_latency_s);
  } else {
    sched = std::make_unique<control::ThreadedRpcScheduler>(control::make_rpc_solver(I.model, rcfg, hp, true));
  }
  I.scheduler = sched.get();
  I.core = std::make_unique<ControlCore>(I.model, ccfg, rcfg, std::move(sched), opt.core);

  if (opt.rt_priority > 0) {
    I.rt = apps::try_realtime(opt.rt_priority, true);
  } else {
    I.rt.note = "SCHED_FIFO not asked for (--rt-priority 0)";
  }
  I.rt.note += ", " + apps::pin_thread(opt.loop_cpus);

  I.lcm = std::make_unique<lcm::LCM>(opt.lcm_url);
  if (!I.lcm->good()) throw std::runtime_error("--lcm-url " + opt.lcm_url + ": LCM could not be opened");
  I.imu_sub = std::make_unique<apps::ValidatedSubscription<imu_t>>(
      *I.lcm, "SIM_IMU", [&I](const imu_t& m) { I.on_imu(m); }, &I.log);
  I.op_sub = std::make_unique<apps::ValidatedSubscription<operator_command_t>>(
      *I.lcm, "OPERATOR_CMD", [&I](const operator_command_t& m) { I.core->on_operator(m, now_wall_s(), I.t_now); }, &I.log);

  std::fprintf(stderr, "%s: control loop: %s\n", kProgram, I.rt.note.c_str());
  std::fprintf(stderr, "%s: RPC solver thread: %s\n", kProgram, solver_note.c_str());
  if (!I.rt.fifo && !opt.lockstep)
    std::fprintf(stderr, "%s: note: the %.0f Hz loop runs at normal priority; on a loaded machine it will miss "
                         "deadlines (see CONTROLLER_STATUS), --lockstep does not depend on it\n",
                 kProgram, opt.rate_hz);
}

ControllerNode::~ControllerNode() = default;

std::string ControllerNode::describe() const {
  const Impl& I = *impl_;
  char head[160];
  std::snprintf(head, sizeof head, "%s %s %.0f Hz, %s, robot %s, legs", kProgram,
                I.opt.lockstep ? "lockstep (one tick per SIM_IMU sample)" : "realtime", I.opt.rate_hz,
                I.rt.fifo ? "SCHED_FIFO" : "normal priority", I.model.name.c_str());
  std::string s = head;
  for (int l = 0; l < kLegs; ++l) s += std::string(" ") + hw::leg_name(l) + "=" + I.legs->address(l);
  return s + ", lcm " + I.opt.lcm_url;
}

int ControllerNode::run(int stop_fd) {
  Impl& I = *impl_;
  const int64_t status_period_ns = static_cast<int64_t>(1e9 / I.opt.status_rate_hz);
  int64_t next_status_ns = apps::monotonic_ns() + status_period_ns;
  double t_first = -1.0;
  auto duration_over = [&](double t) {
    if (t_first < 0.0) t_first = t;
    return I.opt.duration_s > 0.0 && t - t_first >= I.opt.duration_s;
  };

  if (!I.opt.lockstep) {
    I.start_legs();  // before the loop's first deadline: waiting for the replies is not a tick's work
    apps::PeriodicLoop loop(static_cast<int64_t>(1e9 / I.opt.rate_hz));
    int64_t t0_ns = -1;
    while (!fd_readable(stop_fd)) {
      loop.wait_next();
      if (t0_ns < 0) t0_ns = loop.current_deadline_ns();
      I.watch_s = static_cast<double>(loop.running_ns()) * 1e-9;  // before the drain: IMU samples are stamped on it
      I.drain_lcm();
      const double t = (apps::monotonic_ns() - t0_ns) * 1e-9;
      I.tick(t);
      if (duration_over(t)) break;
      if (apps::monotonic_ns() >= next_status_ns) {
        const apps::LoopIntervalStats s = loop.take_interval_stats();
        LoopTiming timing;
        timing.period_us_mean = s.period_us_mean;
        timing.jitter_us_max = s.jitter_us_max;
        timing.deadline_misses_total = loop.deadline_misses_total();
        I.publish_status(timing);
        next_status_ns += status_period_ns;
        if (next_status_ns < apps::monotonic_ns()) next_status_ns = apps::monotonic_ns() + status_period_ns;
      }
    }
    Impl::RunTiming& rt = I.run_timing;
    rt.ticks = loop.ticks_total();
    rt.deadline_misses = loop.deadline_misses_total();
    rt.ticks_skipped = loop.ticks_skipped_total();
    rt.lateness = true;
    rt.lateness_us_p50 = loop.lateness().quantile_us(0.5);
    rt.lateness_us_p99 = loop.lateness().quantile_us(0.99);
    rt.lateness_us_max = loop.lateness().max_us();
    std::fprintf(stderr,
                 "%s: stopping after %ld ticks, %ld deadline misses, %ld ticks skipped; lateness p50 %.0f us, "
                 "p99 %.0f us, max %.0f us\n",
                 kProgram, rt.ticks, rt.deadline_misses, rt.ticks_skipped, rt.lateness_us_p50, rt.lateness_us_p99,
                 rt.lateness_us_max);
  } else {
    TickTimer timer(1.0 / I.opt.rate_hz);
    int64_t last_utime = -1;
    long ticks = 0;
    for (;;) {
      pollfd fds[2] = {{I.lcm->getFileno(), POLLIN, 0}, {stop_fd, POLLIN, 0}};
      const int64_t to_status_ms = std::max<int64_t>(0, (next_status_ns - apps::monotonic_ns()) / 1000000);
      const int n = poll(fds, stop_fd >= 0 ? 2 : 1, static_cast<int>(std::min<int64_t>(to_status_ms + 1, 100)));
      if (n > 0 && stop_fd >= 0 && (fds[1].revents & POLLIN)) break;
      // Everything waiting, then one tick on the newest sample (samples queued while this process was
      // starting or descheduled are not replayed).
      if (n > 0 && (fds[0].revents & POLLIN)) I.drain_lcm();
      if (I.imu_new && I.imu.utime > last_utime) {
        I.imu_new = false;
        last_utime = I.imu.utime;
        const int64_t start_ns = apps::monotonic_ns();
        timer.tick_started(start_ns);
        I.tick(static_cast<double>(I.imu.utime) * 1e-6);
        timer.tick_done(apps::monotonic_ns());
        ++ticks;
        if (duration_over(I.t_now)) break;
      }
      if (apps::monotonic_ns() >= next_status_ns) {
        I.publish_status(timer.take());
        next_status_ns = apps::monotonic_ns() + status_period_ns;
      }
    }
    I.run_timing.ticks = ticks;
    I.run_timing.deadline_misses = timer.misses_total();
    std::fprintf(stderr, "%s: stopping after %ld lockstep ticks\n", kProgram, ticks);
  }
  I.shut_down();
  const control::RpcSchedulerStats rs = I.scheduler->stats();
  std::fprintf(stderr, "%s: RPC %llu requests, %llu plans applied, %llu failed or over the time limit\n", kProgram,
               static_cast<unsigned long long>(rs.requests), static_cast<unsigned long long>(rs.solves),
               static_cast<unsigned long long>(rs.failures));
  const auto& ls = I.core->operator_link().stats();
  std::fprintf(stderr,
               "%s: operator messages %llu (seq gaps %llu, restarts %llu, heartbeat losses %llu), bad LCM messages "
               "%ld (SIM_IMU %ld, OPERATOR_CMD %ld), CAN timeouts %llu, non-finite outputs replaced %llu\n",
               kProgram, static_cast<unsigned long long>(ls.messages), static_cast<unsigned long long>(ls.seq_gaps),
               static_cast<unsigned long long>(ls.seq_restarts), static_cast<unsigned long long>(ls.heartbeat_losses),
               I.imu_sub->counters().bad_total() + I.op_sub->counters().bad_total(), I.imu_sub->counters().bad_total(),
               I.op_sub->counters().bad_total(), static_cast<unsigned long long>(I.legs->stats().timeouts),
               static_cast<unsigned long long>(I.core->nonfinite_outputs()));
  return 0;
}

std::string ControllerNode::stats_json() const {
  const Impl& I = *impl_;
  const Impl::RunTiming& t = I.run_timing;
  const control::RpcSchedulerStats rs = I.scheduler->stats();
  auto us = [&t](double v) {
    if (!t.lateness) return std::string("null");
    char b[32];
    std::snprintf(b, sizeof b, "%.1f", v);
    return std::string(b);
  };
  const std::string p50 = us(t.lateness_us_p50), p99 = us(t.lateness_us_p99), mx = us(t.lateness_us_max);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"mode\": \"%s\", \"ticks\": %ld, \"deadline_misses\": %ld, \"ticks_skipped\": %ld, "
                "\"lateness_us_p50\": %s, \"lateness_us_p99\": %s, \"lateness_us_max\": %s, \"loop_fifo\": %s, "
                "\"rpc_requests\": %llu, \"rpc_plans\": %llu, \"rpc_failures\": %llu}",
                I.opt.lockstep ? "lockstep" : "realtime", t.ticks, t.deadline_misses, t.ticks_skipped, p50.c_str(),
                p99.c_str(), mx.c_str(), I.rt.fifo ? "true" : "false", static_cast<unsigned long long>(rs.requests),
                static_cast<unsigned long long>(rs.solves), static_cast<unsigned long long>(rs.failures));
  return buf;
}

}  // namespace cheetah::ctrl_app
