#include "Spawn.h"

#include "engine/vk/Png.h"

#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace shroud::test {

Child spawn(const std::vector<std::string>& args, const std::vector<std::string>& env, const std::string& dir,
            const std::string& tag) {
    Child c;
    c.out_path = dir + "/" + tag + ".stdout";
    c.err_path = dir + "/" + tag + ".stderr";
    std::vector<std::string> envs;
    for (char** e = environ; *e; ++e) envs.push_back(*e);
    for (const std::string& e : env) {
        const std::string name = e.substr(0, e.find('=') + 1);
        std::erase_if(envs, [&](const std::string& x) { return x.rfind(name, 0) == 0; });
        envs.push_back(e);
    }
    std::vector<std::string> a = args;
    std::vector<char*> argv, envp;
    for (std::string& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    for (std::string& s : envs) envp.push_back(s.data());
    envp.push_back(nullptr);
    const int out = ::open(c.out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int err = ::open(c.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    c.pid = ::fork();
    if (c.pid == 0) {
        ::dup2(out, STDOUT_FILENO);
        ::dup2(err, STDERR_FILENO);
        ::execve(argv[0], argv.data(), envp.data());
        ::_exit(127);
    }
    ::close(out);
    ::close(err);
    return c;
}

Exit wait(Child& c, std::chrono::seconds timeout) {
    Exit e;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    for (;;) {
        const pid_t r = ::waitpid(c.pid, &status, WNOHANG);
        if (r == c.pid) break;
        if (std::chrono::steady_clock::now() > deadline) {
            ::kill(c.pid, SIGKILL);
            ::waitpid(c.pid, &status, 0);
            e.timed_out = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!e.timed_out && WIFEXITED(status)) e.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
    e.out = read_file(c.out_path);
    e.err = read_file(c.err_path);
    c.pid = -1;
    return e;
}

Exit run(const std::vector<std::string>& args, const std::vector<std::string>& env, const std::string& dir,
         const std::string& tag, std::chrono::seconds timeout) {
    Child c = spawn(args, env, dir, tag);
    return wait(c, timeout);
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

bool wait_for(const std::string& path, const std::function<bool(const std::string&)>& pred,
              std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        if (pred(read_file(path))) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return pred(read_file(path));
}

std::string temp_dir(const std::string& name) {
    const char* base = std::getenv("TEST_TMPDIR");
    const std::filesystem::path dir =
        std::filesystem::path(base && *base ? base : std::filesystem::temp_directory_path().string()) /
        ("shroud_app_" + std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

bool png_stats(const std::string& path, double* mean, double* variance, uint32_t* w, uint32_t* h) {
    uint32_t pw = 0, ph = 0;
    std::vector<uint8_t> rgba;
    std::string error;
    if (!vk::read_png(path, &pw, &ph, &rgba, &error)) return false;
    double sum = 0, sq = 0;
    const size_t n = size_t(pw) * ph;
    for (size_t i = 0; i < n; ++i) {
        const double l = 0.2126 * rgba[i * 4] + 0.7152 * rgba[i * 4 + 1] + 0.0722 * rgba[i * 4 + 2];
        sum += l;
        sq += l * l;
    }
    *mean = n ? sum / double(n) : 0;
    *variance = n ? sq / double(n) - *mean * *mean : 0;
    if (w) *w = pw;
    if (h) *h = ph;
    return true;
}

bool have_program(const char* name) {
    const char* path = std::getenv("PATH");
    std::stringstream ss(path ? path : "");
    std::string dir;
    while (std::getline(ss, dir, ':'))
        if (!dir.empty() && ::access((dir + "/" + name).c_str(), X_OK) == 0) return true;
    return false;
}

} // namespace shroud::test
