// A fixed-rate loop on an absolute clock: each tick's deadline is start + k * period, slept to with
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), so sleep and work times never accumulate into drift.
//
// Statistics, for the controller status message:
//   * period: time between successive wake-ups (mean and max |period - nominal| = jitter, per interval);
//   * lateness: wake-up time minus the deadline (max per interval);
//   * deadline misses: ticks whose work ran past the next deadline (total and per interval).  After a miss
//     the loop starts the next tick at once if it is less than one period late; when it is a whole period
//     or more late it drops the lost ticks (counted in `ticks_skipped`) and re-aligns to the grid instead of
//     running a burst of catch-up ticks.
//   * over the whole run, the lateness of every tick in a LatenessHistogram (p50 / p99 / max at the end).
//     A tick started at once after a miss counts with its lateness from its own deadline.
// No allocation after construction; `wait_next()` is safe in a 1 kHz path.  The clock is an interface so
// tests can drive the loop with simulated time.
//
//   PeriodicLoop loop(1'000'000);            // 1 kHz
//   while (!stop.requested()) { loop.wait_next(); step(); if (report_due) status(loop.take_interval_stats()); }
#pragma once

#include <cstdint>

#include "apps/common/lateness_histogram.h"

namespace cheetah {
namespace apps {

class LoopClock {
public:
    virtual ~LoopClock() = default;
    virtual int64_t now_ns() = 0;
    // Returns at (or after) the absolute monotonic time `deadline_ns`.
    virtual void sleep_until_ns(int64_t deadline_ns) = 0;
};

// CLOCK_MONOTONIC with clock_nanosleep(TIMER_ABSTIME), retrying on EINTR.
class MonotonicLoopClock final : public LoopClock {
public:
    int64_t now_ns() override;
    void sleep_until_ns(int64_t deadline_ns) override;
};

struct LoopIntervalStats {
    long ticks = 0;                 // wake-ups in the interval
    double period_us_mean = 0.0;    // mean time between wake-ups [us]
    double jitter_us_max = 0.0;     // max |period - nominal| [us]
    double lateness_us_max = 0.0;   // max wake-up minus deadline [us]
    long deadline_misses = 0;       // overruns in the interval
};

class PeriodicLoop {
public:
    // `period_ns` > 0 (throws std::invalid_argument otherwise).  `clock` may be null for the monotonic clock;
    // when given it must outlive the loop.
    explicit PeriodicLoop(int64_t period_ns, LoopClock* clock = nullptr);

    // Sleeps until the next tick's deadline (the first call starts the grid at "now").
    void wait_next();
    // Statistics since the previous call (or construction), then starts a new interval.
    LoopIntervalStats take_interval_stats();

    int64_t period_ns() const { return period_ns_; }
    long ticks_total() const { return ticks_total_; }
    long deadline_misses_total() const { return misses_total_; }
    long ticks_skipped_total() const { return skipped_total_; }
    // Lateness of every tick after the first (wake-up minus deadline), since construction.
    const LatenessHistogram& lateness() const { return lateness_; }
    // Deadline of the tick in progress [ns, monotonic].
    int64_t current_deadline_ns() const { return deadline_ns_; }
    // The loop's running time at the tick in progress: its deadline since the first tick, less the periods
    // lost whole (ticks_skipped).  A stall of the loop's own thread or host advances it by one period, not
    // by the stall: timeouts on it measure how long something stayed silent while the loop was running.
    int64_t running_ns() const { return deadline_ns_ - start_ns_ - skipped_total_ * period_ns_; }

private:
    MonotonicLoopClock own_clock_;
    LoopClock* clock_;
    int64_t period_ns_;
    bool started_ = false;
    int64_t deadline_ns_ = 0;
    int64_t start_ns_ = 0;
    int64_t last_wake_ns_ = 0;
    long ticks_total_ = 0;
    long misses_total_ = 0;
    long skipped_total_ = 0;
    LatenessHistogram lateness_;
    // interval accumulators
    long iv_ticks_ = 0;
    long iv_periods_ = 0;
    double iv_period_sum_ns_ = 0.0;
    double iv_jitter_max_ns_ = 0.0;
    double iv_lateness_max_ns_ = 0.0;
    long iv_misses_ = 0;
};

}  // namespace apps
}  // namespace cheetah
