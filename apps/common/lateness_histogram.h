// Lateness of a periodic loop over a whole run: how late each tick woke up after its deadline, kept in fixed
// buckets so the p50 / p99 / max are available at the end without storing every tick.  No allocation after
// construction: `add()` is safe in a 1 kHz path.
//
// Buckets: 1 us wide up to 2 ms, 100 us wide up to 100 ms, and one overflow bucket above (its quantile reads
// as the maximum seen).  A quantile is the upper edge of the bucket it falls in, never above the maximum,
// so it is exact to 1 us below 2 ms and to 100 us above.  Negative lateness (early) counts as 0.
//
//   LatenessHistogram h;
//   h.add(wake_ns - deadline_ns);
//   std::printf("p99 %.0f us, max %.0f us over %ld ticks\n", h.quantile_us(0.99), h.max_us(), h.count());
#pragma once

#include <array>
#include <cstdint>

namespace cheetah {
namespace apps {

class LatenessHistogram {
public:
    void add(int64_t lateness_ns);
    long count() const { return count_; }
    // q in [0, 1]; 0 when nothing was added.
    double quantile_us(double q) const;
    double max_us() const { return static_cast<double>(max_ns_) * 1e-3; }

private:
    static constexpr int kFineBuckets = 2000;     // [k, k+1) us, k < 2000
    static constexpr int kCoarseBuckets = 980;    // [2 ms + 100 us k, 2 ms + 100 us (k+1)), up to 100 ms
    static constexpr int kBuckets = kFineBuckets + kCoarseBuckets + 1;  // + overflow
    static int bucket_of(int64_t lateness_ns);
    static double upper_edge_us(int bucket);

    std::array<int64_t, kBuckets> counts_{};
    long count_ = 0;
    int64_t max_ns_ = 0;
};

}  // namespace apps
}  // namespace cheetah
