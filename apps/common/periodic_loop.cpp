#include "apps/common/periodic_loop.h"

#include <cerrno>
#include <cmath>
#include <stdexcept>
#include <time.h>

namespace cheetah {
namespace apps {

int64_t MonotonicLoopClock::now_ns() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void MonotonicLoopClock::sleep_until_ns(int64_t deadline_ns) {
    timespec ts;
    ts.tv_sec = static_cast<time_t>(deadline_ns / 1000000000LL);
    ts.tv_nsec = static_cast<long>(deadline_ns % 1000000000LL);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

PeriodicLoop::PeriodicLoop(int64_t period_ns, LoopClock* clock)
    : clock_(clock ? clock : &own_clock_), period_ns_(period_ns) {
    if (period_ns <= 0) throw std::invalid_argument("PeriodicLoop: period must be positive");
}

void PeriodicLoop::wait_next() {
    if (!started_) {
        started_ = true;
        deadline_ns_ = clock_->now_ns();
        start_ns_ = deadline_ns_;
        last_wake_ns_ = deadline_ns_;
        ++ticks_total_;
        ++iv_ticks_;
        return;
    }
    int64_t next = deadline_ns_ + period_ns_;
    const int64_t now = clock_->now_ns();
    if (now > next) {
        // The work of the tick that just ended ran past the next deadline.
        ++misses_total_;
        ++iv_misses_;
        const int64_t late_periods = (now - next) / period_ns_;
        if (late_periods >= 1) {
            skipped_total_ += late_periods;
            next += late_periods * period_ns_;
        }
    } else {
        clock_->sleep_until_ns(next);
    }
    deadline_ns_ = next;
    const int64_t wake = clock_->now_ns();
    const double period = static_cast<double>(wake - last_wake_ns_);
    const double jitter = std::fabs(period - static_cast<double>(period_ns_));
    const double lateness = static_cast<double>(wake - next);
    last_wake_ns_ = wake;
    lateness_.add(wake - next);
    ++ticks_total_;
    ++iv_ticks_;
    ++iv_periods_;
    iv_period_sum_ns_ += period;
    if (jitter > iv_jitter_max_ns_) iv_jitter_max_ns_ = jitter;
    if (lateness > iv_lateness_max_ns_) iv_lateness_max_ns_ = lateness;
}

LoopIntervalStats PeriodicLoop::take_interval_stats() {
    LoopIntervalStats s;
    s.ticks = iv_ticks_;
    s.period_us_mean = iv_periods_ > 0 ? iv_period_sum_ns_ / static_cast<double>(iv_periods_) / 1e3 : 0.0;
    s.jitter_us_max = iv_jitter_max_ns_ / 1e3;
    s.lateness_us_max = iv_lateness_max_ns_ / 1e3;
    s.deadline_misses = iv_misses_;
    iv_ticks_ = iv_periods_ = iv_misses_ = 0;
    iv_period_sum_ns_ = iv_jitter_max_ns_ = iv_lateness_max_ns_ = 0.0;
    return s;
}

}  // namespace apps
}  // namespace cheetah
