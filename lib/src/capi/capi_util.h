// Helpers for the extern "C" shim: no exception crosses the C boundary, and every handle keeps a readable
// message of its last error.
#pragma once

#include <cmath>
#include <exception>
#include <new>
#include <string>

#include "cheetahrpc/common.h"
#include "model/robot_model.h"

namespace cheetah::capi {

// Every handle struct derives from this so that errors have somewhere to go.
struct HandleBase {
  std::string last_error;
};

// An error with a status code, thrown inside the shim and turned into the return value.
struct StatusError : std::exception {
  cheetah_status status;
  std::string message;
  StatusError(cheetah_status s, std::string m) : status(s), message(std::move(m)) {}
  const char* what() const noexcept override { return message.c_str(); }
};

// Runs body(); maps exceptions to a status and stores the message in `h` (when not NULL).
template <class Body>
cheetah_status guarded(HandleBase* h, Body&& body) noexcept {
  try {
    cheetah_status s = body();
    if (h && s == CHEETAH_OK) h->last_error.clear();
    return s;
  } catch (const StatusError& e) {
    if (h) h->last_error = e.message;
    return e.status;
  } catch (const ModelError& e) {
    if (h) h->last_error = e.what();
    return CHEETAH_ERR_PARSE;
  } catch (const std::bad_alloc&) {
    if (h) h->last_error = "out of memory";
    return CHEETAH_ERR_INTERNAL;
  } catch (const std::exception& e) {
    if (h) h->last_error = e.what();
    return CHEETAH_ERR_INTERNAL;
  } catch (...) {
    if (h) h->last_error = "unknown internal error";
    return CHEETAH_ERR_INTERNAL;
  }
}

inline void require(bool ok, cheetah_status s, const std::string& msg) {
  if (!ok) throw StatusError(s, msg);
}
inline void require_not_null(const void* p, const char* name) {
  if (!p) throw StatusError(CHEETAH_ERR_NULL_ARGUMENT, std::string(name) + " is NULL");
}
inline void require_finite(const double* v, std::size_t n, const char* name) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i]))
      throw StatusError(CHEETAH_ERR_NOT_FINITE, std::string(name) + "[" + std::to_string(i) + "] is not finite");
}

}  // namespace cheetah::capi
