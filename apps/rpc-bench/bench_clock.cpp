#include "bench_clock.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <ctime>

namespace cheetah::rpc::bench {

double thread_cpu_ms() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (static_cast<double>(v.size()) - 1.0);
  const size_t lo = static_cast<size_t>(std::floor(pos)), hi = static_cast<size_t>(std::ceil(pos));
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double reference_workload_ms(int repeats) {
  constexpr int n = 192;
  // A fixed, well-conditioned SPD matrix: no random numbers, the same work on every machine.
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = 1.0 / (1.0 + std::abs(i - j)) + (i == j ? n : 0.0);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(n);
  std::vector<double> t;
  t.reserve(static_cast<size_t>(repeats));
  double sink = 0.0;
  for (int r = 0; r < repeats; ++r) {
    const double c0 = thread_cpu_ms();
    ldlt.compute(a);
    t.push_back(thread_cpu_ms() - c0);
    sink += ldlt.vectorD()(r % n);
  }
  if (!std::isfinite(sink)) return 0.0;  // keeps the factorizations from being optimized away
  return percentile(t, 0.5);
}

}  // namespace cheetah::rpc::bench
