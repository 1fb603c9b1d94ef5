#include "bench_runner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

#include <nlohmann/json.hpp>

#include "bench_clock.h"

namespace cheetah::rpc::bench {
bool run_bench(const RpcInstance& inst, int repeats, RpcNlpSolver* solver, BenchResult* out, std::string* error) {
  out->name = inst.name;
  out->num_segments = inst.problem.num_segments();
  std::vector<double> times, warm_times, cpu_times;
  RpcSolution sol, warm;
  for (int r = 0; r < repeats; ++r) {
    const double c0 = thread_cpu_ms();
    const bool ok = solver->solve(inst.problem, nullptr, &sol);
    cpu_times.push_back(thread_cpu_ms() - c0);
    if (!ok) {
      *error = inst.name + ": " + solver->last_error();
      return false;
    }
    times.push_back(sol.solve_time_s * 1e3);
  }
  out->status = sol.status;
  out->ipopt_status = sol.ipopt_status;
  out->iterations = sol.iterations;
  out->cost = sol.cost;
  out->solution = sol;
  out->n = solver->num_variables();
  out->m = solver->num_constraints();
  out->nnz_jacobian = solver->nnz_jacobian();
  out->nnz_hessian = solver->nnz_hessian();
  out->median_ms = percentile(times, 0.5);
  out->p99_ms = percentile(times, 0.99);
  out->min_ms = *std::min_element(times.begin(), times.end());
  out->cpu_median_ms = percentile(cpu_times, 0.5);
  for (int r = 0; r < std::max(1, repeats / 2); ++r) {
    if (!solver->solve(inst.problem, &out->solution, &warm)) {
      *error = inst.name + ": " + solver->last_error();
      return false;
    }
    warm_times.push_back(warm.solve_time_s * 1e3);
  }
  out->warm_iterations = warm.iterations;
  out->warm_median_ms = percentile(warm_times, 0.5);
  return true;
}

std::string results_to_json(const std::vector<BenchResult>& results) {
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (const auto& r : results) {
    nlohmann::ordered_json o;
    o["name"] = r.name;
    o["num_segments"] = r.num_segments;
    o["n"] = r.n;
    o["m"] = r.m;
    o["nnz_jacobian"] = r.nnz_jacobian;
    o["nnz_hessian"] = r.nnz_hessian;
    // status: the library's cheetah_solve_status value (0 = success, as IPOPT's code was), its name, and
    // IPOPT's code as the detail.
    o["status"] = static_cast<int>(r.status);
    o["status_name"] = solve_status_name(r.status);
    o["ipopt_status"] = r.ipopt_status;
    o["iterations"] = r.iterations;
    o["cost"] = r.cost;  // non-finite numbers are written as null
    o["median_ms"] = r.median_ms;
    o["p99_ms"] = r.p99_ms;
    o["min_ms"] = r.min_ms;
    o["cpu_median_ms"] = r.cpu_median_ms;
    o["warm_iterations"] = r.warm_iterations;
    o["warm_median_ms"] = r.warm_median_ms;
    all.push_back(std::move(o));
  }
  return all.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string results_to_table(const std::vector<BenchResult>& results) {
  std::string s;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-20s %3s %5s %5s %6s %4s %12s %9s %9s %9s %6s %9s\n", "instance", "N", "n", "m",
                "status", "iter", "cost", "med[ms]", "p99[ms]", "cpu[ms]", "w.iter", "w.med[ms]");
  s += buf;
  for (const auto& r : results) {
    std::snprintf(buf, sizeof buf, "%-20s %3d %5d %5d %6d %4d %12.7g %9.3f %9.3f %9.3f %6d %9.3f\n", r.name.c_str(),
                  r.num_segments, r.n, r.m, static_cast<int>(r.status), r.iterations, r.cost, r.median_ms, r.p99_ms,
                  r.cpu_median_ms, r.warm_iterations, r.warm_median_ms);
    s += buf;
  }
  return s;
}

}  // namespace cheetah::rpc::bench
