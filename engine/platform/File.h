// Writing a file so that nothing is lost: the bytes go to a temporary file beside the target, every
// write, the flush to disk and the close are checked, and only then is it renamed over the target. A
// reader sees the old file or the whole new one, never a truncated one; a full disk, a missing folder
// or a kill half-way leave the old file as it was and (but for the kill) report an error.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace shroud::platform {

// True when `path` is `folder` or lies below it. Both must already be canonical (symbolic links
// resolved: std::filesystem::weakly_canonical); a trailing separator on `folder` is fine. Confines
// what a user's file may name (graph includes, glTF buffers, shaders of a graph) to its folder.
bool is_within(const std::filesystem::path& path, const std::filesystem::path& folder);

// Writes `bytes` to `path` as above. On failure returns false with "PATH: cannot write: REASON" in
// *error and removes the temporary file.
bool write_file_atomic(const std::string& path, std::string_view bytes, std::string* error);

// A log written line by line (a CSV of per-frame times): each append() is one checked write(2) of
// whole lines, so after a kill the file holds every line appended so far, and a full disk is an
// error at the line that did not fit.
class AppendFile {
  public:
    AppendFile() = default;
    ~AppendFile();
    AppendFile(const AppendFile&) = delete;
    AppendFile& operator=(const AppendFile&) = delete;
    // Creates or truncates `path`. False with "PATH: cannot write: REASON" in *error.
    bool open(const std::string& path, std::string* error);
    bool append(std::string_view text, std::string* error);
    // Flushes to disk and closes; false when that fails (the data may be lost).
    bool close(std::string* error);

  private:
    int fd_ = -1;
    std::string path_;
};

} // namespace shroud::platform
