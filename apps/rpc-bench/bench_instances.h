// The deterministic rpc-bench instances: stand, trot in place, trot at 1 m/s, turn at 2 rad/s, lateral
// 1 m/s, bound, pronk with flight, a pushed state (1.5 m/s lateral) and a running trot.
//
// STAND-IN GENERATOR: even segmentation of one gait period and simple references (hip-centred footsteps with
// a capture-point term, impulse-scaled m g / n forces).  It exists so the NLP can be benchmarked on its own;
// replace make_bench_instance() by the library's problem builder (rpc/problem_builder.h: Algorithm 1
// segmentation and the Appendix C heuristics) once that is in the library, keeping the instance names.
#pragma once

#include <string>
#include <vector>

#include "rpc/rpc_instance_json.h"

namespace cheetah::rpc::bench {

struct BenchScenario {
  std::string name;
  std::string gait;          // gait table name (lib/src/gait/gait_table.h)
  double vx_B = 0.0;         // commanded velocity, heading frame [m/s]
  double vy_B = 0.0;
  double yaw_rate = 0.0;     // commanded yaw rate [rad/s]
  double push_vx_W = 0.0;    // extra initial velocity on top of the command (a push) [m/s]
  double push_vy_W = 0.0;
  double phase0 = 0.05;      // overall gait phase at the start of the horizon
  int num_segments = 10;
};

// The nine scenarios, in a fixed order.
const std::vector<BenchScenario>& bench_scenarios();
// Builds the instance for a scenario (Mini Cheetah lumped model).  Throws std::invalid_argument on an
// unknown gait.
RpcInstance make_bench_instance(const BenchScenario& scenario);

}  // namespace cheetah::rpc::bench
