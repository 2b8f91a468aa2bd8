#include "engine/render/HotReload.h"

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
    // Arguments are built before fork(): the child only calls async-signal-safe functions.
    std::vector<std::string> args = {shaderc.string(), "-I", include_dir.string()};
    for (const fs::path& f : files) args.push_back(f.string());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);

    int pipefd[2];
    if (::pipe2(pipefd, O_CLOEXEC) != 0) {
        result.output =
            std::string("cannot create a pipe for shroud-shaderc: ") + std::strerror(errno) + "\n";
        return result;
    }
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(pipefd[0]);
        ::close(pipefd[1]);
        result.output = std::string("cannot fork shroud-shaderc: ") + std::strerror(errno) + "\n";
        return result;
    }
    if (pid == 0) {
        ::dup2(pipefd[1], STDOUT_FILENO);
        ::dup2(pipefd[1], STDERR_FILENO);
        ::execv(argv[0], argv.data());
        static const char msg[] = "cannot execute shroud-shaderc\n";
        (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
        ::_exit(127);
    }
    ::close(pipefd[1]);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    char buf[4096];
    bool killed = false;
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            ::kill(pid, SIGKILL);
            killed = true;
            break;
        }
        pollfd pfd{pipefd[0], POLLIN, 0};
        const int r = ::poll(&pfd, 1, static_cast<int>(left.count()));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) continue;
        const ssize_t n = ::read(pipefd[0], buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break; // EOF: the child closed its end (exited)
        result.output.append(buf, static_cast<size_t>(n));
    }
    ::close(pipefd[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) {
        result.signal = WTERMSIG(status);
        result.output += killed ? "shroud-shaderc timed out and was stopped\n"
                                : "shroud-shaderc crashed (signal " + std::to_string(result.signal) + ": " +
                                      strsignal(result.signal) + ")\n";
    }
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
