// Command-line parsing shared by the processes: `--name value`, `--name=value` and bare `--flag`, with the
// common `--lcm-url URL`.  Values are checked at the door: a number that does not parse, is not finite, or is
// outside its range throws CliError with a message naming the flag, which main prints as one line before
// exiting non-zero.  `finish()` refuses any argument nobody asked for, so typos do not pass silently.
//
//   cheetah::apps::CliArgs args(argc, argv);
//   const std::string url = args.lcm_url();
//   const double rate_hz = args.number("--rate", 50.0, 1.0, 1000.0);
//   const bool lockstep = args.flag("--lockstep");
//   args.finish();
//
// The shared `--help` convention: `--help` or `-h` prints the usage (every option, one line each) on stdout and
// exits 0; a CliError prints "program: message" and the usage on stderr and exits 2 (usage_error()).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cheetah {
namespace apps {

// LCM stays on this host unless a TTL above 0 is asked for.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

class CliError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Returns an empty string when `url` is a usable LCM URL (udpm://, memq://, file://, tcpq://; a udpm ttl
// must be an integer 0..255), otherwise the reason.
std::string lcm_url_problem(const std::string& url);

class CliArgs {
public:
    CliArgs(int argc, const char* const* argv);

    const std::string& program() const { return program_; }
    // True (and consumed) when the bare flag is present.  `--flag=x` is an error.
    bool flag(const std::string& name);
    // The value of `--name V` or `--name=V` (consumed), nullopt when absent; throws when the value is missing.
    std::optional<std::string> value(const std::string& name);
    // A finite number within [min, max]; `fallback` when absent.
    double number(const std::string& name, double fallback, double min, double max);
    long integer(const std::string& name, long fallback, long min, long max);
    // Every value of a repeatable `--name V` / `--name=V`, in command-line order (all consumed).
    std::vector<std::string> values(const std::string& name);
    // One of `allowed`; `fallback` when absent; anything else throws naming the choices.
    std::string choice(const std::string& name, const std::string& fallback, const std::vector<std::string>& allowed);
    // `--name [V]`: nullopt when absent, `bare` when given without a value (last argument, or the next one
    // starts with '-'), else V as a finite number within [min, max].
    std::optional<double> optional_number(const std::string& name, double bare, double min, double max);
    // Of mutually exclusive bare flags (e.g. --realtime / --lockstep), the one given last; nullopt when none.
    std::optional<std::string> last_flag_of(const std::vector<std::string>& names);
    // `NAME URL` validated with lcm_url_problem(); nullopt when absent.
    std::optional<std::string> lcm_url_value(const std::string& name);
    // `--lcm-url URL`, default kDefaultLcmUrl, validated with lcm_url_problem().
    std::string lcm_url();
    // `--plant-url URL`: the LCM URL of the simulated motors' link (SIM_LEG_*, LEG_TORQUE_*), validated the
    // same way; `bus` (the --lcm-url) when absent, so that by hand one URL carries everything.
    std::string plant_url(const std::string& bus);
    // Throws CliError naming the first argument that no call above consumed.
    void finish() const;

private:
    double checked_number(const std::string& name, const std::string& text, double min, double max) const;

    std::string program_;
    std::vector<std::string> args_;
    std::vector<bool> used_;
};

// True when any argument is `--help` or `-h`: main then prints its usage on stdout and returns 0.
bool help_requested(int argc, const char* const* argv);
// Prints "program: message" and `usage` on stderr; returns 2, the exit code for bad usage.
int usage_error(const std::string& program, const std::string& message, const std::string& usage);

// Parses a whole string as a finite double; nullopt otherwise (empty, trailing junk, nan, inf).
std::optional<double> parse_finite_double(const std::string& text);

}  // namespace apps
}  // namespace cheetah
