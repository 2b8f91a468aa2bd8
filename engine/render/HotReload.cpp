#include "engine/render/HotReload.h"

#include "engine/platform/Process.h"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace shroud::render {

namespace fs = std::filesystem;

namespace {

fs::file_time_type mtime(const fs::path& p) {
    std::error_code ec;
    const fs::file_time_type t = fs::last_write_time(p, ec);
    return ec ? fs::file_time_type::min() : t;
}

} // namespace

void FileWatcher::watch(const std::vector<fs::path>& files) {
    files_ = files;
    times_.clear();
    for (const fs::path& f : files_) times_.push_back(mtime(f));
    last_ = std::chrono::steady_clock::now();
}

std::vector<fs::path> FileWatcher::poll(std::chrono::milliseconds interval) {
    std::vector<fs::path> changed;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < interval) return changed;
    last_ = now;
    for (size_t i = 0; i < files_.size(); ++i) {
        const fs::file_time_type t = mtime(files_[i]);
        if (t != times_[i]) {
            times_[i] = t;
            changed.push_back(files_[i]);
        }
    }
    return changed;
}

std::vector<fs::path> shader_stage_files(const std::vector<fs::path>& files) {
    static const char* kStages[] = {".vert", ".frag", ".comp", ".geom", ".tesc", ".tese", ".mesh", ".task"};
    std::vector<fs::path> out;
    for (const fs::path& f : files)
        for (const char* ext : kStages)
            if (f.extension() == ext) out.push_back(f);
    return out;
}

ShaderCheck check_shaders(const fs::path& shaderc, const std::vector<fs::path>& files,
                          const fs::path& include_dir, std::chrono::milliseconds timeout) {
    ShaderCheck result;
    if (files.empty()) {
        result.ok = true;
        result.exit_code = 0;
        return result;
    }
    if (shaderc.empty()) {
        result.output = "shroud-shaderc was not found (set SHROUD_SHADERC); shaders are not reloaded\n";
        return result;
    }
    std::vector<std::string> args = {shaderc.string(), "-I", include_dir.string()};
    for (const fs::path& f : files) args.push_back(f.string());
    const platform::ProcessResult run = platform::run_process(args, timeout);
    result.output = run.output;
    if (!run.started) {
        result.output = "cannot execute shroud-shaderc\n" + result.output;
        return result;
    }
    result.exit_code = run.exit_code;
    result.signal = run.signal;
    if (run.signal != 0)
        result.output += run.timed_out ? "shroud-shaderc timed out and was stopped\n"
                                       : "shroud-shaderc crashed (signal " + std::to_string(run.signal) +
                                             ": " + strsignal(run.signal) + ")\n";
    result.ok = result.exit_code == 0;
    return result;
}

fs::path find_shaderc(const fs::path& executable, const fs::path& fallback) {
    std::error_code ec;
    if (const char* env = std::getenv("SHROUD_SHADERC"); env && *env && fs::exists(env, ec)) return env;
    if (!executable.empty()) {
        const fs::path dir = fs::absolute(executable, ec).parent_path();
        for (const fs::path& p : {dir / "shroud-shaderc", dir / "../tools/shaderc/shroud-shaderc"})
            if (fs::exists(p, ec)) return fs::weakly_canonical(p, ec);
    }
    if (!fallback.empty() && fs::exists(fallback, ec)) return fallback;
    return {};
}

} // namespace shroud::render
