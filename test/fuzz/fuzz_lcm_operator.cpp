// cheetah-operator's subscription: SIM_TRUTH (sim_truth_t, its simulated clock with --sim-time).
#include "test/fuzz/fuzz_lcm.h"

FUZZ_TARGET {
  static cheetah::fuzz::LcmProcess* process = [] {
    auto* p = new cheetah::fuzz::LcmProcess;
    p->subscribe<cheetah::sim_truth_t>("SIM_TRUTH", [](const cheetah::sim_truth_t& m) {
      if (m.step < 0) cheetah::fuzz::fail("lcm_operator", "negative step accepted");
    });
    return p;
  }();
  process->run(data, size);
  return 0;
}
