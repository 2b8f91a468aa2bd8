#include "engine/render/HotReload.h"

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

} // namespace shroud::render
