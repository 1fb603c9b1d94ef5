// Where the shipped parameter files are: one search path for every program and the C API defaults, so the
// current folder does not matter.
//
// The search path, first match wins:
//   1. $CHEETAH_CONFIG_DIR (one folder), when set;
//   2. next to the running program: <exe>/../share/cheetahrpc/config (PREFIX/bin when installed) and
//      <exe>/../../config (build/bin in the source tree);
//   3. next to the library: <lib>/../share/cheetahrpc/config (PREFIX/lib) and <lib>/../../config (build/lib);
//   4. the install folder baked in at build time (CHEETAH_DATA_DIR, PREFIX/share/cheetahrpc/config);
//   5. ./config (the current folder, the old behaviour, last).
#pragma once

#include <string>
#include <vector>

namespace cheetah::config {

// The existing folders of the search path, in order.
std::vector<std::string> data_search_path();
// A parameter file of a kind ("robots", "controller", "rpc", "heuristics", "scenarios", "operator",
// "experiments", ...).  An explicit path (contains '/' or ends in .yaml) is returned as given (relative to the
// current folder); a bare name like "mini_cheetah" is looked up as <dir>/<kind>/<name>.yaml through the search
// path.  When no folder has it, the path under the first search folder (or config/<kind>/<name>.yaml) is
// returned so the loader's "cannot open" error names a sensible place.
std::string find_data_file(const std::string& kind, const std::string& name);

}  // namespace cheetah::config
