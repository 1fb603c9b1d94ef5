#include "apps/common/lateness_histogram.h"

#include <algorithm>
#include <cmath>

namespace cheetah {
namespace apps {

int LatenessHistogram::bucket_of(int64_t ns) {
    if (ns <= 0) return 0;
    const int64_t us = ns / 1000;
    if (us < kFineBuckets) return static_cast<int>(us);
    const int64_t coarse = (us - kFineBuckets) / 100;
    if (coarse < kCoarseBuckets) return kFineBuckets + static_cast<int>(coarse);
    return kBuckets - 1;
}

double LatenessHistogram::upper_edge_us(int b) {
    if (b < kFineBuckets) return b + 1.0;
    return kFineBuckets + 100.0 * (b - kFineBuckets + 1);
}

void LatenessHistogram::add(int64_t lateness_ns) {
    ++counts_[bucket_of(lateness_ns)];
    ++count_;
    if (lateness_ns > max_ns_) max_ns_ = lateness_ns;
}

double LatenessHistogram::quantile_us(double q) const {
    if (count_ == 0) return 0.0;
    q = std::min(1.0, std::max(0.0, q));
    // The rank of the q-quantile: the smallest value with at least q * count at or below it.
    const int64_t rank = std::max<int64_t>(1, static_cast<int64_t>(std::ceil(q * static_cast<double>(count_))));
    int64_t seen = 0;
    for (int b = 0; b < kBuckets; ++b) {
        seen += counts_[b];
        if (seen >= rank) return b == kBuckets - 1 ? max_us() : std::min(upper_edge_us(b), max_us());
    }
    return max_us();
}

}  // namespace apps
}  // namespace cheetah
