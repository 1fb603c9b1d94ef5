// What rpc-bench's two modes share to time a solve: the solving thread's CPU clock, percentiles, and a fixed
// reference workload measured in the same run, so that a reader on another machine (or on this one under
// another load) can compare solve times as ratios to it rather than as milliseconds.
#pragma once

#include <vector>

namespace cheetah::rpc::bench {

// CPU time of the calling thread [ms].
double thread_cpu_ms();

// The q-quantile of v (linear between order statistics); 0 for an empty v.
double percentile(std::vector<double> v, double q);

// The reference workload: a dense LDL^T (Eigen, no pivoting beyond its own) of one fixed 192 x 192
// symmetric positive definite matrix, a dense kernel with no memory allocation inside the timed part.
// Returns the median CPU time of `repeats` factorizations [ms].
double reference_workload_ms(int repeats = 41);

}  // namespace cheetah::rpc::bench
