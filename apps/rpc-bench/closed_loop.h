// A closed-loop solve sequence without a simulator: the solver thread's own pipeline (problem builder with
// Algorithm 1 and the heuristics, shifted warm start, IPOPT) called every `step_s` while the state follows
// the previous plan and the gait phases advance.  This is what the controller asks of the solver: the
// schedule moves between solves, so the NLP's structure changes, and every solve is warm-started.
// Deterministic (no delay compensation: the predicted delay would depend on the measured time).
#pragma once

#include <string>
#include <vector>

#include "rpc/problem_builder.h"

namespace cheetah::rpc::bench {

struct SequenceScenario {
  std::string name;
  std::string gait;
  double vx_B = 0.0, vy_B = 0.0, yaw_rate = 0.0;
  double push_vy_W = 0.0;  // extra lateral velocity at the start [m/s]
  int steps = 40;
  double step_s = 0.02;    // time between solves (50 Hz, as the controller requests)
};

struct SequenceResult {
  std::string name;
  int solves = 0, failures = 0;
  double mean_iterations = 0.0;
  double median_ms = 0.0, p99_ms = 0.0;  // wall time of the solves
  double cpu_median_ms = 0.0;             // CPU time of the solving thread (pipeline included)
  double cpu_p99_ms = 0.0;
};

// The closed-loop scenarios: stand, trot in place, trot at 1 m/s, turn, a pushed stand-turned-trot.
const std::vector<SequenceScenario>& sequence_scenarios();

// Runs one sequence with the IPOPT backend made from ctx (its solver time limit should be generous for a
// measurement).  Returns false with a message on an internal or build error.
bool run_sequence(const RpcBuilderContext& ctx, const SequenceScenario& sc, SequenceResult* out, std::string* error);

// reference_ms > 0: the reference workload's CPU time in the same run (bench_clock.h); each CPU median is then
// also given as a ratio to it.
std::string sequence_results_to_table(const std::vector<SequenceResult>& results, double reference_ms);
std::string sequence_results_to_json(const std::vector<SequenceResult>& results, double reference_ms);

}  // namespace cheetah::rpc::bench
