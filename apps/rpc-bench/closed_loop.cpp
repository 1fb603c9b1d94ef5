#include "closed_loop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

#include <nlohmann/json.hpp>

#include "bench_clock.h"

#include "rpc/ipopt_backend.h"
#include "rpc/segmentation.h"
#include "rpc/solver_thread.h"

namespace cheetah::rpc::bench {
namespace {

// The plan's state tau seconds after its knot 0 (linear between knots; the last knot after the horizon).
StateVec plan_state_at(const RpcPlan& p, double tau) {
  double t = 0.0;
  for (int k = 0; k < p.num_segments; ++k) {
    if (tau <= t + p.dt[k]) {
      const double a = (tau - t) / p.dt[k];
      return (1.0 - a) * p.x[k] + a * p.x[k + 1];
    }
    t += p.dt[k];
  }
  return p.x[p.num_segments];
}

Eigen::Vector3d hip_under_body_W(const RpcBuilderContext& ctx, const StateVec& x, int leg, double ground_z) {
  const double c = std::cos(x[5]), s = std::sin(x[5]);
  const Eigen::Vector3d& h = ctx.physics.hip_B[leg];
  return {x[0] + c * h.x() - s * h.y(), x[1] + s * h.x() + c * h.y(), ground_z};
}

}  // namespace

const std::vector<SequenceScenario>& sequence_scenarios() {
  static const std::vector<SequenceScenario> list = {
      {"cl_stand", "stand", 0.0, 0.0, 0.0, 0.0, 40, 0.02},
      {"cl_trot_in_place", "trot", 0.0, 0.0, 0.0, 0.0, 40, 0.02},
      {"cl_trot_1mps", "trot", 1.0, 0.0, 0.0, 0.0, 40, 0.02},
      {"cl_turn_1radps", "trot", 0.3, 0.0, 1.0, 0.0, 40, 0.02},
      {"cl_pushed_trot", "trot", 0.0, 0.0, 0.0, 1.0, 40, 0.02},
  };
  return list;
}

bool run_sequence(const RpcBuilderContext& ctx, const SequenceScenario& sc, SequenceResult* out, std::string* error) {
  const GaitDef* gait = find_gait(sc.gait);
  if (!gait) {
    *error = sc.name + ": unknown gait '" + sc.gait + "'";
    return false;
  }
  const int L = static_cast<int>(ctx.physics.hip_B.size());
  RpcThreadOptions opt;
  opt.start_thread = false;
  opt.delay_compensation = false;
  opt.max_solve_time_s = 1e3;
  RpcSolverThread thread(ctx, make_ipopt_backend(L, ctx.config), opt);

  RpcRequest r;
  r.gait = *gait;
  r.num_legs = L;
  r.x_hat[2] = 0.29;
  r.command.v_des_B = Eigen::Vector3d(sc.vx_B, sc.vy_B, 0.0);
  r.command.yaw_rate_des = sc.yaw_rate;
  r.x_hat.segment<3>(6) = Eigen::Vector3d(sc.vx_B, sc.vy_B + sc.push_vy_W, 0.0);
  r.x_hat[11] = sc.yaw_rate;
  const double phi0 = 0.05;
  for (int i = 0; i < L; ++i) r.p_foot_W[i] = hip_under_body_W(ctx, r.x_hat, i, 0.0);
  std::vector<uint8_t> was_stance(static_cast<size_t>(L), 1);
  RpcPlan plan;
  bool have_plan = false;
  std::vector<double> times, cpu_times;
  double iters = 0.0;
  *out = SequenceResult{};
  out->name = sc.name;
  for (int step = 0; step < sc.steps; ++step) {
    const double t = step * sc.step_s;
    r.t = t;
    const double phase0 = gait->is_static() ? 0.0 : phi0 + t / gait->period_s;
    const std::vector<double> ph = leg_phases(*gait, phase0 - std::floor(phase0));
    for (int i = 0; i < L; ++i) {
      r.leg_phase[i] = ph[static_cast<size_t>(i)];
      const bool st = scheduled_stance(*gait, ph[static_cast<size_t>(i)]);
      if (st && !was_stance[static_cast<size_t>(i)]) {
        // Touchdown: where the previous plan put this foot, if it had the foot down now.
        const int k = have_plan ? plan.segment_at(sc.step_s) : -1;
        r.p_foot_W[i] = k >= 0 && plan.contact[k][i] ? Eigen::Vector3d(plan.x[k].head<3>() + plan.r_W[k][i])
                                                     : hip_under_body_W(ctx, r.x_hat, i, 0.0);
        r.p_foot_W[i].z() = 0.0;
      } else if (!st) {
        r.p_foot_W[i] = hip_under_body_W(ctx, r.x_hat, i, 0.05);
      }
      was_stance[static_cast<size_t>(i)] = st;
      r.foot_in_contact[i] = st;
      r.f_applied_W[i] = have_plan ? plan.f_W[0][i] : Eigen::Vector3d::Zero();
    }
    const double c0 = thread_cpu_ms();
    const bool solved = thread.solve_blocking(r, &plan);
    cpu_times.push_back(thread_cpu_ms() - c0);
    if (!solved) {
      *error = sc.name + ": " + thread.last_error();
      return false;
    }
    have_plan = true;
    ++out->solves;
    if (!solve_usable(plan.status)) ++out->failures;
    iters += plan.iterations;
    times.push_back(plan.solve_time_s * 1e3);
    r.x_hat = plan_state_at(plan, sc.step_s);
  }
  out->mean_iterations = out->solves ? iters / out->solves : 0.0;
  out->median_ms = percentile(times, 0.5);
  out->p99_ms = percentile(times, 0.99);
  out->cpu_median_ms = percentile(cpu_times, 0.5);
  out->cpu_p99_ms = percentile(cpu_times, 0.99);
  return true;
}

std::string sequence_results_to_table(const std::vector<SequenceResult>& results, double reference_ms) {
  std::string s;
  char buf[200];
  std::snprintf(buf, sizeof buf, "%-20s %6s %6s %7s %9s %9s %9s %9s %8s\n", "closed loop", "solves", "failed", "iter",
                "med[ms]", "p99[ms]", "cpu[ms]", "cpu.p99", "cpu/ref");
  s += buf;
  for (const auto& r : results) {
    std::snprintf(buf, sizeof buf, "%-20s %6d %6d %7.2f %9.3f %9.3f %9.3f %9.3f %8.2f\n", r.name.c_str(), r.solves,
                  r.failures, r.mean_iterations, r.median_ms, r.p99_ms, r.cpu_median_ms, r.cpu_p99_ms,
                  reference_ms > 0.0 ? r.cpu_median_ms / reference_ms : 0.0);
    s += buf;
  }
  if (reference_ms > 0.0) {
    std::snprintf(buf, sizeof buf,
                  "reference workload (dense 192x192 LDL^T, CPU median, same run): %.3f ms; cpu/ref = cpu[ms] / it\n",
                  reference_ms);
    s += buf;
  }
  return s;
}

std::string sequence_results_to_json(const std::vector<SequenceResult>& results, double reference_ms) {
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (const auto& r : results) {
    nlohmann::ordered_json o;
    o["name"] = r.name;
    o["solves"] = r.solves;
    o["failures"] = r.failures;
    o["mean_iterations"] = r.mean_iterations;
    o["median_ms"] = r.median_ms;
    o["p99_ms"] = r.p99_ms;
    o["cpu_median_ms"] = r.cpu_median_ms;
    o["cpu_p99_ms"] = r.cpu_p99_ms;
    if (reference_ms > 0.0) {
      o["reference_ms"] = reference_ms;
      o["cpu_median_over_reference"] = r.cpu_median_ms / reference_ms;
    }
    all.push_back(std::move(o));
  }
  return all.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace cheetah::rpc::bench
