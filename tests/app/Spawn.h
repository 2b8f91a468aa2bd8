// Runs shroud-rts (or any program) as a child process for the app tests.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <sys/types.h>
#include <vector>

namespace shroud::test {

struct Child {
    pid_t pid = -1;
    std::string out_path, err_path; // the child's stdout and stderr go to these files
};

// Starts `args` (args[0] is the program) with `env` ("NAME=value") added to this process's
// environment, stdout and stderr to files in `dir`.
Child spawn(const std::vector<std::string>& args, const std::vector<std::string>& env, const std::string& dir,
            const std::string& tag);

struct Exit {
    int code = -1; // exit status, -1 if killed by a signal or timed out
    int signal = 0;
    bool timed_out = false;
    std::string out, err;
};

// Waits up to `timeout`, then kills the child.
Exit wait(Child& child, std::chrono::seconds timeout);
// Runs to completion.
Exit run(const std::vector<std::string>& args, const std::vector<std::string>& env, const std::string& dir,
         const std::string& tag, std::chrono::seconds timeout = std::chrono::seconds(300)); // a hang guard

std::string read_file(const std::string& path);
// Polls `path` until `pred(contents)` holds or `timeout` passes.
bool wait_for(const std::string& path, const std::function<bool(const std::string&)>& pred,
              std::chrono::seconds timeout);

// A fresh empty folder under the test temp dir.
std::string temp_dir(const std::string& name);
// Mean and variance of the luminance of a PNG, false when it cannot be read.
bool png_stats(const std::string& path, double* mean, double* variance, uint32_t* w = nullptr,
               uint32_t* h = nullptr);
bool have_program(const char* name); // on PATH

} // namespace shroud::test
