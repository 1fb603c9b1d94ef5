// rpc-bench: solves the deterministic RPC instances (or instance files) and reports iterations, median / p99
// solve time, solve status (with IPOPT's code) and cost.
// Options: kUsage below (rpc-bench --help).
#include <cmath>
#include <cstdio>
#include <memory>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/common/cli_args.h"
#include "config/data_files.h"
#include "bench_instances.h"
#include "bench_runner.h"
#include "bench_clock.h"
#include "closed_loop.h"
#include "heuristics/heuristic_params.h"
#include "model/robot_model.h"

using namespace cheetah::rpc;

namespace {

const char* const kUsage =
    "usage: rpc-bench [--repeats R] [--json] [--instance FILE]... [--write-instances DIR] [--write-solutions DIR]\n"
    "       rpc-bench --closed-loop [--steps S] [--json]\n"
    "       either with [--linear-solver ldl|mumps] or [--compare-linear-solvers]\n"
    "  --repeats R              timed solves per instance, in [1, 100000] (default 30)\n"
    "  --json                   print the results as JSON instead of a table\n"
    "  --instance FILE          solve this instance file (repeatable; default: the built-in instances)\n"
    "  --write-instances DIR    write each instance as DIR/NAME.json (then exit unless solving is asked for)\n"
    "  --write-solutions DIR    write each solution as DIR/NAME.solution.json\n"
    "  --closed-loop            solve the closed-loop sequences through the solver thread's pipeline\n"
    "  --steps S                closed-loop steps per sequence, in [1, 100000] (default: each sequence's own)\n"
    "  --linear-solver NAME     IPOPT's KKT solver: ldl or mumps (default: ldl, as config/rpc/rpc.yaml)\n"
    "  --compare-linear-solvers run everything with both KKT solvers and print the CPU-time ratios\n"
    "                           (exit 3 if their optima disagree)\n"
    "  -h, --help               print this help and exit\n";

// The KKT solvers --compare-linear-solvers runs, in this order.
const char* const kLinearSolvers[] = {"mumps", "ldl"};

double geometric_mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += std::log(x);
  return v.empty() ? 0.0 : std::exp(s / static_cast<double>(v.size()));
}

// The closed-loop sequences with the shipped robot, RPC and heuristic files (run from the repository root).
// linear_solver empty: the file's own; compare: each sequence with both KKT solvers, one after the other.
int run_closed_loop(bool as_json, int steps, const std::string& linear_solver, bool compare) {
  RpcBuilderContext ctx;
  try {
    RpcConfig config = load_rpc_config(cheetah::config::find_data_file("rpc", "rpc"));
    config.max_cpu_time_s = 1e4;  // a measurement, not the real-time budget
    if (!linear_solver.empty()) config.linear_solver = linear_solver;
    ctx = make_builder_context(cheetah::load_robot_model(cheetah::config::find_data_file("robots", "mini_cheetah")),
                               config,
                               cheetah::load_heuristic_params(cheetah::config::find_data_file("heuristics", "mini_cheetah")));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rpc-bench: %s\n", e.what());
    return 1;
  }
  std::vector<bench::SequenceResult> results;
  std::string err;
  std::vector<double> ratios;
  // The reference workload before and after the sequences (the machine's speed may drift in between).
  const double ref_before = bench::reference_workload_ms();
  for (bench::SequenceScenario sc : bench::sequence_scenarios()) {
    if (steps > 0) sc.steps = steps;
    for (const char* ls : kLinearSolvers) {
      if (compare) ctx.config.linear_solver = ls;
      bench::SequenceResult r;
      if (!bench::run_sequence(ctx, sc, &r, &err)) {
        std::fprintf(stderr, "rpc-bench: %s\n", err.c_str());
        return 1;
      }
      if (compare) r.name += std::string("/") + ls;
      results.push_back(r);
      if (!compare) break;
    }
    if (compare) {
      const auto& m = results[results.size() - 2];
      const auto& l = results.back();
      ratios.push_back(m.cpu_median_ms / std::max(1e-9, l.cpu_median_ms));
    }
  }
  const double reference_ms = 0.5 * (ref_before + bench::reference_workload_ms());
  std::fputs(as_json ? bench::sequence_results_to_json(results, reference_ms).c_str()
                     : bench::sequence_results_to_table(results, reference_ms).c_str(),
             stdout);
  if (compare && !as_json) {
    std::printf("CPU median ratio mumps/ldl per sequence:");
    for (double r : ratios) std::printf(" %.2f", r);
    std::printf("; geometric mean %.2f\n", geometric_mean(ratios));
  }
  for (const auto& r : results)
    if (r.failures > 0) return 3;
  return 0;
}

// Every instance with both KKT solvers, one after the other (so that both see the same machine load).
int compare_linear_solvers(const std::vector<RpcInstance>& instances, int repeats, int max_segments) {
  std::vector<std::unique_ptr<RpcNlpSolver>> solvers;
  for (const char* ls : kLinearSolvers) {
    RpcSolverOptions options;
    options.max_cpu_time_s = 1e4;
    options.linear_solver = ls;
    solvers.push_back(std::make_unique<RpcNlpSolver>(4, max_segments, options));
  }
  std::printf("%-20s %6s %6s %10s %10s %7s %10s %10s %7s %9s\n", "instance", "it.mu", "it.ldl", "cpu.mu",
              "cpu.ldl", "ratio", "warm.mu", "warm.ldl", "ratio", "d.cost");
  std::vector<double> cold_ratios, warm_ratios;
  bool agree = true;
  std::string err;
  for (const auto& inst : instances) {
    bench::BenchResult r[2];
    for (int k = 0; k < 2; ++k)
      if (!bench::run_bench(inst, repeats, solvers[static_cast<size_t>(k)].get(), &r[k], &err)) {
        std::fprintf(stderr, "rpc-bench: %s\n", err.c_str());
        return 1;
      }
    const double dcost = std::fabs(r[0].cost - r[1].cost) / std::max(1.0, std::fabs(r[0].cost));
    if (r[0].status != r[1].status || dcost > 1e-6) agree = false;
    cold_ratios.push_back(r[0].cpu_median_ms / std::max(1e-9, r[1].cpu_median_ms));
    warm_ratios.push_back(r[0].warm_median_ms / std::max(1e-9, r[1].warm_median_ms));
    std::printf("%-20s %6d %6d %10.3f %10.3f %7.2f %10.3f %10.3f %7.2f %9.1e\n", inst.name.c_str(),
                r[0].iterations, r[1].iterations, r[0].cpu_median_ms, r[1].cpu_median_ms, cold_ratios.back(),
                r[0].warm_median_ms, r[1].warm_median_ms, warm_ratios.back(), dcost);
  }
  std::printf("geometric mean of the ratio mumps/ldl: cold solve CPU %.2f, warm re-solve wall %.2f\n",
              geometric_mean(cold_ratios), geometric_mean(warm_ratios));
  if (!agree) {
    std::fprintf(stderr, "rpc-bench: the two KKT solvers reached different optima or statuses\n");
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using cheetah::apps::CliError;
  if (cheetah::apps::help_requested(argc, argv)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  int repeats = 30, steps = 0;
  bool as_json = false, closed_loop = false, compare = false;
  std::vector<std::string> files;
  std::string write_instances, write_solutions, linear_solver;
  try {
    cheetah::apps::CliArgs args(argc, argv);
    as_json = args.flag("--json");
    closed_loop = args.flag("--closed-loop");
    compare = args.flag("--compare-linear-solvers");
    linear_solver = args.choice("--linear-solver", "", {"ldl", "mumps"});
    steps = static_cast<int>(args.integer("--steps", 0, 1, 100000));
    repeats = static_cast<int>(args.integer("--repeats", repeats, 1, 100000));
    files = args.values("--instance");
    write_instances = args.value("--write-instances").value_or("");
    write_solutions = args.value("--write-solutions").value_or("");
    args.finish();
    if (compare && !linear_solver.empty()) throw CliError("--compare-linear-solvers runs both: no --linear-solver");
    if (compare && (as_json || !write_solutions.empty()))
      throw CliError("--compare-linear-solvers prints a table only (no --json, --write-solutions)");
  } catch (const CliError& e) {
    return cheetah::apps::usage_error("rpc-bench", e.what(), kUsage);
  }
  if (closed_loop) return run_closed_loop(as_json, steps, linear_solver, compare);
  // The output folders are made when missing.
  for (const std::string& dir : {write_instances, write_solutions}) {
    std::error_code ec;
    if (!dir.empty()) std::filesystem::create_directories(dir, ec);
    if (ec) {
      std::fprintf(stderr, "rpc-bench: cannot create '%s': %s\n", dir.c_str(), ec.message().c_str());
      return 1;
    }
  }

  std::vector<RpcInstance> instances;
  std::string err;
  if (files.empty()) {
    for (const auto& sc : bench::bench_scenarios()) instances.push_back(bench::make_bench_instance(sc));
  } else {
    for (const auto& f : files) {
      std::string text;
      RpcInstance inst;
      if (!read_text_file(f, &text, &err) || !instance_from_json(text, &inst, &err)) {
        std::fprintf(stderr, "rpc-bench: %s: %s\n", f.c_str(), err.c_str());
        return 1;
      }
      if (inst.name.empty()) inst.name = f;
      instances.push_back(std::move(inst));
    }
  }
  if (!write_instances.empty()) {
    for (const auto& inst : instances)
      if (!write_text_file(write_instances + "/" + inst.name + ".json", instance_to_json(inst), &err)) {
        std::fprintf(stderr, "rpc-bench: %s\n", err.c_str());
        return 1;
      }
    if (write_solutions.empty() && !as_json) {
      std::printf("wrote %zu instances to %s\n", instances.size(), write_instances.c_str());
      return 0;
    }
  }

  int max_segments = 1;
  for (const auto& inst : instances) max_segments = std::max(max_segments, inst.problem.num_segments());
  for (const auto& inst : instances)
    if (inst.problem.num_legs != 4) {
      std::fprintf(stderr, "rpc-bench: %s: only 4-legged instances are benchmarked\n", inst.name.c_str());
      return 1;
    }
  if (compare) return compare_linear_solvers(instances, repeats, max_segments);
  RpcSolverOptions options;
  options.max_cpu_time_s = 1e4;  // a measurement, not the real-time budget: a loaded machine must not cut solves
  if (!linear_solver.empty()) options.linear_solver = linear_solver;
  RpcNlpSolver solver(4, max_segments, options);
  std::vector<bench::BenchResult> results;
  for (const auto& inst : instances) {
    bench::BenchResult r;
    if (!bench::run_bench(inst, repeats, &solver, &r, &err)) {
      std::fprintf(stderr, "rpc-bench: %s\n", err.c_str());
      return 1;
    }
    if (!write_solutions.empty() &&
        !write_text_file(write_solutions + "/" + inst.name + ".solution.json", solution_to_json(r.solution), &err)) {
      std::fprintf(stderr, "rpc-bench: %s\n", err.c_str());
      return 1;
    }
    results.push_back(std::move(r));
  }
  std::fputs(as_json ? bench::results_to_json(results).c_str() : bench::results_to_table(results).c_str(), stdout);
  for (const auto& r : results)
    if (!solve_usable(r.status)) return 3;  // a failed solve is a failed benchmark
  return 0;
}
