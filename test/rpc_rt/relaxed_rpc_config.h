// The shipped RPC config with solver time limits a loaded test machine always meets (the limits are exercised
// by the solver-thread tests; here the point is that the problems solve), written to a temporary file.
#pragma once

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

inline std::string relaxed_rpc_config(const std::string& tag) {
  std::ifstream f("config/rpc/rpc.yaml");
  std::stringstream ss;
  ss << f.rdbuf();
  std::string text = ss.str();
  for (const std::string key : {"max_cpu_time: ", "max_solve_time: "}) {
    const size_t at = text.find(key);
    const size_t end = text.find(' ', at + key.size());
    text.replace(at + key.size(), end - at - key.size(), "10.0");
  }
  const std::string path = "/tmp/cheetah_test_" + tag + "_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << text;
  return path;
}
