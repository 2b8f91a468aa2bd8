// Hot reload: notices edited graph and shader files, and checks shaders in a child process before the
// running program compiles them.
//
// glslang has open crash reports on short malformed inputs, so a shader that is being edited must not
// reach the in-process compiler unchecked: check_shaders() runs the `shroud-shaderc` tool on the files
// (fork + exec) and only a child that exits 0 lets the caller rebuild. A child that fails, crashes or
// hangs is reported with its output, and the running graph stays.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace shroud::render {

// Polls modification times (no inotify: works on every file system, costs one stat per file).
class FileWatcher {
  public:
    // Replaces the watched set; the current times become the baseline (no change is reported for them).
    void watch(const std::vector<std::filesystem::path>& files);
    // Returns the files whose modification time or existence changed since the last poll or watch().
    // Does nothing (returns an empty list) until `interval` passed since the previous poll.
    std::vector<std::filesystem::path>
    poll(std::chrono::milliseconds interval = std::chrono::milliseconds(250));
    const std::vector<std::filesystem::path>& files() const { return files_; }

  private:
    std::vector<std::filesystem::path> files_;
    std::vector<std::filesystem::file_time_type> times_; // min() when the file did not exist
    std::chrono::steady_clock::time_point last_{};
};

struct ShaderCheck {
    bool ok = false;    // the child exited 0
    int exit_code = -1; // the child's exit status, or -1 when it did not exit normally
    int signal = 0;     // the signal that ended it (a crash), 0 if none
    std::string output; // its stdout and stderr: `file:line: error: message` lines
};

// Shader stage files (.vert, .frag, .comp, ...) among `files` (which may include headers).
std::vector<std::filesystem::path> shader_stage_files(const std::vector<std::filesystem::path>& files);

// Compiles `files` with `shaderc` (the shroud-shaderc executable) in a child process, includes resolved
// against `include_dir`. Kills the child after `timeout`. Never throws, never crashes the caller.
ShaderCheck check_shaders(const std::filesystem::path& shaderc,
                          const std::vector<std::filesystem::path>& files,
                          const std::filesystem::path& include_dir,
                          std::chrono::milliseconds timeout = std::chrono::milliseconds(10000));

// Where shroud-shaderc is: $SHROUD_SHADERC, next to `executable` (or in the build tree's tools/shaderc
// beside it), else `fallback` (a program passes the build path it was compiled with). Empty when none
// of them exists.
std::filesystem::path find_shaderc(const std::filesystem::path& executable,
                                   const std::filesystem::path& fallback = {});

} // namespace shroud::render
