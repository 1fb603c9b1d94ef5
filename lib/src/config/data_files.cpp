#include "config/data_files.h"

#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>

#include "config/config_reader.h"

#ifndef CHEETAH_DATA_DIR
#define CHEETAH_DATA_DIR "/usr/local/share/cheetahrpc/config"
#endif

namespace cheetah::config {
namespace {

bool is_dir(const std::string& p) {
  struct stat st;
  return !p.empty() && ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
bool is_file(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string executable_folder() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  return parent_folder(std::string(buf, static_cast<std::size_t>(n)));
}

std::string library_folder() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&find_data_file), &info) == 0 || !info.dli_fname) return "";
  char resolved[4096];
  if (!::realpath(info.dli_fname, resolved)) return "";
  return parent_folder(resolved);
}

}  // namespace

std::vector<std::string> data_search_path() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("CHEETAH_CONFIG_DIR"); env && *env) candidates.emplace_back(env);
  for (const std::string& base : {executable_folder(), library_folder()}) {
    if (base.empty()) continue;
    candidates.push_back(base + "/../share/cheetahrpc/config");  // installed: PREFIX/bin, PREFIX/lib
    candidates.push_back(base + "/../../config");                // source tree: build/bin, build/lib
  }
  candidates.emplace_back(CHEETAH_DATA_DIR);
  candidates.emplace_back("config");
  std::vector<std::string> out;
  for (std::string c : candidates) {
    char resolved[4096];
    if (c != "config" && ::realpath(c.c_str(), resolved)) c = resolved;  // ./config stays relative
    bool seen = false;
    for (const auto& o : out) seen = seen || o == c;
    if (!seen && is_dir(c)) out.push_back(c);
  }
  return out;
}

std::string find_data_file(const std::string& kind, const std::string& name) {
  const bool explicit_path =
      name.find('/') != std::string::npos || (name.size() >= 5 && name.compare(name.size() - 5, 5, ".yaml") == 0);
  if (explicit_path || name.empty()) return name;
  const std::string rel = kind + "/" + name + ".yaml";
  const std::vector<std::string> path = data_search_path();
  for (const auto& dir : path)
    if (is_file(dir + "/" + rel)) return dir + "/" + rel;
  return (path.empty() ? std::string("config") : path.front()) + "/" + rel;
}

}  // namespace cheetah::config
