// apps/common: argument parsing, the rate-limited log, the periodic loop's statistics (on a simulated
// clock), its lateness histogram and running time, CPU lists and pinning, message validation and the
// counting of bad messages by ValidatedSubscription.
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include "apps/common/cli_args.h"
#include "apps/common/instance_lock.h"
#include "apps/common/lateness_histogram.h"
#include "apps/common/lcm_validate.h"
#include "apps/common/periodic_loop.h"
#include "apps/common/rate_limited_log.h"
#include "apps/common/realtime.h"
#include "apps/common/stop_signals.h"
#include "apps/common/validated_subscription.h"

using namespace cheetah;
using namespace cheetah::apps;

namespace {

CliArgs make_args(std::vector<const char*> v) {
    v.insert(v.begin(), "/usr/bin/prog");
    return CliArgs(static_cast<int>(v.size()), v.data());
}

}  // namespace

TEST(CliArgs, ValuesFlagsAndDefaultUrl) {
    CliArgs a = make_args({"--rate", "200", "--lockstep", "--name=x"});
    EXPECT_EQ(a.program(), "prog");
    EXPECT_DOUBLE_EQ(a.number("--rate", 50, 1, 1000), 200.0);
    EXPECT_TRUE(a.flag("--lockstep"));
    EXPECT_FALSE(a.flag("--absent"));
    EXPECT_EQ(a.value("--name").value(), "x");
    EXPECT_EQ(a.lcm_url(), kDefaultLcmUrl);
    EXPECT_NO_THROW(a.finish());
}

TEST(CliArgs, RefusesBadNumbersMissingValuesAndStrays) {
    EXPECT_THROW(make_args({"--rate", "nan"}).number("--rate", 1, 0, 10), CliError);
    EXPECT_THROW(make_args({"--rate", "5x"}).number("--rate", 1, 0, 10), CliError);
    EXPECT_THROW(make_args({"--rate", "11"}).number("--rate", 1, 0, 10), CliError);
    EXPECT_THROW(make_args({"--rate", "1.5"}).integer("--rate", 1, 0, 10), CliError);
    EXPECT_THROW(make_args({"--rate"}).value("--rate"), CliError);
    EXPECT_THROW(make_args({"--lockstep=1"}).flag("--lockstep"), CliError);
    CliArgs a = make_args({"--typo"});
    try {
        a.finish();
        FAIL() << "stray argument accepted";
    } catch (const CliError& e) {
        EXPECT_NE(std::string(e.what()).find("--typo"), std::string::npos);
    }
}

TEST(CliArgs, RepeatedValuesChoicesOptionalNumbersAndLastFlag) {
    CliArgs a = make_args({"--instance", "a.json", "--json", "--instance=b.json", "--solver", "quickstep",
                           "--stand-test", "--lockstep", "--realtime"});
    EXPECT_EQ(a.values("--instance"), (std::vector<std::string>{"a.json", "b.json"}));
    EXPECT_EQ(a.choice("--solver", "dantzig", {"dantzig", "quickstep"}), "quickstep");
    EXPECT_EQ(a.choice("--absent", "dantzig", {"dantzig", "quickstep"}), "dantzig");
    EXPECT_EQ(a.optional_number("--stand-test", 5.0, 0.1, 100.0), 5.0);  // bare: the next argument is a flag
    EXPECT_EQ(a.last_flag_of({"--realtime", "--lockstep"}), "--realtime");
    EXPECT_TRUE(a.flag("--json"));
    EXPECT_NO_THROW(a.finish());

    CliArgs b = make_args({"--stand-test", "2.5", "--lockstep"});
    EXPECT_EQ(b.optional_number("--stand-test", 5.0, 0.1, 100.0), 2.5);
    EXPECT_EQ(b.last_flag_of({"--realtime", "--lockstep"}), "--lockstep");
    EXPECT_NO_THROW(b.finish());
    EXPECT_FALSE(make_args({}).optional_number("--stand-test", 5.0, 0.1, 100.0).has_value());
    EXPECT_EQ(make_args({"--stand-test"}).optional_number("--stand-test", 5.0, 0.1, 100.0), 5.0);
    EXPECT_TRUE(make_args({}).values("--instance").empty());
}

TEST(CliArgs, RefusesBadChoicesAndOptionalNumbers) {
    try {
        make_args({"--solver", "lu"}).choice("--solver", "dantzig", {"dantzig", "quickstep"});
        FAIL() << "bad choice accepted";
    } catch (const CliError& e) {
        EXPECT_NE(std::string(e.what()).find("dantzig or quickstep"), std::string::npos) << e.what();
    }
    EXPECT_THROW(make_args({"--stand-test", "x"}).optional_number("--stand-test", 5, 0.1, 100), CliError);
    EXPECT_THROW(make_args({"--stand-test", "1000"}).optional_number("--stand-test", 5, 0.1, 100), CliError);
    EXPECT_THROW(make_args({"--instance"}).values("--instance"), CliError);
    EXPECT_THROW(make_args({"--lockstep=1"}).last_flag_of({"--lockstep"}), CliError);
}

TEST(CliArgs, HelpRequestedAnywhere) {
    const char* with[] = {"prog", "--rate", "3", "-h"};
    const char* without[] = {"prog", "--rate", "3"};
    EXPECT_TRUE(help_requested(4, with));
    EXPECT_FALSE(help_requested(3, without));
}

TEST(CliArgs, LcmUrlChecked) {
    EXPECT_EQ(lcm_url_problem("udpm://239.255.76.67:7667?ttl=1"), "");
    EXPECT_EQ(lcm_url_problem("memq://"), "");
    EXPECT_NE(lcm_url_problem("http://x"), "");
    EXPECT_NE(lcm_url_problem("udpm://239.255.76.67:7667?ttl=300"), "");
    EXPECT_NE(lcm_url_problem("udpm://239.255.76.67:7667?ttl=abc"), "");
    EXPECT_THROW(make_args({"--lcm-url", "bogus://"}).lcm_url(), CliError);
}

TEST(RateLimitedLog, OneLinePerIntervalAndCountsTheRest) {
    char buf[4096] = {0};
    std::FILE* out = fmemopen(buf, sizeof(buf), "w");
    ASSERT_NE(out, nullptr);
    RateLimitedLog log("ctrl", 1.0, out);
    EXPECT_TRUE(log.log_at(0, "bad %d", 1));
    for (int i = 0; i < 5; ++i) EXPECT_FALSE(log.log_at(100000000LL * (i + 1), "bad %d", i + 2));  // within 1 s
    EXPECT_TRUE(log.log_at(1000000000LL, "bad %d", 7));
    std::fflush(out);
    EXPECT_EQ(log.printed_total(), 2);
    EXPECT_EQ(log.suppressed_total(), 5);
    const std::string text(buf);
    EXPECT_NE(text.find("ctrl: bad 1\n"), std::string::npos);
    EXPECT_NE(text.find("ctrl: bad 7 (+5 suppressed)\n"), std::string::npos);
    std::fclose(out);
}

namespace {
// Simulated time: sleeping jumps to the deadline plus a configurable wake-up delay; work advances `now`.
class FakeClock : public LoopClock {
public:
    int64_t now = 1000000000LL;
    int64_t wake_delay_ns = 0;
    int sleeps = 0;
    int64_t now_ns() override { return now; }
    void sleep_until_ns(int64_t deadline) override {
        ++sleeps;
        if (deadline > now) now = deadline;
        now += wake_delay_ns;
    }
};
}  // namespace

TEST(PeriodicLoop, KeepsAnAbsoluteGridWithoutDrift) {
    FakeClock clock;
    PeriodicLoop loop(1000000, &clock);  // 1 kHz
    const int64_t start = clock.now;
    loop.wait_next();
    for (int i = 0; i < 1000; ++i) {
        clock.now += 300000;  // 0.3 ms of work
        loop.wait_next();
    }
    // Deadlines stay on start + k * period: work time does not accumulate.
    EXPECT_EQ(loop.current_deadline_ns(), start + 1000 * 1000000LL);
    const LoopIntervalStats s = loop.take_interval_stats();
    EXPECT_EQ(s.ticks, 1001);
    EXPECT_NEAR(s.period_us_mean, 1000.0, 1e-9);
    EXPECT_NEAR(s.jitter_us_max, 0.0, 1e-9);
    EXPECT_EQ(s.deadline_misses, 0);
    EXPECT_EQ(loop.take_interval_stats().ticks, 0);  // a new interval starts empty
}

TEST(PeriodicLoop, CountsJitterMissesAndSkipsLostTicks) {
    FakeClock clock;
    clock.wake_delay_ns = 20000;  // the scheduler wakes us 20 us late
    PeriodicLoop loop(1000000, &clock);
    loop.wait_next();
    clock.now += 100000;
    loop.wait_next();
    clock.now += 1500000;  // overrun: 1.5 periods of work -> one miss, next tick at once, grid kept
    loop.wait_next();
    EXPECT_EQ(loop.deadline_misses_total(), 1);
    EXPECT_EQ(loop.ticks_skipped_total(), 0);
    clock.now += 3500000;  // now 3.02 ms past the next deadline: the ticks due at +3, +4, +5 ms are dropped
    loop.wait_next();
    EXPECT_EQ(loop.deadline_misses_total(), 2);
    EXPECT_EQ(loop.ticks_skipped_total(), 3);
    clock.now += 100000;
    const int64_t before = clock.now;
    loop.wait_next();  // back on the grid: sleeps to the next multiple of the period
    EXPECT_GT(clock.now, before);
    EXPECT_EQ((loop.current_deadline_ns() - 1000000000LL) % 1000000, 0);
    const LoopIntervalStats s = loop.take_interval_stats();
    EXPECT_EQ(s.deadline_misses, 2);
    EXPECT_NEAR(s.lateness_us_max, 520.0, 1e-6);  // the overrun tick ran at once, 0.52 ms after its deadline
    EXPECT_NEAR(s.jitter_us_max, 2500.0, 1e-6);   // the 3.5 ms period
    EXPECT_EQ(s.ticks, 5);
    EXPECT_THROW(PeriodicLoop(0), std::invalid_argument);
}

TEST(PeriodicLoop, LatenessOverTheRunAndRunningTimeWithoutStalls) {
    FakeClock clock;
    clock.wake_delay_ns = 30000;  // every wake-up 30 us late
    PeriodicLoop loop(1000000, &clock);
    loop.wait_next();
    for (int i = 0; i < 198; ++i) {
        clock.now += 200000;
        loop.wait_next();
    }
    EXPECT_EQ(loop.running_ns(), 198 * 1000000LL);
    clock.now += 25300000;  // a 25 ms stall of the loop itself: one miss, 24 ticks lost whole
    loop.wait_next();
    EXPECT_EQ(loop.deadline_misses_total(), 1);
    EXPECT_EQ(loop.ticks_skipped_total(), 24);
    // The running time moves on by one period, the deadline by 25.
    EXPECT_EQ(loop.running_ns(), 199 * 1000000LL);
    EXPECT_EQ(loop.current_deadline_ns() - 1000000000LL, 223 * 1000000LL);
    const LatenessHistogram& h = loop.lateness();
    EXPECT_EQ(h.count(), 199);                       // every tick after the first
    EXPECT_DOUBLE_EQ(h.quantile_us(0.5), 31.0);      // 30 us, in its 1 us bucket [30, 31)
    EXPECT_DOUBLE_EQ(h.quantile_us(0.99), 31.0);     // 198 of 199 at 30 us
    EXPECT_NEAR(h.max_us(), 330.0, 1e-9);            // the stalled tick ran at once, 0.33 ms after its deadline
    EXPECT_DOUBLE_EQ(h.quantile_us(1.0), 330.0);
}

TEST(LatenessHistogram, QuantilesBucketsAndOverflow) {
    LatenessHistogram h;
    EXPECT_EQ(h.quantile_us(0.99), 0.0);  // empty
    for (int i = 0; i < 1000; ++i) h.add(static_cast<int64_t>(i) * 1000 + 500);  // 0.5, 1.5, ... 999.5 us
    EXPECT_EQ(h.count(), 1000);
    EXPECT_DOUBLE_EQ(h.quantile_us(0.5), 500.0);   // the 500th value, 499.5 us, in [499, 500)
    EXPECT_DOUBLE_EQ(h.quantile_us(0.99), 990.0);
    EXPECT_DOUBLE_EQ(h.quantile_us(0.0), 1.0);
    h.add(-5000);                                   // early counts as on time
    EXPECT_DOUBLE_EQ(h.quantile_us(0.0), 1.0);
    h.add(2550000);                                 // 2.55 ms: a 100 us bucket [2.5, 2.6) ms
    h.add(250000000);                               // 250 ms: the overflow bucket
    EXPECT_DOUBLE_EQ(h.max_us(), 250000.0);
    EXPECT_DOUBLE_EQ(h.quantile_us(1.0), 250000.0);  // the overflow reads as the maximum
    LatenessHistogram coarse;
    coarse.add(2550000);
    EXPECT_DOUBLE_EQ(coarse.quantile_us(0.5), 2550.0);  // the bucket edge 2600 us, capped at the maximum
    coarse.add(2520000);
    EXPECT_DOUBLE_EQ(coarse.quantile_us(0.5), 2550.0);
}

TEST(Realtime, CpuListsParseAndPin) {
    const cpu_set_t s = parse_cpu_list("0,2-3");
    EXPECT_EQ(CPU_COUNT(&s), 3);
    EXPECT_TRUE(CPU_ISSET(0, &s) && CPU_ISSET(2, &s) && CPU_ISSET(3, &s));
    const cpu_set_t none = parse_cpu_list("");
    EXPECT_EQ(CPU_COUNT(&none), 0);
    for (const char* bad : {"a", "1,", ",1", "3-1", "1--2", "0-", "99999", "1 2"})
        EXPECT_THROW(parse_cpu_list(bad), std::invalid_argument) << bad;
    // Pin to the first CPU this process may use, then back to the starting mask.
    cpu_set_t start;
    ASSERT_EQ(sched_getaffinity(0, sizeof start, &start), 0);
    int first = 0;
    while (!CPU_ISSET(first, &start)) ++first;
    const std::string one = std::to_string(first);
    EXPECT_EQ(pin_thread(one), "CPU " + one);
    cpu_set_t now;
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof now, &now), 0);
    EXPECT_EQ(CPU_COUNT(&now), 1);
    EXPECT_TRUE(CPU_ISSET(first, &now));
    EXPECT_EQ(pin_thread(""), "any CPU");
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof now, &now), 0);
    EXPECT_TRUE(CPU_EQUAL(&now, &start));
    // A CPU that is not there: the note says so and the thread stays where it was.
    const std::string note = pin_thread("1000");
    EXPECT_NE(note.find("refused"), std::string::npos) << note;
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof now, &now), 0);
    EXPECT_TRUE(CPU_EQUAL(&now, &start));
    EXPECT_EQ(set_normal_priority(), "normal priority (SCHED_OTHER)");
}

TEST(PeriodicLoop, RealClockSleepsToAbsoluteDeadlines) {
    // Not a timing assertion: only that ten 2 ms ticks take at least 18 ms of monotonic time.
    PeriodicLoop loop(2000000);
    MonotonicLoopClock clock;
    loop.wait_next();
    const int64_t t0 = clock.now_ns();
    for (int i = 0; i < 10; ++i) loop.wait_next();
    EXPECT_GE(clock.now_ns() - t0, 18000000);
    EXPECT_EQ(loop.ticks_total(), 11);
}

TEST(MessageValidation, RefusesNonFiniteAndOutOfRange) {
    imu_t imu{};
    imu.quat_WB[0] = 1.0;
    imu.accel_B[2] = 9.81;
    EXPECT_EQ(message_problem(imu), nullptr);
    imu.gyro_B[1] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(message_problem(imu), nullptr);
    imu.gyro_B[1] = 0;
    imu.quat_WB[0] = 0.5;
    EXPECT_NE(message_problem(imu), nullptr);

    operator_command_t cmd{};
    cmd.gait = "trot";
    cmd.mode = operator_command_t::MODE_LOCOMOTION;
    EXPECT_EQ(message_problem(cmd), nullptr);
    cmd.gait = "moonwalk";
    EXPECT_NE(message_problem(cmd), nullptr);
    cmd.gait = "trot";
    cmd.mode = 9;
    EXPECT_NE(message_problem(cmd), nullptr);
    cmd.mode = 3;
    cmd.v_des_B[0] = std::numeric_limits<double>::infinity();
    EXPECT_NE(message_problem(cmd), nullptr);

    motor_torque_t tau{};
    EXPECT_EQ(message_problem(tau), nullptr);
    tau.tau[2] = 1e6;
    EXPECT_NE(message_problem(tau), nullptr);

    rpc_plan_t plan{};
    plan.n = 2;
    EXPECT_NE(message_problem(plan), nullptr);  // arrays missing
    plan.dt = {0.02, 0.02};
    plan.x.assign(2, std::vector<double>(12, 0.0));
    plan.r_W = plan.x;
    plan.f_W = plan.x;
    plan.contact.assign(2, std::vector<int8_t>(4, 1));
    EXPECT_EQ(message_problem(plan), nullptr);
    plan.f_W[1][5] = std::nan("");
    EXPECT_NE(message_problem(plan), nullptr);

    contact_estimate_t c{};
    EXPECT_EQ(message_problem(c), nullptr);
    c.p_contact[3] = 1.5;
    EXPECT_NE(message_problem(c), nullptr);

    legboard_status_t lb{};
    EXPECT_EQ(message_problem(lb), nullptr);
    lb.leg = 4;
    EXPECT_NE(message_problem(lb), nullptr);
}

TEST(ValidatedSubscription, CountsGarbageAndInvalidMessagesAndPassesGoodOnes) {
    lcm::LCM lcm("memq://");
    ASSERT_TRUE(lcm.good());
    char buf[4096] = {0};
    std::FILE* out = fmemopen(buf, sizeof(buf), "w");
    RateLimitedLog log("test", 10.0, out);
    int handled = 0;
    double last_gyro_z = 0.0;
    ValidatedSubscription<imu_t> sub(lcm, "SIM_IMU", [&](const imu_t& m) { ++handled; last_gyro_z = m.gyro_B[2]; }, &log);

    imu_t good{};
    good.quat_WB[0] = 1.0;
    good.gyro_B[2] = 0.25;
    lcm.publish("SIM_IMU", &good);
    const char garbage[] = "definitely not an imu_t";
    lcm.publish("SIM_IMU", garbage, sizeof(garbage));
    motor_torque_t wrong_type{};
    lcm.publish("SIM_IMU", &wrong_type);  // other fingerprint
    imu_t nan_msg = good;
    nan_msg.accel_B[0] = std::nan("");
    lcm.publish("SIM_IMU", &nan_msg);
    std::vector<uint8_t> truncated(good.getEncodedSize());
    good.encode(truncated.data(), 0, static_cast<int>(truncated.size()));
    truncated.resize(truncated.size() - 3);
    lcm.publish("SIM_IMU", truncated.data(), static_cast<unsigned>(truncated.size()));
    good.gyro_B[2] = 0.5;
    lcm.publish("SIM_IMU", &good);
    while (lcm.handleTimeout(0) > 0) {
    }
    const MessageCounters& c = sub.counters();
    EXPECT_EQ(c.received, 6);
    EXPECT_EQ(c.accepted, 2);
    EXPECT_EQ(c.bad_decode, 3);
    EXPECT_EQ(c.bad_value, 1);
    EXPECT_EQ(c.bad_total(), 4);
    EXPECT_EQ(handled, 2);
    EXPECT_DOUBLE_EQ(last_gyro_z, 0.5);
    EXPECT_EQ(log.printed_total(), 1);  // four bad messages, one line within the interval
    EXPECT_EQ(log.suppressed_total(), 3);
    std::fclose(out);
}

TEST(StopSignals, SignalBecomesALatchedRequest) {
    StopSignals stop;
    EXPECT_FALSE(stop.requested());
    ASSERT_EQ(pthread_kill(pthread_self(), SIGTERM), 0);  // blocked: lands in the signalfd
    EXPECT_TRUE(stop.requested());
    EXPECT_EQ(stop.signal_number(), SIGTERM);
    EXPECT_TRUE(stop.requested());
}

TEST(InstanceLock, SecondHolderRefusedUntilTheFirstIsGone) {
    const std::string url = "udpm://239.255.76.67:7667?ttl=0&test=" + std::to_string(getpid());
    {
        InstanceLock first("test-ctrl", url);
        ASSERT_TRUE(first.acquired()) << first.problem();
        InstanceLock second("test-ctrl", url);
        EXPECT_FALSE(second.acquired());
        EXPECT_NE(second.problem().find("already running"), std::string::npos);
        InstanceLock other_url("test-ctrl", url + "x");  // another LCM network: independent
        EXPECT_TRUE(other_url.acquired());
    }
    InstanceLock again("test-ctrl", url);  // released with its owner
    EXPECT_TRUE(again.acquired());
}

TEST(Realtime, GrantedOrExplained) {
    const RealtimeResult bad = try_realtime(1000, false);
    EXPECT_FALSE(bad.fifo);
    EXPECT_NE(bad.note.find("outside"), std::string::npos) << bad.note;
    const RealtimeResult r = try_realtime(5, false);
    ASSERT_FALSE(r.note.empty());
    int policy = -1;
    sched_param param{};
    ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &param), 0);
    if (r.fifo) {
        EXPECT_EQ(policy, SCHED_FIFO);
        EXPECT_EQ(param.sched_priority, 5);
        sched_param normal{};
        pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);  // leave the test thread as it was
    } else {
        EXPECT_NE(policy, SCHED_FIFO);
        EXPECT_TRUE(r.note.find("not permitted") != std::string::npos || r.note.find("refused") != std::string::npos) << r.note;
    }
}
