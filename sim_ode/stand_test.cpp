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
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(t.quat_WB[0], t.quat_WB[1], t.quat_WB[2], t.quat_WB[3]).normalized().toRotationMatrix();
    const Eigen::Vector3d origin = t.p_W - R * model.trunk.com;
    for (int l = 0; l < std::min(4, model.num_legs()); ++l) {
      const Eigen::Vector3d q(t.q[3 * l], t.q[3 * l + 1], t.q[3 * l + 2]);
      const Eigen::Vector3d fk = origin + R * foot_position_body(model.legs[l], q);
      r.max_joint_error_m = std::max(r.max_joint_error_m, (t.p_foot_W[l] - fk).norm());
    }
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
  struct Config {
    StepSolver solver;
    int iterations;
    double dt;
  };
  const Config configs[] = {{StepSolver::kDantzig, 0, dt_s},        {StepSolver::kQuickStep, 50, dt_s},
                            {StepSolver::kQuickStep, 20, dt_s},     {StepSolver::kDantzig, 0, dt_s / 2},
                            {StepSolver::kQuickStep, 50, dt_s / 2}};
  double rtf[5] = {0};
  std::ostringstream os;
  for (int c = 0; c < 5; ++c) {
    SimOptions opt;
    opt.dt_s = configs[c].dt;
    opt.solver = configs[c].solver;
    if (configs[c].iterations) opt.quickstep_iterations = configs[c].iterations;
    const StandTestResult r = run_stand_test(model, scenario, opt, duration_s);
    rtf[c] = r.cpu_real_time_factor;
    char name[40];
    if (configs[c].solver == StepSolver::kDantzig) {
      std::snprintf(name, sizeof name, "dWorldStep");
    } else {
      std::snprintf(name, sizeof name, "dWorldQuickStep-%d", configs[c].iterations);
    }
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "{\"solver\": \"%s\", \"dt_s\": %g, \"bodies\": %d, \"real_time_factor\": %.1f, "
                  "\"cpu_real_time_factor\": %.1f, \"cpu_us_per_step\": %.1f, \"trunk_height_m\": %.5f, "
                  "\"max_penetration_m\": %.6f, \"force_balance_error\": %.5f, \"max_joint_error_m\": %.2e, "
                  "\"ok\": %s}\n",
                  name, configs[c].dt, 1 + 3 * model.num_legs(), r.real_time_factor, r.cpu_real_time_factor,
                  1e6 * configs[c].dt / std::max(r.cpu_real_time_factor, 1e-9), r.trunk_height_m,
                  r.max_penetration_m, r.force_balance_error, r.max_joint_error_m, r.ok ? "true" : "false");
    os << buf;
  }
  const auto ratio = [&](int a, int b) { return rtf[a] / std::max(rtf[b], 1e-9); };
  char buf[300];
  std::snprintf(buf, sizeof buf,
                "{\"dt_s\": %g, \"cpu_rtf_quickstep50_over_step\": %.2f, \"cpu_rtf_quickstep20_over_step\": %.2f, "
                "\"dt_half_cpu_rtf_quickstep50_over_step\": %.2f, \"cpu_rtf_step_dt_over_dt_half\": %.2f}\n",
                dt_s, ratio(1, 0), ratio(2, 0), ratio(4, 3), ratio(0, 3));
  os << buf;
  return os.str();
}

}  // namespace sim
}  // namespace cheetah
