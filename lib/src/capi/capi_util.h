// Helpers for the extern "C" shim: no exception crosses the C boundary, and every handle keeps a readable
// message of its last error.
#pragma once

#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <new>
#include <stdexcept>
#include <string>

#include "config/data_files.h"
#include "cheetahrpc/common.h"
#include "heuristics/heuristic_params.h"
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

// Copies a message into a caller's buffer err[errlen], NUL-terminated and truncated; nothing when err is NULL.
inline void copy_message(const std::string& msg, char* err, std::size_t errlen) {
  if (!err || errlen == 0) return;
  const std::size_t n = msg.size() < errlen - 1 ? msg.size() : errlen - 1;
  std::memcpy(err, msg.data(), n);
  err[n] = '\0';
}

// A robot file for a new handle: CHEETAH_ERR_FILE when it cannot be opened, ModelError (CHEETAH_ERR_PARSE) when
// it is malformed.
// The shipped files a params struct's _default() names: found once through the data search path
// (config/data_files.h: next to the program or library, then the install folder), kept for the process's life.
inline const char* default_robot_file() {
  static const std::string path = config::find_data_file("robots", "mini_cheetah");
  return path.c_str();
}
inline const char* default_rpc_file() {
  static const std::string path = config::find_data_file("rpc", "rpc");
  return path.c_str();
}
inline const char* default_heuristics_file() {
  static const std::string path = config::find_data_file("heuristics", "mini_cheetah");
  return path.c_str();
}

// An options struct's `heuristics` list (NULL: the file's own `enabled` list stays) applied to *hp; a bad list
// is CHEETAH_ERR_INVALID_ARGUMENT with the parser's message (it names the valid names).
inline void apply_heuristics_option(const char* spec, HeuristicParams* hp) {
  if (!spec) return;
  try {
    hp->enabled = parse_heuristic_set(spec);
  } catch (const std::invalid_argument& e) {
    throw StatusError(CHEETAH_ERR_INVALID_ARGUMENT, std::string("options.heuristics: ") + e.what());
  }
}

inline RobotModel load_robot_file(const char* path) {
  if (!std::ifstream(path).good()) throw StatusError(CHEETAH_ERR_FILE, std::string(path) + ": cannot open robot file");
  return load_robot_model(path);
}

// The body of a cheetah_<thing>_create(..., err, errlen): guarded without a handle, the message of a failure
// copied to err ("" on success); a constructor's std::invalid_argument is an argument error.
template <class Body>
cheetah_status create_guarded(char* err, std::size_t errlen, Body&& body) noexcept {
  HandleBase scratch;
  const cheetah_status s = guarded(&scratch, [&] {
    require(err != nullptr || errlen == 0, CHEETAH_ERR_NULL_ARGUMENT, "err is NULL but errlen is not 0");
    try {
      return body();
    } catch (const std::invalid_argument& e) {
      throw StatusError(CHEETAH_ERR_INVALID_ARGUMENT, e.what());
    }
  });
  copy_message(s == CHEETAH_OK ? std::string() : scratch.last_error, err, errlen);
  return s;
}

}  // namespace cheetah::capi
