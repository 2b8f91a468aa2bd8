// Hot reload: notices edited graph and shader files. What they compile runs in the compiler child
// (engine/shader/ShaderCompiler.h), off the frame loop (game/LiveGraph.h).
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

} // namespace shroud::render
