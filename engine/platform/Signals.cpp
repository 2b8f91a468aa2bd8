#include "engine/platform/Signals.h"

#include <csignal>
#include <cstring>

#include <sys/time.h>
#include <unistd.h>

namespace shroud::platform {

namespace {

volatile std::sig_atomic_t g_signal = 0;
unsigned g_grace_ms = 1000;

// Async-signal-safe: _exit, write and setitimer only.
void on_timer(int) {
    static const char message[] = "shroud: still running a second after the signal; stopping now\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, message, sizeof message - 1);
    _exit(128 + (g_signal ? int(g_signal) : SIGTERM));
}

void on_quit(int sig) {
    if (g_signal) _exit(128 + sig); // the second one
    g_signal = sig;
    itimerval t{};
    t.it_value.tv_sec = g_grace_ms / 1000;
    t.it_value.tv_usec = suseconds_t(g_grace_ms % 1000) * 1000;
    setitimer(ITIMER_REAL, &t, nullptr);
}

void handle(int sig, void (*fn)(int)) {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = fn;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(sig, &sa, nullptr);
}

} // namespace

void install_quit_handlers(unsigned grace_ms) {
    g_grace_ms = grace_ms == 0 ? 1 : grace_ms;
    handle(SIGALRM, on_timer);
    handle(SIGINT, on_quit);
    handle(SIGTERM, on_quit);
}

bool quit_requested() {
    return g_signal != 0;
}

int quit_signal() {
    return int(g_signal);
}

} // namespace shroud::platform
