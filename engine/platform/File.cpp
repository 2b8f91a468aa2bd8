#include "engine/platform/File.h"

#include <algorithm>
#include <iterator>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace shroud::platform {

bool is_within(const std::filesystem::path& path, const std::filesystem::path& folder) {
    const auto [f, p] = std::mismatch(folder.begin(), folder.end(), path.begin(), path.end());
    // An empty last element is the trailing separator of a folder like "/a/b/".
    return f == folder.end() || (std::next(f) == folder.end() && f->empty());
}
namespace {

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

bool write_file_atomic(const std::string& path, std::string_view bytes, std::string* error) {
    const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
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
