#include "apps/common/rate_limited_log.h"

#include <cstdarg>

#include "apps/common/clock.h"

namespace cheetah {
namespace apps {

RateLimitedLog::RateLimitedLog(std::string prefix, double min_interval_s, std::FILE* out)
    : prefix_(std::move(prefix)),
      min_interval_ns_(static_cast<int64_t>((min_interval_s > 0 ? min_interval_s : 0.0) * 1e9)),
      out_(out) {}

bool RateLimitedLog::log(const char* fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    const bool printed = vlog_at(monotonic_ns(), fmt, ap);
    va_end(ap);
    return printed;
}

bool RateLimitedLog::log_at(int64_t now_ns, const char* fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    const bool printed = vlog_at(now_ns, fmt, ap);
    va_end(ap);
    return printed;
}

bool RateLimitedLog::vlog_at(int64_t now_ns, const char* fmt, va_list ap) {
    if (printed_any_ && now_ns - last_print_ns_ < min_interval_ns_) {
        ++suppressed_since_print_;
        ++suppressed_total_;
        return false;
    }
    char text[512];
    std::vsnprintf(text, sizeof(text), fmt, ap);
    if (suppressed_since_print_ > 0) {
        std::fprintf(out_, "%s: %s (+%ld suppressed)\n", prefix_.c_str(), text, suppressed_since_print_);
    } else {
        std::fprintf(out_, "%s: %s\n", prefix_.c_str(), text);
    }
    std::fflush(out_);
    printed_any_ = true;
    last_print_ns_ = now_ns;
    suppressed_since_print_ = 0;
    ++printed_total_;
    return true;
}

}  // namespace apps
}  // namespace cheetah
