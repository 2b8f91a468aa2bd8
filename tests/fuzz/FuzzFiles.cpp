#include "tests/fuzz/FuzzFiles.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <fcntl.h>
#include <unistd.h>

namespace shroud::fuzz {

std::vector<std::string_view> split_parts(const uint8_t* data, size_t size, size_t max_parts) {
    std::string_view rest(reinterpret_cast<const char*>(data), size);
    std::vector<std::string_view> parts;
    while (parts.size() + 1 < max_parts) {
        const size_t at = rest.find(kPartSeparator);
        if (at == std::string_view::npos) break;
        parts.push_back(rest.substr(0, at));
        rest.remove_prefix(at + kPartSeparator.size());
    }
    parts.push_back(rest);
    return parts;
}

FuzzFolder::FuzzFolder() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/shroud-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) {
        std::perror("mkdtemp");
        std::abort();
    }
    path_ = pattern;
}

FuzzFolder::~FuzzFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
}

bool FuzzFolder::write(const std::vector<std::string>& names, const std::vector<std::string_view>& parts) {
    for (size_t i = 0; i < names.size(); ++i) {
        const std::string file = path_ + "/" + names[i];
        if (i >= parts.size()) {
            ::unlink(file.c_str());
            continue;
        }
        const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
        if (fd < 0) return false;
        const char* p = parts[i].data();
        size_t left = parts[i].size();
        while (left > 0) {
            const ssize_t n = ::write(fd, p, left);
            if (n <= 0) {
                ::close(fd);
                return false;
            }
            p += n, left -= size_t(n);
        }
        if (::close(fd) != 0) return false;
    }
    return true;
}

FuzzFiles::FuzzFiles(std::vector<std::string> names) : names_(std::move(names)) {
    for (const std::string& name : names_)
        std::filesystem::create_directories(std::filesystem::path(folder()) /
                                            std::filesystem::path(name).parent_path());
}

} // namespace shroud::fuzz
