// Running another program: an argument vector, never a shell, so no file name can be read as a
// command (`shroud-graph dot -o "x';touch PWNED;'.dot"` is just an odd file name). Its stdout and
// stderr are captured; a child that runs past the timeout is killed.
#pragma once

#include <chrono>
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

// Runs args[0] with arguments args[1..]: a path, or with `search_path` a name looked up in $PATH
// (execvp). Waits for it, at most `timeout`, then kills its process group (the program and what it
// started). Precondition: args is not empty.
ProcessResult run_process(const std::vector<std::string>& args, std::chrono::milliseconds timeout,
                          bool search_path = false);

} // namespace shroud::platform
