#include "app/interrupt.h"

#include <signal.h>

#include <atomic>
#include <cstdio>

namespace morph::app {

namespace {

// Lock-free, so the handler may write it (async-signal-safe).
std::atomic<int> gSignal{0};
static_assert(std::atomic<int>::is_always_lock_free);
std::atomic<bool> gReported{false};

extern "C" void onInterrupt(int signal) {
    gSignal.store(signal);
}

}  // namespace

void installInterruptHandlers() {
    struct sigaction action {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    // SA_RESETHAND: the handler runs once; a second signal takes the default action and ends
    // the process at once. SA_RESTART: the system calls in flight carry on.
    action.sa_flags = SA_RESETHAND | SA_RESTART;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

int interruptSignal() {
    return gSignal.load();
}

int interruptedExitCode() {
    return 128 + gSignal.load();
}

int reportInterrupt(const std::string& kept) {
    gReported.store(true);
    const int signal = gSignal.load();
    std::fflush(stdout);
    std::fprintf(stderr, "vkmorph: interrupted by %s: %s\n",
                 signal == SIGTERM ? "SIGTERM" : "SIGINT", kept.c_str());
    return interruptedExitCode();
}

bool interruptReported() {
    return gReported.load();
}

}  // namespace morph::app
