#include "sim_ode/sim_process.h"

#include <lcm/lcm-cpp.hpp>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>

#include "apps/common/lateness_histogram.h"
#include "apps/common/validated_subscription.h"

#include "cheetah/imu_t.hpp"
#include "cheetah/motor_state_t.hpp"
#include "cheetah/motor_torque_t.hpp"
#include "cheetah/sim_control_t.hpp"
#include "cheetah/sim_truth_t.hpp"

namespace cheetah {
namespace sim {
namespace {

const char* const kLegNames[4] = {"FR", "FL", "BR", "BL"};
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
// Realtime: messages handled at most per step once the step is due (a flood cannot stall the physics).
constexpr int kMaxMessagesWhenDue = 100;

}  // namespace

struct SimProcess::Impl {
  Simulator& sim;
  ProcessOptions opt;
  ProcessStats stats;
  lcm::LCM lcm;                      // the robot's bus: SIM_IMU, SIM_TRUTH, SIM_CONTROL
  std::unique_ptr<lcm::LCM> plant_own;  // the motors' link when it has its own URL
  lcm::LCM* plant = &lcm;               // SIM_LEG_<leg>, LEG_TORQUE_<leg>
  std::string leg_state_channel[4], leg_torque_channel[4];
  double tau[12] = {0};
  bool answered[4] = {false, false, false, false};
  bool ever_answered[4] = {false, false, false, false};
  bool paused = false, quit = false, reset_requested = false;
  int64_t truth_every = 10;
  apps::LatenessHistogram lateness;  // realtime: each step's start after its time on the pacing grid
  // Every message is decoded and checked by apps/common's validated subscription (the one decode-and-validate
  // path of the processes); what it refuses is counted there, what the handlers refuse in own_malformed.
  std::unique_ptr<apps::ValidatedSubscription<motor_torque_t>> torque_sub[4];
  std::unique_ptr<apps::ValidatedSubscription<sim_control_t>> control_sub;
  int64_t own_malformed = 0;
  Clock::time_point rtf_wall0 = Clock::now();
  double rtf_sim0 = 0.0;

  Impl(Simulator& s, const ProcessOptions& o) : sim(s), opt(o), lcm(o.lcm_url) {
    if (!lcm.good()) throw SimError("cannot start LCM on '" + o.lcm_url + "'");
    if (!o.plant_url.empty() && o.plant_url != o.lcm_url) {
      plant_own = std::make_unique<lcm::LCM>(o.plant_url);
      if (!plant_own->good()) throw SimError("cannot start LCM on '" + o.plant_url + "' (--plant-url)");
      plant = plant_own.get();
    }
    for (int l = 0; l < 4; ++l) {
      leg_state_channel[l] = std::string("SIM_LEG_") + kLegNames[l];
      leg_torque_channel[l] = std::string("LEG_TORQUE_") + kLegNames[l];
      torque_sub[l] = std::make_unique<apps::ValidatedSubscription<motor_torque_t>>(
          *plant, leg_torque_channel[l], [this, l](const motor_torque_t& m) { on_torque(l, m); });
    }
    control_sub = std::make_unique<apps::ValidatedSubscription<sim_control_t>>(
        lcm, "SIM_CONTROL", [this](const sim_control_t& c) { on_control(c); });
    truth_every = std::max<int64_t>(1, std::llround(1.0 / (opt.truth_rate_hz * sim.dt_s())));
  }

  // Messages refused: by the subscriptions (undecodable, non-finite, out of range) and by the handlers.
  int64_t malformed_total() const {
    int64_t n = own_malformed + control_sub->counters().bad_total();
    for (const auto& sub : torque_sub) n += sub->counters().bad_total();
    return n;
  }

  void on_torque(int leg, const motor_torque_t& m) {
    if (opt.lockstep && m.step != sim.step_count()) {
      ++stats.stale;
      return;
    }
    for (int j = 0; j < 3; ++j) {
      const double lim = sim.model().legs[leg].tau_max[j];
      if (std::abs(m.tau[j]) > lim) ++stats.clamped;
      tau[3 * leg + j] = std::max(-lim, std::min(lim, m.tau[j]));
    }
    answered[leg] = true;
    ever_answered[leg] = true;
  }

  void on_control(const sim_control_t& c) {
    switch (c.command) {
      case sim_control_t::CMD_PAUSE: paused = true; break;
      case sim_control_t::CMD_RESUME: paused = false; break;
      case sim_control_t::CMD_RESET: reset_requested = true; break;
      case sim_control_t::CMD_QUIT: quit = true; break;
      case sim_control_t::CMD_PUSH: {
        const Eigen::Vector3d J(c.impulse_W[0], c.impulse_W[1], c.impulse_W[2]);
        const Eigen::Vector3d p(c.point_B[0], c.point_B[1], c.point_B[2]);
        if (J.norm() > 1e3 || p.norm() > 2.0) {
          ++own_malformed;
          return;
        }
        try {
          sim.apply_trunk_impulse(J, p);
        } catch (const SimError& e) {
          std::fprintf(stderr, "cheetah-sim: push ignored: %s\n", e.what());
        }
        break;
      }
      default: ++own_malformed;
    }
  }

  // The descriptors to wait on: the bus, the plant link when it has its own URL, then stop_fd (if any).
  int poll_set(pollfd* fds, int stop_fd) {
    int n = 0;
    fds[n++] = {lcm.getFileno(), POLLIN, 0};
    if (plant_own) fds[n++] = {plant_own->getFileno(), POLLIN, 0};
    if (stop_fd >= 0) fds[n++] = {stop_fd, POLLIN, 0};
    return n;
  }
  // Handles one message on each descriptor of poll_set() that is readable; true when any was.
  bool handle_ready(const pollfd* fds) {
    bool any = false;
    if (fds[0].revents & POLLIN) any = lcm.handle() == 0 || any;
    if (plant_own && (fds[1].revents & POLLIN)) any = plant_own->handle() == 0 || any;
    return any;
  }

  // Handles LCM traffic until `timeout_s` passes or `done()` holds; false when stop_fd fired.
  template <class Done>
  bool serve(double timeout_s, int stop_fd, Done done) {
    const Clock::time_point t0 = Clock::now();
    for (;;) {
      if (done() || quit) return true;
      const double left = timeout_s - seconds_since(t0);
      if (left <= 0) return true;
      pollfd fds[3];
      const int nfds = poll_set(fds, stop_fd);
      const int n = poll(fds, nfds, static_cast<int>(std::ceil(left * 1000.0)));
      if (n < 0) continue;  // EINTR
      if (stop_fd >= 0 && (fds[nfds - 1].revents & POLLIN)) return false;
      handle_ready(fds);
    }
  }

  // Realtime: sleeps until `due` (an absolute clock_nanosleep: the step starts on time, not on the next
  // millisecond), then handles what arrived meanwhile, at most kMaxMessagesWhenDue messages.  Torques are
  // only read when a step starts, so waking for each of the 8 or so messages of a millisecond as it
  // arrives (as this loop once did) bought nothing and cost most of the process's CPU on a virtual machine.
  // False when stop_fd fired.
  bool serve_until(Clock::time_point due, int stop_fd) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(due.time_since_epoch()).count();
    const timespec at{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {
    }
    for (int handled = 0; handled < kMaxMessagesWhenDue && !quit;) {
      pollfd fds[3];
      const int nfds = poll_set(fds, stop_fd);
      const int n = poll(fds, nfds, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n > 0 && stop_fd >= 0 && (fds[nfds - 1].revents & POLLIN)) return false;
      if (n <= 0 || !handle_ready(fds)) break;
      ++handled;
    }
    return true;
  }

  void publish_state() {
    const Sensors& s = sim.sensors();
    const int64_t utime = std::llround(s.time_s * 1e6);
    imu_t imu;
    imu.utime = utime;
    for (int i = 0; i < 3; ++i) {
      imu.accel_B[i] = s.accel_B[i];
      imu.gyro_B[i] = s.gyro_B[i];
    }
    for (int i = 0; i < 4; ++i) imu.quat_WB[i] = s.quat_WB[i];
    lcm.publish("SIM_IMU", &imu);
    for (int l = 0; l < 4; ++l) {
      motor_state_t m;
      m.utime = utime;
      m.step = s.step;
      for (int j = 0; j < 3; ++j) {
        m.q[j] = s.q[3 * l + j];
        m.qd[j] = s.qd[3 * l + j];
      }
      plant->publish(leg_state_channel[l], &m);
    }
    if (s.step % truth_every == 0) publish_truth(utime);
  }

  void publish_truth(int64_t utime) {
    const Truth& t = sim.truth();
    const double wall = seconds_since(rtf_wall0);
    if (wall > 0.2) {
      stats.real_time_factor = (t.time_s - rtf_sim0) / wall;
      rtf_wall0 = Clock::now();
      rtf_sim0 = t.time_s;
    }
    sim_truth_t m;
    m.utime = utime;
    for (int i = 0; i < 3; ++i) {
      m.p_W[i] = t.p_W[i];
      m.v_W[i] = t.v_W[i];
      m.omega_B[i] = t.omega_B[i];
    }
    for (int i = 0; i < 4; ++i) m.quat_WB[i] = t.quat_WB[i];
    for (int i = 0; i < 12; ++i) {
      m.q[i] = t.q[i];
      m.qd[i] = t.qd[i];
    }
    for (int l = 0; l < 4; ++l) {
      for (int i = 0; i < 3; ++i) {
        m.p_foot_W[3 * l + i] = t.p_foot_W[l][i];
        m.f_foot_W[3 * l + i] = t.f_foot_W[l][i];
      }
      m.contact[l] = t.contact[l] ? 1 : 0;
    }
    m.step = t.step;
    m.real_time_factor = stats.real_time_factor;
    lcm.publish("SIM_TRUTH", &m);
  }

  bool all_answered() const { return answered[0] && answered[1] && answered[2] && answered[3]; }
  bool ever_all() const { return ever_answered[0] && ever_answered[1] && ever_answered[2] && ever_answered[3]; }

  int run(int stop_fd) {
    std::printf("READY cheetah-sim %s dt %g s, %s%s%s\n", opt.lockstep ? "lockstep" : "realtime", sim.dt_s(),
                opt.lcm_url.c_str(), plant_own ? ", plant " : "", plant_own ? opt.plant_url.c_str() : "");
    std::fflush(stdout);
    const double dt = sim.dt_s();
    Clock::time_point pace0 = Clock::now();
    int64_t pace_step0 = sim.step_count();
    Clock::time_point last_behind_report = Clock::now() - std::chrono::seconds(10);
    bool need_publish = true;
    while (!quit) {
      if (reset_requested) {
        sim.reset();
        reset_requested = false;
        for (bool& a : ever_answered) a = false;
        need_publish = true;
        pace0 = Clock::now();
        pace_step0 = sim.step_count();
      }
      if (paused) {
        if (!serve(0.05, stop_fd, [] { return false; })) return 0;
        pace0 = Clock::now();
        pace_step0 = sim.step_count();
        continue;
      }
      if (opt.duration_s > 0 && sim.time_s() >= opt.duration_s - 1e-9) return 0;
      if (opt.lockstep) {
        for (bool& a : answered) a = false;
        publish_state();
        if (!serve(opt.lockstep_timeout_s, stop_fd, [&] { return all_answered(); })) return 0;
        if (quit || paused || reset_requested) continue;
        if (!all_answered()) {
          if (!ever_all()) continue;  // nobody there yet: re-send step 0, do not advance
          ++stats.timeouts;
        }
      } else {
        if (need_publish) publish_state();
        // Step k is due at pace0 + (k - pace_step0 + 1) dt: an absolute grid, so waits do not drift.
        const Clock::time_point due =
            pace0 + std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>((sim.step_count() - pace_step0 + 1) * dt));
        if (!serve_until(due, stop_fd)) return 0;
        if (quit || paused || reset_requested) continue;
        const double late_s = std::chrono::duration<double>(Clock::now() - due).count();
        lateness.add(static_cast<int64_t>(late_s * 1e9));
        if (late_s > 0.005) {
          ++stats.behind;
          if (seconds_since(last_behind_report) > 1.0) {
            std::fprintf(stderr, "cheetah-sim: falling behind real time by %.1f ms (%lld late steps)\n",
                         late_s * 1e3, static_cast<long long>(stats.behind));
            last_behind_report = Clock::now();
          }
          if (late_s > 0.1) {  // do not try to catch up a long stall: this step starts a new grid
            pace0 = Clock::now() - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
            pace_step0 = sim.step_count();
          }
        }
      }
      const StepStatus st = sim.step(tau);
      if (st == StepStatus::kDiverged) {
        std::fprintf(stderr, "cheetah-sim: physics %s; stopping\n", sim.last_error().c_str());
        return 4;
      }
      ++stats.steps;
      need_publish = true;
      if (!opt.lockstep) publish_state();
      need_publish = false;
    }
    return 0;
  }
};

SimProcess::SimProcess(Simulator& sim, const ProcessOptions& options)
    : impl_(std::make_unique<Impl>(sim, options)) {}
SimProcess::~SimProcess() = default;
int SimProcess::run(int stop_fd) { return impl_->run(stop_fd); }
const ProcessStats& SimProcess::stats() const {
  impl_->stats.malformed = impl_->malformed_total();
  return impl_->stats;
}

std::string SimProcess::stats_json() const {
  const ProcessStats& s = stats();
  const apps::LatenessHistogram& h = impl_->lateness;
  char lateness[160] = "\"lateness_us_p50\": null, \"lateness_us_p99\": null, \"lateness_us_max\": null";
  if (!impl_->opt.lockstep)
    std::snprintf(lateness, sizeof lateness, "\"lateness_us_p50\": %.1f, \"lateness_us_p99\": %.1f, \"lateness_us_max\": %.1f",
                  h.quantile_us(0.5), h.quantile_us(0.99), h.max_us());
  char buf[600];
  std::snprintf(buf, sizeof buf,
                "{\"mode\": \"%s\", \"steps\": %lld, \"timeouts\": %lld, \"malformed\": %lld, \"stale\": %lld, "
                "\"behind\": %lld, \"clamped\": %lld, \"real_time_factor\": %.2f, \"sim_time_s\": %.4f, %s}",
                impl_->opt.lockstep ? "lockstep" : "realtime", static_cast<long long>(s.steps),
                static_cast<long long>(s.timeouts), static_cast<long long>(s.malformed),
                static_cast<long long>(s.stale), static_cast<long long>(s.behind), static_cast<long long>(s.clamped),
                s.real_time_factor, impl_->sim.time_s(), lateness);
  return buf;
}

}  // namespace sim
}  // namespace cheetah
