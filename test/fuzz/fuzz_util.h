// What every fuzz target shares: the libFuzzer entry point's signature and the one rule of the targets.
//
// The rule: bad input gets the loader's documented error (its exception type, a false return, a refusal
// counter), never a crash.  A target catches exactly the error type the real callers catch; anything else that
// escapes (std::out_of_range, YAML::Exception, std::logic_error, ...) would end the process in the real program,
// so the target reports it and aborts, and libFuzzer keeps the input as a crash.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#define FUZZ_TARGET extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)

namespace cheetah::fuzz {

inline std::string as_text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

[[noreturn]] inline void fail(const char* target, const char* what) {
  std::fprintf(stderr, "fuzz %s: %s\n", target, what);
  std::abort();
}

// Runs `load`; the loader's own error `Documented` is the expected refusal, any other exception a failure.
template <class Documented, class Load>
void expect_only(const char* target, Load&& load) {
  try {
    load();
  } catch (const Documented&) {
  } catch (const std::exception& e) {
    fail(target, (std::string("undocumented exception escaped: ") + e.what()).c_str());
  } catch (...) {
    fail(target, "non-standard exception escaped");
  }
}

}  // namespace cheetah::fuzz
