// The LCM side of a process under fuzzing: each subscribed channel through the process's own
// decode-and-validate path (apps/common/validated_subscription.h, the validators of lcm_validate.h) on an
// in-memory LCM, with the handler the target gives.  Input: one selector byte (which channel, modulo the
// count), then the message bytes exactly as they would arrive in a datagram.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "apps/common/validated_subscription.h"
#include "test/fuzz/fuzz_util.h"

namespace cheetah::fuzz {

class LcmProcess {
 public:
  LcmProcess() : lcm_("memq://") {
    if (!lcm_.good()) fail("lcm", "memq:// could not be opened");
  }
  template <class Msg>
  void subscribe(const std::string& channel, std::function<void(const Msg&)> handler) {
    auto sub = std::make_shared<apps::ValidatedSubscription<Msg>>(lcm_, channel, std::move(handler));
    deliver_.push_back([sub](const uint8_t* d, size_t n) {
      sub->deliver(d, static_cast<int>(n));
      const apps::MessageCounters& c = sub->counters();
      if (c.received != c.accepted + c.bad_total()) fail("lcm", "a message was neither accepted nor refused");
    });
    keep_.push_back(sub);
  }
  void run(const uint8_t* data, size_t size) {
    if (size < 1 || deliver_.empty()) return;
    deliver_[data[0] % deliver_.size()](data + 1, size - 1);
  }

 private:
  lcm::LCM lcm_;
  std::vector<std::function<void(const uint8_t*, size_t)>> deliver_;
  std::vector<std::shared_ptr<void>> keep_;
};

}  // namespace cheetah::fuzz
