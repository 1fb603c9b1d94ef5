// IPOPT's CPU clocks for cheetah-run: the wall clock instead of getrusage.
//
// IPOPT 3.11 times each of its tasks (TimedTask::Start / End around every KKT factorization, back-solve,
// function evaluation, ...) with Ipopt::CpuTime() and Ipopt::SysTime(), and each of them is a
// getrusage(RUSAGE_SELF) system call: about 19 000 calls per simulated second of a trot, 10% of cheetah-run's
// CPU time (perf; docs/rpc.md, "cheetah-run per simulated second").  Those figures only feed IPOPT's timing
// statistics, which nothing here reads: IPOPT's own max_cpu_time is set to 1e6 s (ipopt_adapter.cpp) and the
// solve budget is a steady-clock deadline in intermediate_callback; the solver thread measures a solve's CPU
// time itself (CLOCK_THREAD_CPUTIME_ID).
//
// libipopt calls both through its PLT, so these definitions in the executable take their place (the dynamic
// linker binds a program's own definition first).  Only this program: the library, cheetah-ctrl and the C
// API's hosts keep IPOPT's clocks.  CpuTime returns the monotonic clock (a vDSO read, no system call), so an
// IPOPT max_cpu_time, if one were ever set, would still stop a solve, on wall time as our own deadline does.
// The results do not depend on it: IPOPT's iterations never read these clocks.
#include <ctime>

namespace Ipopt {

// IpUtils.hpp declares both as `Number CpuTime();` with Number = double (IpTypes.hpp); the symbols are
// _ZN5Ipopt7CpuTimeEv and _ZN5Ipopt7SysTimeEv.
__attribute__((visibility("default"))) double CpuTime() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

__attribute__((visibility("default"))) double SysTime() { return 0.0; }

}  // namespace Ipopt
