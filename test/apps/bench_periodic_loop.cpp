// Loop timing on this machine: a 1 kHz PeriodicLoop for 3 s at normal priority, then with SCHED_FIFO when
// permitted.  Prints one JSON line per run: mean period, jitter, wake-up lateness percentiles, misses.
#include <algorithm>
#include <cstdio>
#include <vector>

#include "apps/common/clock.h"
#include "apps/common/periodic_loop.h"
#include "apps/common/realtime.h"

namespace {

void run(const char* label) {
    constexpr int kTicks = 3000;
    cheetah::apps::PeriodicLoop loop(1000000);
    std::vector<double> lateness_us;
    lateness_us.reserve(kTicks);
    loop.wait_next();
    for (int i = 0; i < kTicks; ++i) {
        loop.wait_next();
        lateness_us.push_back((cheetah::apps::monotonic_ns() - loop.current_deadline_ns()) * 1e-3);
    }
    const auto s = loop.take_interval_stats();
    std::sort(lateness_us.begin(), lateness_us.end());
    std::printf("{\"bench\": \"periodic_loop_1khz\", \"scheduling\": \"%s\", \"ticks\": %ld, \"period_us_mean\": %.2f, "
                "\"jitter_us_max\": %.1f, \"lateness_us_p50\": %.1f, \"lateness_us_p99\": %.1f, \"lateness_us_max\": %.1f, "
                "\"deadline_misses\": %ld, \"ticks_skipped\": %ld}\n",
                label, s.ticks, s.period_us_mean, s.jitter_us_max, lateness_us[kTicks / 2], lateness_us[kTicks * 99 / 100],
                lateness_us.back(), loop.deadline_misses_total(), loop.ticks_skipped_total());
}

}  // namespace

int main() {
    run("normal");
    const cheetah::apps::RealtimeResult rt = cheetah::apps::try_realtime(80, false);
    std::fprintf(stderr, "bench_periodic_loop: %s\n", rt.note.c_str());
    if (rt.fifo) run("SCHED_FIFO 80");
    return 0;
}
