// A one-line logger that prints at most one line per interval, so a flood of bad messages or a stuck
// peripheral cannot fill the terminal or slow a real-time loop.  Lines that fall inside the interval are
// counted and the next printed line says how many were dropped: "ctrl: bad IMU message (+41 suppressed)".
// Formatting goes into a fixed stack buffer (no allocation); a line is written with one fprintf.
#pragma once

#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <string>

namespace cheetah {
namespace apps {

class RateLimitedLog {
public:
    // `prefix` starts every line ("cheetah-ctrl"); `min_interval_s` >= 0 is the least time between lines.
    RateLimitedLog(std::string prefix, double min_interval_s = 1.0, std::FILE* out = stderr);

    // Prints now if the interval has passed since the last printed line, else counts the line as suppressed.
    // Returns true when printed.
    bool log(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
    // Same with an explicit monotonic time [ns] (tests, or a loop that already read the clock).
    bool log_at(int64_t now_ns, const char* fmt, ...) __attribute__((format(printf, 3, 4)));

    long printed_total() const { return printed_total_; }
    long suppressed_total() const { return suppressed_total_; }

private:
    bool vlog_at(int64_t now_ns, const char* fmt, va_list ap);

    std::string prefix_;
    int64_t min_interval_ns_;
    std::FILE* out_;
    int64_t last_print_ns_ = 0;
    bool printed_any_ = false;
    long suppressed_since_print_ = 0;
    long printed_total_ = 0;
    long suppressed_total_ = 0;
};

}  // namespace apps
}  // namespace cheetah
