// Frames through the CAN transports, side by side in one run (make bench): one leg's control tick (three
// command frames from the host-side driver, one board step, three replies back) over the in-memory bus
// and over the UDP-multicast fallback bus, in alternating rounds; and the whole four-leg actuator path of
// cheetah-run against the ideal actuators.  Prints one JSON line per comparison with the ratio.
#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "apps/hw_bridge/actuator_path.h"
#include "apps/hw_bridge/leg_can_driver.h"
#include "model/robot_model.h"

extern "C" {
#include "legboard/legboard.h"
}

namespace {

using Clock = std::chrono::steady_clock;

struct Leg {
  can_mem_hub* hub = nullptr;
  can_transport *board_bus = nullptr, *host_bus = nullptr;
  legboard* board = nullptr;
  std::unique_ptr<cheetah::hw::LegCanDriver> host;
  bool wait_for_frames = false;  // UDP: frames may still be in the kernel when the board looks

  explicit Leg(const std::string& address) {
    can_transport_options o;
    can_transport_options_default(&o);
    if (address.rfind("mem:", 0) == 0) o.mem_hub = hub = can_mem_hub_create(1, 2, 64);
    wait_for_frames = address.rfind("udp:", 0) == 0;
    can_transport_options bo = o;
    for (int j = 0; j < 3; ++j) bo.filter_ids[j] = static_cast<uint32_t>(MC_ID_ABAD + j);
    bo.num_filter_ids = 3;
    o.filter_ids[0] = MC_ID_MASTER;
    o.num_filter_ids = 1;
    char err[256];
    if (can_transport_open(address.c_str(), &bo, &board_bus, err, sizeof err) != 0 ||
        can_transport_open(address.c_str(), &o, &host_bus, err, sizeof err) != 0) {
      std::fprintf(stderr, "bench_can_transport: %s\n", err);
      std::exit(1);
    }
    legboard_params p;
    legboard_params_default(&p);
    if (legboard_create(&p, board_bus, &board, err, sizeof err) != 0) {
      std::fprintf(stderr, "bench_can_transport: %s\n", err);
      std::exit(1);
    }
    host = std::make_unique<cheetah::hw::LegCanDriver>(host_bus, cheetah::hw::LegCanConfig{});
    host->enter_motor_mode(0.0, 0);
    board_step(0.001);
    host->receive(0.0, 100);
  }
  ~Leg() {
    host.reset();
    legboard_destroy(board);
    can_transport_close(board_bus);
    can_transport_close(host_bus);
    can_mem_hub_destroy(hub);
  }
  void board_step(double dt) {
    if (wait_for_frames) {
      pollfd p{can_transport_fd(board_bus), POLLIN, 0};
      poll(&p, 1, 100);
    }
    legboard_step(board, dt);
  }
  // One control tick; returns the replies received (3 when nothing was lost).
  int tick(int k) {
    cheetah::hw::LegCommand cmd;
    for (int j = 0; j < 3; ++j) cmd[j] = {0.1 * j, 0.0, 20.0, 0.5, 0.01 * (k % 100)};
    const double t = k * 0.001;
    host->send_command(cmd, t);
    board_step(0.001);
    return host->receive(t, 100);
  }
};

double cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

// Ticks per second (wall clock) of `leg` over `n` ticks; adds the CPU time spent; counts lost replies.
double rate(Leg& leg, int n, int* k, long* lost, double* cpu) {
  const auto t0 = Clock::now();
  const double c0 = cpu_s();
  for (int i = 0; i < n; ++i, ++*k) *lost += 3 - leg.tick(*k);
  *cpu += cpu_s() - c0;
  return n / std::chrono::duration<double>(Clock::now() - t0).count();
}

void transports() {
  Leg mem("mem:bench");
  const std::string udp_addr = "udp:bench@" + std::to_string(21000 + getpid() % 8000);
  Leg udp(udp_addr.c_str());
  constexpr int kRounds = 6, kTicks = 3000;
  double mem_s = 0, udp_s = 0, mem_cpu = 0, udp_cpu = 0;
  int km = 0, ku = 0;
  long lost_m = 0, lost_u = 0;
  rate(mem, 300, &km, &lost_m, &mem_cpu);  // warm-up
  rate(udp, 300, &ku, &lost_u, &udp_cpu);
  lost_m = lost_u = 0;
  mem_cpu = udp_cpu = 0;
  for (int r = 0; r < kRounds; ++r) {  // alternating rounds: both see the same machine load
    mem_s += kTicks / rate(mem, kTicks, &km, &lost_m, &mem_cpu);
    udp_s += kTicks / rate(udp, kTicks, &ku, &lost_u, &udp_cpu);
  }
  const double n = static_cast<double>(kRounds) * kTicks;
  const double mem_tps = n / mem_s, udp_tps = n / udp_s;
  std::printf("{\"bench\": \"can_leg_tick\", \"what\": \"3 commands + board step + 3 replies\", \"ticks\": %.0f, "
              "\"mem_ticks_per_s\": %.0f, \"udp_ticks_per_s\": %.0f, \"mem_frames_per_s\": %.0f, \"udp_frames_per_s\": %.0f, "
              "\"udp_us_per_tick\": %.2f, \"mem_us_per_tick\": %.2f, \"mem_over_udp\": %.1f, \"udp_cpu_us_per_tick\": %.2f, "
              "\"mem_cpu_us_per_tick\": %.2f, \"lost_replies_mem\": %ld, \"lost_replies_udp\": %ld}\n",
              n, mem_tps, udp_tps, 6 * mem_tps, 6 * udp_tps, 1e6 / udp_tps, 1e6 / mem_tps, mem_tps / udp_tps,
              udp_cpu / n * 1e6, mem_cpu / n * 1e6, lost_m, lost_u);
}

void actuator_path() {
  const cheetah::RobotModel model = cheetah::load_robot_model("config/robots/mini_cheetah.yaml");
  double us[2] = {0, 0};
  std::unique_ptr<cheetah::hw::ActuatorPath> path[2];
  for (int ideal = 0; ideal < 2; ++ideal) {
    cheetah::hw::ActuatorPathOptions o;
    o.ideal = ideal;
    path[ideal] = std::make_unique<cheetah::hw::ActuatorPath>(model, o);
    path[ideal]->start(0.0);
  }
  std::array<double, 12> q{}, qd{}, tau{};
  cheetah::hw::JointCommands12 cmd;
  for (int i = 0; i < 12; ++i) {
    q[i] = model.legs[i / 3].q_stand[i % 3];
    cmd.q_des[i] = q[i];
    cmd.kp[i] = 30.0;
    cmd.kd[i] = 1.0;
  }
  constexpr int kRounds = 6, kTicks = 5000;
  int k = 0;
  for (int r = 0; r < kRounds; ++r)
    for (int ideal = 0; ideal < 2; ++ideal) {
      const auto t0 = Clock::now();
      for (int i = 0; i < kTicks; ++i, ++k) {
        cmd.tau_ff[i % 12] = 0.001 * (k % 50);
        path[ideal]->command(cmd, k * 0.001);
        path[ideal]->actuate(q, qd, 0.001, &tau);
      }
      us[ideal] += std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    }
  const double n = static_cast<double>(kRounds) * kTicks;
  std::printf("{\"bench\": \"actuator_path_tick\", \"what\": \"4 legs: 12 commands, 4 board steps, 12 replies\", "
              "\"ticks\": %.0f, \"board_us_per_tick\": %.2f, \"ideal_us_per_tick\": %.3f, \"board_over_ideal\": %.1f, "
              "\"board_share_of_1ms_tick\": %.4f}\n",
              n, us[0] / n, us[1] / n, us[0] / us[1], us[0] / n / 1000.0);
}

}  // namespace

int main() {
  transports();
  actuator_path();
  return 0;
}
