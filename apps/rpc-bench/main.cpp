// rpc-bench: solves the deterministic RPC instances (or instance files) and reports iterations, median / p99
// solve time, IPOPT status and cost.
//   rpc-bench [--repeats R] [--json] [--instance FILE]... [--write-instances DIR] [--write-solutions DIR]
//   rpc-bench --closed-loop [--steps S] [--json]   solve sequences through the solver thread's pipeline (closed_loop.h)
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_instances.h"
#include "bench_runner.h"
#include "closed_loop.h"
#include "heuristics/heuristic_params.h"
#include "model/robot_model.h"

using namespace cheetah::rpc;

namespace {

int usage(const char* msg) {
  std::fprintf(stderr,
               "rpc-bench: %s\nusage: rpc-bench [--repeats R] [--json] [--instance FILE]... "
               "[--write-instances DIR] [--write-solutions DIR]\n       rpc-bench --closed-loop [--steps S] [--json]\n",
               msg);
  return 2;
}

// The closed-loop sequences with the shipped robot, RPC and heuristic files (run from the repository root).
int run_closed_loop(bool as_json, int steps) {
  RpcBuilderContext ctx;
  try {
    RpcConfig config = load_rpc_config("config/rpc/rpc.yaml");
    config.max_cpu_time_s = 1e4;  // a measurement, not the real-time budget
    ctx = make_builder_context(cheetah::load_robot_model("config/robots/mini_cheetah.yaml"), config,
                               cheetah::load_heuristic_params("config/heuristics/mini_cheetah.yaml"));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rpc-bench: %s\n", e.what());
    return 1;
  }
  std::vector<bench::SequenceResult> results;
  std::string err;
  for (bench::SequenceScenario sc : bench::sequence_scenarios()) {
    if (steps > 0) sc.steps = steps;
    bench::SequenceResult r;
    if (!bench::run_sequence(ctx, sc, &r, &err)) {
      std::fprintf(stderr, "rpc-bench: %s\n", err.c_str());
      return 1;
    }
    results.push_back(r);
  }
  std::fputs(as_json ? bench::sequence_results_to_json(results).c_str()
                     : bench::sequence_results_to_table(results).c_str(),
             stdout);
  for (const auto& r : results)
    if (r.failures > 0) return 3;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 30;
  bool as_json = false;
  std::vector<std::string> files;
  std::string write_instances, write_solutions;
  bool closed_loop = false;
  int steps = 0;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto next = [&]() -> const char* { return a + 1 < argc ? argv[++a] : nullptr; };
    if (arg == "--json") {
      as_json = true;
    } else if (arg == "--closed-loop") {
      closed_loop = true;
    } else if (arg == "--steps" || arg == "--repeats") {
      const char* v = next();
      char* end = nullptr;
      const long r = v ? std::strtol(v, &end, 10) : 0;
      if (!v || *end != '\0' || r < 1 || r > 100000) return usage((arg + " needs an integer in [1, 100000]").c_str());
      (arg == "--steps" ? steps : repeats) = static_cast<int>(r);
    } else if (arg == "--instance") {
      const char* v = next();
      if (!v) return usage("--instance needs a file");
      files.push_back(v);
    } else if (arg == "--write-instances") {
      const char* v = next();
      if (!v) return usage("--write-instances needs a folder");
      write_instances = v;
    } else if (arg == "--write-solutions") {
      const char* v = next();
      if (!v) return usage("--write-solutions needs a folder");
      write_solutions = v;
    } else if (arg == "-h" || arg == "--help") {
      usage("help");
      return 0;
    } else {
      return usage(("unknown argument '" + arg + "'").c_str());
    }
  }

  if (closed_loop) return run_closed_loop(as_json, steps);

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
  RpcSolverOptions options;
  options.max_cpu_time_s = 1e4;  // a measurement, not the real-time budget: a loaded machine must not cut solves
  RpcNlpSolver solver(4, max_segments, options);
  std::vector<bench::BenchResult> results;
  for (const auto& inst : instances) {
    if (inst.problem.num_legs != 4) {
      std::fprintf(stderr, "rpc-bench: %s: only 4-legged instances are benchmarked\n", inst.name.c_str());
      return 1;
    }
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
    if (r.status != 0 && r.status != 1) return 3;  // a failed solve is a failed benchmark
  return 0;
}
