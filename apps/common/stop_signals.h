// Stop handling for processes: SIGINT, SIGTERM and SIGHUP become a stop request that the main loop polls.
//
// The signals are blocked (pthread_sigmask) and read through a signalfd, so there is no signal handler and no
// global flag: the request is a readable file descriptor that a loop polls (`requested()`), or waits on
// together with an LCM socket (`fd()`).  Create the StopSignals object in main *before* starting any thread,
// so every thread inherits the blocked mask and the signal is delivered to the signalfd only.
//
//   cheetah::apps::StopSignals stop;            // first thing in main
//   while (!stop.requested()) { ... }           // cheap: one non-blocking read
#pragma once

namespace cheetah {
namespace apps {

class StopSignals {
public:
    // Blocks SIGINT, SIGTERM and SIGHUP in the calling thread and opens the signalfd.
    // Throws std::runtime_error when the signalfd cannot be created.
    StopSignals();
    ~StopSignals();
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

    // True once any of the signals has arrived (latched).  Non-blocking, no allocation.
    bool requested();
    // Number of the first signal received (SIGINT, SIGTERM or SIGHUP), 0 when none yet.
    int signal_number() const { return signal_number_; }
    // The signalfd, readable when a signal is pending: add it to a poll() set to wake up at once.
    int fd() const { return fd_; }
    // Marks a stop as requested from inside the program (e.g. end of a script); latched like a signal.
    void request() { requested_ = true; }

private:
    int fd_ = -1;
    bool requested_ = false;
    int signal_number_ = 0;
};

}  // namespace apps
}  // namespace cheetah
