// A typed LCM subscription that never lets a bad message through and never crashes on one.
//
// Every message on the channel is decoded from the raw bytes into a preallocated scratch message; one that
// does not decode (wrong fingerprint, truncated, trailing bytes) or that the validator rejects (by default
// `message_problem()` of lcm_validate.h: non-finite values, out-of-range fields) is counted and reported
// through the rate-limited log, and the handler is not called.  Good messages reach the handler as a const
// reference, valid only during the call.
//
//   RateLimitedLog log("cheetah-ctrl");
//   ValidatedSubscription<imu_t> imu(lcm, "SIM_IMU", [&](const imu_t& m) { latest_imu = m; }, &log);
//   ... lcm.handleTimeout(1) ...
//   status.bad_messages = imu.counters().bad_total();
//
// Fixed-size types decode without allocation; types with strings or arrays reuse the scratch's storage.
#pragma once

#include <exception>
#include <functional>
#include <string>
#include <utility>

#include <lcm/lcm-cpp.hpp>

#include "apps/common/lcm_validate.h"
#include "apps/common/rate_limited_log.h"

namespace cheetah {
namespace apps {

struct MessageCounters {
    long received = 0;                  // every message seen on the channel
    long accepted = 0;                  // passed to the handler
    long bad_decode = 0;                // could not be decoded as the type
    long bad_value = 0;                 // decoded, refused by the validator
    const char* last_problem = nullptr; // reason of the last refusal (static string)
    long bad_total() const { return bad_decode + bad_value; }
};

template <class Msg>
class ValidatedSubscription {
public:
    using Handler = std::function<void(const Msg&)>;
    // Returns nullptr for a good message, else a static reason.
    using Validator = const char* (*)(const Msg&);

    // `log` may be null (silent counting); it must outlive the subscription, as must `lcm`.
    ValidatedSubscription(lcm::LCM& lcm, std::string channel, Handler handler, RateLimitedLog* log = nullptr,
                          Validator validator = &default_validator)
        : lcm_(lcm), channel_(std::move(channel)), handler_(std::move(handler)), log_(log), validator_(validator) {
        subscription_ = lcm_.subscribeFunction(channel_, &ValidatedSubscription::on_raw, this);
    }
    ~ValidatedSubscription() {
        if (subscription_) lcm_.unsubscribe(subscription_);
    }
    ValidatedSubscription(const ValidatedSubscription&) = delete;
    ValidatedSubscription& operator=(const ValidatedSubscription&) = delete;

    const MessageCounters& counters() const { return counters_; }
    const std::string& channel() const { return channel_; }

    // The decode-validate-dispatch step on raw bytes (what the LCM callback runs; also usable directly).
    void deliver(const void* data, int size) {
        ++counters_.received;
        int used = -1;
        try {
            if (!raw_problem(&scratch_, data, size)) used = scratch_.decode(data, 0, size);
        } catch (const std::exception&) {
            // LCM's generated decoders check a string's length against the buffer but not its sign: a negative
            // length throws std::length_error from std::string::assign.  Undecodable, like any other.
            used = -1;
        }
        if (used < 0 || used != size) {
            ++counters_.bad_decode;
            counters_.last_problem = "does not decode as the channel's type";
            report();
            return;
        }
        const char* problem = validator_ ? validator_(scratch_) : nullptr;
        if (problem) {
            ++counters_.bad_value;
            counters_.last_problem = problem;
            report();
            return;
        }
        ++counters_.accepted;
        if (handler_) handler_(scratch_);
    }

private:
    static const char* default_validator(const Msg& m) { return message_problem(m); }

    static void on_raw(const lcm::ReceiveBuffer* rbuf, const std::string&, ValidatedSubscription* self) {
        self->deliver(rbuf->data, static_cast<int>(rbuf->data_size));
    }

    void report() {
        if (log_) {
            log_->log("ignored bad message on %s: %s (%ld bad so far)", channel_.c_str(), counters_.last_problem,
                      counters_.bad_total());
        }
    }

    lcm::LCM& lcm_;
    std::string channel_;
    Handler handler_;
    RateLimitedLog* log_;
    Validator validator_;
    lcm::Subscription* subscription_ = nullptr;
    Msg scratch_{};
    MessageCounters counters_;
};

}  // namespace apps
}  // namespace cheetah
