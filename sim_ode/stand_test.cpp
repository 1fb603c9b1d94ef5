#include "sim_ode/stand_test.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>

#include "sim_ode/joint_pd.h"

namespace cheetah {
namespace sim {
namespace {
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

StandTestResult run_stand_test(const RobotModel& model, const Scenario& scenario, const SimOptions& options,
                               double duration_s, uint64_t seed) {
  StandTestResult r;
  Simulator sim(model, scenario, seed, options);
  const JointPd pd(model, JointPdGains{120.0, 2.5});
  r.nominal_height_m = model.nominal_body_height;
  const std::array<double, 12> q_des = sim.stance_joint_angles(model.nominal_body_height);
  const double weight = sim.total_mass_kg() * std::abs(scenario.gravity_W.z());
  const std::array<double, 12> ff = pd.gravity_feedforward(q_des, weight);
  const double ground = sim.terrain_height(sim.truth().p_W.x(), sim.truth().p_W.y());
  const int steps = static_cast<int>(std::lround(duration_s / sim.dt_s()));
  double tau[12];
  double height_sum = 0.0, balance_sum = 0.0;
  int samples = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_s();
  for (int k = 0; k < steps; ++k) {
    pd.compute(sim.sensors().q, sim.sensors().qd, q_des, ff.data(), tau);
    if (sim.step(tau) != StepStatus::kOk) {
      r.error = sim.last_error();
      return r;
    }
    const Truth& t = sim.truth();
    r.max_penetration_m = std::max(r.max_penetration_m, t.max_penetration_m);
    if (k >= steps / 2) {
      double fz = 0.0;
      for (const auto& f : t.f_foot_W) fz += f.z();
      height_sum += t.p_W.z() - ground;
      balance_sum += std::abs(fz - weight) / weight;
      ++samples;
    }
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.real_time_factor = steps * sim.dt_s() / std::max(r.wall_s, 1e-9);
  r.cpu_real_time_factor = steps * sim.dt_s() / std::max(thread_cpu_s() - cpu0, 1e-9);
  r.trunk_height_m = samples ? height_sum / samples : 0.0;
  r.force_balance_error = samples ? balance_sum / samples : 0.0;
  r.ok = true;
  return r;
}

std::string stand_test_json(const StandTestResult& r) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"trunk_height_m\": %.5f, \"max_penetration_m\": %.6f, \"real_time_factor\": %.1f, "
                "\"cpu_real_time_factor\": %.1f, \"nominal_height_m\": %.4f, \"force_balance_error\": %.5f, \"ok\": %s}",
                r.trunk_height_m, r.max_penetration_m, r.real_time_factor, r.cpu_real_time_factor, r.nominal_height_m,
                r.force_balance_error, r.ok ? "true" : "false");
  return buf;
}

std::string run_solver_bench(const RobotModel& model, const Scenario& scenario, double dt_s, double duration_s) {
  std::ostringstream os;
  double rtf[2][2] = {{0, 0}, {0, 0}};
  const double dts[2] = {dt_s, dt_s / 2};
  for (int d = 0; d < 2; ++d) {
    for (int s = 0; s < 2; ++s) {
      SimOptions opt;
      opt.dt_s = dts[d];
      opt.solver = s == 0 ? StepSolver::kDantzig : StepSolver::kQuickStep;
      const StandTestResult r = run_stand_test(model, scenario, opt, duration_s);
      rtf[d][s] = r.cpu_real_time_factor;
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "{\"solver\": \"%s\", \"dt_s\": %g, \"bodies\": %d, \"real_time_factor\": %.1f, "
                    "\"cpu_real_time_factor\": %.1f, "
                    "\"cpu_us_per_step\": %.1f, \"trunk_height_m\": %.5f, \"max_penetration_m\": %.6f, "
                    "\"force_balance_error\": %.5f, \"ok\": %s}\n",
                    s == 0 ? "dWorldStep" : "dWorldQuickStep", dts[d], 1 + 3 * model.num_legs(),
                    r.real_time_factor, r.cpu_real_time_factor, 1e6 * dts[d] / std::max(r.cpu_real_time_factor, 1e-9),
                    r.trunk_height_m,
                    r.max_penetration_m, r.force_balance_error, r.ok ? "true" : "false");
      os << buf;
    }
  }
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "{\"dt_s\": %g, \"cpu_rtf_quickstep_over_step\": %.2f, \"dt_half_cpu_rtf_quickstep_over_step\": %.2f}\n",
                dt_s, rtf[0][1] / std::max(rtf[0][0], 1e-9), rtf[1][1] / std::max(rtf[1][0], 1e-9));
  os << buf;
  return os.str();
}

}  // namespace sim
}  // namespace cheetah
