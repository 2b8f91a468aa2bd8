// Running another program: an argument vector, never a shell, so no file name can be read as a
// command (`shroud-graph dot -o "x';touch PWNED;'.dot"` is just an odd file name). Its stdout and
// stderr are captured; a child that runs past the timeout is killed.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace shroud::platform {

struct ProcessResult {
    bool started = false;  // the program was found and executed
    int exit_code = -1;    // its exit status, or -1 when it did not exit normally
    int signal = 0;        // the signal that ended it (a crash, or the kill at the timeout), 0 if none
    bool timed_out = false;
    std::string output;    // its stdout and stderr, interleaved as written
    bool ok() const { return started && !timed_out && exit_code == 0; }
};

// What the child may use, set (setrlimit) between fork and exec. 0: no limit.
struct ProcessLimits {
    uint64_t address_space_bytes = 0; // RLIMIT_AS: past it allocations fail (std::bad_alloc)
    uint64_t cpu_seconds = 0;         // RLIMIT_CPU: past it the kernel ends the child, even one whose
                                      // parent is gone (the time-out is the parent's to enforce)
};

// At most this much of a child's output is kept (the rest is read and dropped, with a note), so a
// child that prints without end cannot exhaust the caller's memory.
inline constexpr size_t kMaxProcessOutput = size_t(1) << 20;

// Runs args[0] with arguments args[1..]: a path, or with `search_path` a name looked up in $PATH
// (execvp). Waits for it, at most `timeout`, then kills its process group (the program and what it
// started). Precondition: args is not empty. Safe to call from several threads at once.
ProcessResult run_process(const std::vector<std::string>& args, std::chrono::milliseconds timeout,
                          bool search_path = false, const ProcessLimits& limits = {});

} // namespace shroud::platform
