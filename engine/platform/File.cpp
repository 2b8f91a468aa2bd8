#include "engine/platform/File.h"

#include <algorithm>
#include <atomic>
#include <iterator>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace shroud::platform {

bool is_within(const std::filesystem::path& path, const std::filesystem::path& folder) {
    const auto [f, p] = std::mismatch(folder.begin(), folder.end(), path.begin(), path.end());
    // An empty last element is the trailing separator of a folder like "/a/b/".
    return f == folder.end() || (std::next(f) == folder.end() && f->empty());
}
namespace {

const char* file_kind(mode_t mode) {
    if (S_ISDIR(mode)) return "a folder";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISSOCK(mode)) return "a socket";
    if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
    return "not a plain file";
}

std::string size_text(uintmax_t bytes) {
    if (bytes >= (uintmax_t(1) << 20) && bytes % (uintmax_t(1) << 20) == 0)
        return std::to_string(bytes >> 20) + " MiB";
    if (bytes >= 1024 && bytes % 1024 == 0) return std::to_string(bytes >> 10) + " KiB";
    return std::to_string(bytes) + " bytes";
}

InputFile open_input(const std::filesystem::path& path, const InputRules& rules, bool keep) {
    namespace fs = std::filesystem;
    InputFile f;
    const auto refuse = [&](InputRefusal why, std::string reason) {
        f.refusal = why;
        f.reason = std::move(reason);
        f.bytes.clear();
        return f;
    };
    std::error_code ec;
    const fs::path absolute = fs::absolute(path, ec);
    if (ec) return refuse(InputRefusal::unreadable, "cannot be resolved: " + ec.message());
    f.canonical = fs::weakly_canonical(absolute, ec);
    if (ec) return refuse(InputRefusal::unreadable, "cannot be resolved: " + ec.message());
    if (!rules.roots.empty() &&
        std::none_of(rules.roots.begin(), rules.roots.end(),
                     [&](const fs::path& root) { return is_within(f.canonical, root); }))
        return refuse(InputRefusal::outside_roots,
                      "lies outside the folders files may be read from (" + describe_roots(rules.roots) + ")" +
                          (f.canonical != absolute.lexically_normal() ? " once its links are resolved" : ""));
    // The canonical path has no links left: O_NOFOLLOW refuses one swapped in since.
    const int fd = ::open(f.canonical.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) {
        const int err = errno;
        struct stat st{};
        if (::lstat(f.canonical.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
            return refuse(InputRefusal::not_regular, std::string("is ") + file_kind(st.st_mode) +
                                                         ", not a regular file");
        if (err == ENOENT || err == ENOTDIR) return refuse(InputRefusal::not_found, "does not exist");
        return refuse(InputRefusal::unreadable, std::string("cannot be opened: ") + std::strerror(err));
    }
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st{};
    if (::fstat(fd, &st) != 0)
        return refuse(InputRefusal::unreadable, std::string("cannot be examined: ") + std::strerror(errno));
    if (!S_ISREG(st.st_mode))
        return refuse(InputRefusal::not_regular, std::string("is ") + file_kind(st.st_mode) + ", not a regular file");
    const std::string too_large = "is larger than " + size_text(rules.max_bytes) + ", the limit for it";
    if (uintmax_t(st.st_size) > rules.max_bytes) return refuse(InputRefusal::too_large, too_large);
    if (!keep) {
        f.refusal = InputRefusal::none;
        return f;
    }
    // Read to the end, never past the limit: a file that grew since fstat is refused, not truncated.
    f.bytes.resize(size_t(st.st_size) + 1);
    size_t done = 0;
    for (;;) {
        if (done == f.bytes.size()) {
            if (f.bytes.size() > rules.max_bytes) return refuse(InputRefusal::too_large, too_large);
            f.bytes.resize(std::min<uintmax_t>(rules.max_bytes + 1, f.bytes.size() * 2));
        }
        const ssize_t n = ::read(fd, f.bytes.data() + done, f.bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return refuse(InputRefusal::unreadable, std::string("cannot be read: ") + std::strerror(errno));
        if (n == 0) break;
        done += size_t(n);
    }
    if (done > rules.max_bytes) return refuse(InputRefusal::too_large, too_large);
    f.bytes.resize(done);
    f.refusal = InputRefusal::none;
    return f;
}

// Writes all of `bytes` to `fd`, retrying short writes and EINTR. 0, or the errno of the failure
// (ENOSPC for a write that wrote nothing).
int write_all(int fd, std::string_view bytes) {
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return n < 0 ? errno : ENOSPC;
        done += size_t(n);
    }
    return 0;
}

} // namespace

std::string temporary_name(const std::string& path) {
    static std::atomic<uint64_t> counter{0}; // two threads writing one path never share a temporary
    return path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
}

bool rename_file(const std::string& from, const std::string& to, std::string* error) {
    if (::rename(from.c_str(), to.c_str()) == 0) return true;
    if (error) *error = to + ": cannot write: rename: " + std::strerror(errno);
    return false;
}

bool write_file_atomic(const std::string& path, std::string_view bytes, std::string* error) {
    const std::string tmp = temporary_name(path);
    const auto fail = [&](const char* what, int err) {
        if (error) *error = path + ": cannot write: " + what + ": " + std::strerror(err);
        ::unlink(tmp.c_str());
        return false;
    };
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        if (error) *error = path + ": cannot write: " + std::strerror(errno);
        return false;
    }
    if (const int err = write_all(fd, bytes)) {
        ::close(fd);
        return fail("write", err);
    }
    if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
        const int err = errno;
        ::close(fd);
        return fail("fsync", err);
    }
    if (::close(fd) != 0) return fail("close", errno);
    if (::rename(tmp.c_str(), path.c_str()) != 0) return fail("rename", errno);
    return true;
}

InputFile read_input_file(const std::filesystem::path& path, const InputRules& rules) {
    return open_input(path, rules, true);
}

InputFile check_input_file(const std::filesystem::path& path, const InputRules& rules) {
    return open_input(path, rules, false);
}

std::vector<std::filesystem::path> canonical_roots(std::span<const std::filesystem::path> folders) {
    std::vector<std::filesystem::path> roots;
    for (const std::filesystem::path& folder : folders) {
        std::error_code ec;
        const std::filesystem::path absolute = std::filesystem::absolute(folder.empty() ? "." : folder, ec);
        if (ec) continue;
        std::filesystem::path canonical = std::filesystem::weakly_canonical(absolute, ec);
        if (ec) continue;
        if (std::find(roots.begin(), roots.end(), canonical) == roots.end()) roots.push_back(std::move(canonical));
    }
    return roots;
}

std::string describe_roots(std::span<const std::filesystem::path> roots) {
    std::string out;
    for (size_t i = 0; i < roots.size(); ++i)
        out += (i == 0 ? "" : i + 1 == roots.size() ? " and " : ", ") + roots[i].string();
    return out;
}

AppendFile::~AppendFile() {
    if (fd_ >= 0) ::close(fd_);
}

bool AppendFile::open(const std::string& path, std::string* error) {
    if (fd_ >= 0) ::close(fd_);
    path_ = path;
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0 && error) *error = path + ": cannot write: " + std::strerror(errno);
    return fd_ >= 0;
}

bool AppendFile::append(std::string_view text, std::string* error) {
    if (fd_ < 0) {
        if (error) *error = path_ + ": cannot write: the file is not open";
        return false;
    }
    if (const int err = write_all(fd_, text)) {
        if (error) *error = path_ + ": cannot write: " + std::strerror(err);
        return false;
    }
    return true;
}

bool AppendFile::close(std::string* error) {
    if (fd_ < 0) return true;
    const bool synced = ::fsync(fd_) == 0 || errno == EINVAL || errno == EROFS;
    const int sync_errno = errno;
    const bool closed = ::close(fd_) == 0;
    fd_ = -1;
    if ((!synced || !closed) && error)
        *error = path_ + ": cannot write: " + std::strerror(!synced ? sync_errno : errno);
    return synced && closed;
}

} // namespace shroud::platform
