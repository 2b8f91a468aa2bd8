#include "engine/platform/Process.h"
#include "engine/platform/Signals.h"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace shroud::platform {

ProcessResult run_process(const std::vector<std::string>& args, std::chrono::milliseconds timeout, bool search_path,
                          const ProcessLimits& limits) {
    ProcessResult result;
    if (args.empty()) {
        result.output = "run_process: no program given\n";
        return result;
    }
    // Everything is built before fork(): the child only calls async-signal-safe functions.
    std::vector<std::string> copy = args;
    std::vector<char*> argv;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);

    int pipefd[2] = {-1, -1};
    int started[2] = {-1, -1}; // closed on exec: EOF without data means the program started
    if (::pipe2(pipefd, O_CLOEXEC) != 0 || ::pipe2(started, O_CLOEXEC) != 0) {
        result.output = std::string("cannot create a pipe for ") + args[0] + ": " + std::strerror(errno) + "\n";
        for (int fd : {pipefd[0], pipefd[1]})
            if (fd >= 0) ::close(fd);
        return result;
    }
    const pid_t pid = ::fork();
    if (pid < 0) {
        for (int fd : {pipefd[0], pipefd[1], started[0], started[1]}) ::close(fd);
        result.output = std::string("cannot fork for ") + args[0] + ": " + std::strerror(errno) + "\n";
        return result;
    }
    if (pid == 0) {
        ::setpgid(0, 0); // its own process group: a time-out ends what it started too
        reset_quit_handlers_in_child();
        ::dup2(pipefd[1], STDOUT_FILENO);
        ::dup2(pipefd[1], STDERR_FILENO);
        if (limits.address_space_bytes) {
            const rlimit as{limits.address_space_bytes, limits.address_space_bytes};
            ::setrlimit(RLIMIT_AS, &as);
        }
        if (limits.cpu_seconds) {
            const rlimit cpu{limits.cpu_seconds, limits.cpu_seconds + 1};
            ::setrlimit(RLIMIT_CPU, &cpu);
        }
        if (search_path)
            ::execvp(argv[0], argv.data());
        else
            ::execv(argv[0], argv.data());
        const int e = errno;
        (void)!::write(started[1], &e, sizeof e);
        ::_exit(127);
    }
    ::setpgid(pid, pid); // also from here, so the group exists before any kill below
    ::close(pipefd[1]);
    ::close(started[1]);
    int exec_errno = 0;
    ssize_t got;
    while ((got = ::read(started[0], &exec_errno, sizeof exec_errno)) < 0 && errno == EINTR) {
    }
    ::close(started[0]);
    result.started = got == 0;
    if (!result.started)
        result.output = std::string("cannot execute ") + args[0] + ": " + std::strerror(exec_errno) + "\n";

    const auto deadline = std::chrono::steady_clock::now() + timeout;
    char buf[4096];
    for (;;) {
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            ::kill(-pid, SIGKILL);
            result.timed_out = true;
            break;
        }
        pollfd pfd{pipefd[0], POLLIN, 0};
        const int r = ::poll(&pfd, 1, static_cast<int>(left.count()));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) continue;
        const ssize_t n = ::read(pipefd[0], buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break; // EOF: the child closed its end (exited)
        if (result.output.size() < kMaxProcessOutput) {
            result.output.append(buf, std::min(static_cast<size_t>(n), kMaxProcessOutput - result.output.size()));
            if (result.output.size() == kMaxProcessOutput) result.output += "\n[output cut at 1 MiB]\n";
        }
    }
    ::close(pipefd[0]);
    // The output is closed, but the program may run on (it closed its stdout): wait for it until the
    // deadline too, then end its group.
    int status = 0;
    for (;;) {
        const pid_t r = ::waitpid(pid, &status, result.timed_out ? 0 : WNOHANG);
        if (r == pid) break;
        if (r < 0 && errno != EINTR) break;
        if (r == 0 && std::chrono::steady_clock::now() >= deadline) {
            ::kill(-pid, SIGKILL);
            result.timed_out = true;
            continue;
        }
        if (r == 0) ::usleep(2000);
    }
    if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
    return result;
}

} // namespace shroud::platform
