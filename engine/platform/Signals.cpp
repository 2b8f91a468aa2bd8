#include "engine/platform/Signals.h"

#include <atomic>
#include <csignal>
#include <cstring>

#include <unistd.h>

namespace shroud::platform {

namespace {

// Lock-free, so the handler (on whichever thread the signal lands) and the frame loops may share it.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);
unsigned g_grace_s = 1;

// Async-signal-safe: write, _exit and alarm only.
void on_timer(int) {
    static const char message[] = "shroud: still running a second after the signal; stopping now\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, message, sizeof message - 1);
    const int sig = g_signal.load();
    _exit(128 + (sig ? sig : SIGTERM));
}

void on_quit(int sig) {
    int expected = 0;
    if (!g_signal.compare_exchange_strong(expected, sig)) _exit(128 + sig); // the second one
    alarm(g_grace_s);
}

void handle(int sig, void (*fn)(int)) {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = fn;
    // Neither handler interrupts the other: a SIGTERM inside the SIGINT handler waits for it.
    sigemptyset(&sa.sa_mask);
    sigaddset(&sa.sa_mask, SIGINT);
    sigaddset(&sa.sa_mask, SIGTERM);
    sigaddset(&sa.sa_mask, SIGALRM);
    sa.sa_flags = SA_RESTART;
    sigaction(sig, &sa, nullptr);
}

} // namespace

void install_quit_handlers(unsigned grace_s) {
    g_grace_s = grace_s == 0 ? 1 : grace_s;
    handle(SIGALRM, on_timer);
    handle(SIGINT, on_quit);
    handle(SIGTERM, on_quit);
}

void reset_quit_handlers_in_child() {
    alarm(0);
    signal(SIGALRM, SIG_DFL);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
}

bool quit_requested() {
    return g_signal.load(std::memory_order_relaxed) != 0;
}

int quit_signal() {
    return g_signal.load(std::memory_order_relaxed);
}

} // namespace shroud::platform
