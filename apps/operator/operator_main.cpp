// cheetah-operator: publishes the operator command on OPERATOR_CMD at the configured rate (50 Hz) from a
// script, the keyboard or a gamepad.  Parse args -> create the source -> publish loop -> final stop.
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <unistd.h>

#include <lcm/lcm-cpp.hpp>

#include "config/data_files.h"
#include "apps/common/cli_args.h"
#include "apps/common/clock.h"
#include "apps/common/periodic_loop.h"
#include "apps/common/rate_limited_log.h"
#include "apps/common/stop_signals.h"
#include "apps/common/validated_subscription.h"
#include "apps/operator/command_message.h"
#include "apps/operator/command_sources.h"
#include "apps/operator/operator_config.h"
#include "apps/operator/yaml_fields.h"

namespace {

using namespace cheetah;
using namespace cheetah::operator_app;

constexpr const char* kProgram = "cheetah-operator";
constexpr int kFinalStandMessages = 10;  // 0.2 s at 50 Hz, so a lost datagram or two cannot drop the stop

const char* const kUsage =
    "usage: cheetah-operator (--script FILE | --keyboard | --gamepad /dev/input/jsN) [options]\n"
    "  --script FILE    play a command script (timed velocity, gait and mode commands)\n"
    "  --keyboard       drive from the terminal's keys (the key map is printed at start)\n"
    "  --gamepad DEV    drive from a joystick device, e.g. /dev/input/js0\n"
    "  --limits NAME|FILE  command ranges, rate, key steps, gamepad map (default limits: config/operator/limits.yaml)\n"
    "  --lcm-url URL    LCM URL (default udpm://239.255.76.67:7667?ttl=0)\n"
    "  --sim-time       run the script on the simulator clock (SIM_TRUTH utime) instead of the wall clock\n"
    "  -h, --help       print this help and exit\n"
    "Publishes OPERATOR_CMD; prints READY when publishing; exits at the end of a script after a final\n"
    "stop-and-stand command, on q (keyboard), the quit button, SIGINT or SIGTERM.\n";

struct Options {
    std::string script, gamepad, limits = "limits", lcm_url;
    bool keyboard = false, sim_time = false;
};

Options parse_options(int argc, char** argv) {
    apps::CliArgs args(argc, argv);
    Options o;
    o.script = args.value("--script").value_or("");
    o.gamepad = args.value("--gamepad").value_or("");
    o.keyboard = args.flag("--keyboard");
    o.limits = args.value("--limits").value_or(o.limits);
    o.sim_time = args.flag("--sim-time");
    o.lcm_url = args.lcm_url();
    args.finish();
    const int sources = (o.script.empty() ? 0 : 1) + (o.gamepad.empty() ? 0 : 1) + (o.keyboard ? 1 : 0);
    if (sources != 1) throw apps::CliError("give exactly one of --script FILE, --keyboard, --gamepad DEV");
    if (o.sim_time && o.script.empty()) throw apps::CliError("--sim-time only applies to --script");
    return o;
}

std::unique_ptr<CommandSource> make_source(const Options& o, const OperatorConfig& config) {
    if (!o.script.empty()) return std::make_unique<ScriptSource>(CommandScript::load_file(config::find_data_file("operator", o.script)), o.script);
    if (o.keyboard) return std::make_unique<KeyboardSource>(config);
    return std::make_unique<GamepadSource>(config, o.gamepad);
}

int run(const Options& o, apps::StopSignals& stop) {
    const OperatorConfig config = load_operator_config(config::find_data_file("operator", o.limits));
    lcm::LCM lcm(o.lcm_url);
    if (!lcm.good()) throw std::runtime_error("cannot open LCM at " + o.lcm_url);
    std::unique_ptr<CommandSource> source = make_source(o, config);

    apps::RateLimitedLog log(kProgram, 2.0);
    int64_t sim_start_us = -1, sim_now_us = -1;
    std::unique_ptr<apps::ValidatedSubscription<sim_truth_t>> truth;
    if (o.sim_time) {
        truth = std::make_unique<apps::ValidatedSubscription<sim_truth_t>>(
            lcm, "SIM_TRUTH",
            [&](const sim_truth_t& m) {
                if (sim_start_us < 0) sim_start_us = m.utime;
                sim_now_us = m.utime;
            },
            &log);
    }

    CommandMessageBuilder builder;
    OperatorCommand cmd;
    apps::PeriodicLoop loop(static_cast<int64_t>(1e9 / config.publish_rate_hz));
    const bool interactive = source->interactive();
    if (interactive && o.keyboard) std::printf("%s\n", keyboard_help());
    std::printf("READY %s publishing %s at %.0f Hz from %s on %s\n", kProgram, kOperatorChannel, config.publish_rate_hz,
                source->describe().c_str(), o.lcm_url.c_str());
    std::fflush(stdout);

    const int64_t start_ns = apps::monotonic_ns();
    bool finished = false;
    while (!stop.requested() && !finished) {
        loop.wait_next();
        while (lcm.handleTimeout(0) > 0) {
        }
        const double t_s = o.sim_time ? (sim_start_us < 0 ? 0.0 : (sim_now_us - sim_start_us) * 1e-6)
                                      : (apps::monotonic_ns() - start_ns) * 1e-9;
        OperatorCommand next = cmd;
        try {
            finished = !source->update(t_s, &next);
        } catch (const std::runtime_error& e) {
            // Input lost: stop the robot, then report.
            const operator_command_t last = builder.build(stop_and_stand(cmd), apps::wall_utime_us());
            for (int i = 0; i < kFinalStandMessages; ++i) lcm.publish(kOperatorChannel, &last);
            throw;
        }
        bool clamped = false;
        const std::string refused = clamp_command(config, &next, &clamped);
        if (!refused.empty()) throw std::runtime_error("refusing command: " + refused);
        if (clamped) log.log("command clamped to the limits of %s", o.limits.c_str());
        cmd = next;
        const operator_command_t msg = builder.build(cmd, apps::wall_utime_us());
        lcm.publish(kOperatorChannel, &msg);
        if (interactive && loop.ticks_total() % 5 == 0) {
            std::printf("\r%s  seq %lld\033[K", describe(cmd).c_str(), static_cast<long long>(msg.seq));
            std::fflush(stdout);
        }
    }

    // Last word: zero velocity, stand (an e-stop stays an e-stop).
    const OperatorCommand final_cmd = stop_and_stand(cmd);
    for (int i = 0; i < kFinalStandMessages; ++i) {
        loop.wait_next();
        const operator_command_t msg = builder.build(final_cmd, apps::wall_utime_us());
        lcm.publish(kOperatorChannel, &msg);
    }
    if (interactive) std::printf("\n");
    std::fprintf(stderr, "%s: %s after %.1f s, %lld messages, last seq %lld; sent stop-and-stand (%s)\n", kProgram,
                 finished ? "finished" : "stopped", (apps::monotonic_ns() - start_ns) * 1e-9,
                 static_cast<long long>(builder.next_seq()), static_cast<long long>(builder.next_seq() - 1),
                 mode_name(final_cmd.estop ? Mode::damping : final_cmd.mode));
    if (truth && truth->counters().bad_total() > 0) {
        std::fprintf(stderr, "%s: ignored %ld bad SIM_TRUTH messages\n", kProgram, truth->counters().bad_total());
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (cheetah::apps::help_requested(argc, argv)) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    try {
        cheetah::apps::StopSignals stop;
        const Options o = parse_options(argc, argv);
        return run(o, stop);
    } catch (const cheetah::apps::CliError& e) {
        return cheetah::apps::usage_error(kProgram, e.what(), kUsage);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: error: %s\n", kProgram, e.what());
        return 1;
    }
}
