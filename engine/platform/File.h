// Writing a file so that nothing is lost: the bytes go to a temporary file beside the target, every
// write, the flush to disk and the close are checked, and only then is it renamed over the target. A
// reader sees the old file or the whole new one, never a truncated one; a full disk, a missing folder
// or a kill half-way leave the old file as it was and (but for the kill) report an error.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace shroud::platform {

// True when `path` is `folder` or lies below it. Both must already be canonical (symbolic links
// resolved: std::filesystem::weakly_canonical); a trailing separator on `folder` is fine. Confines
// what a user's file may name (graph includes, glTF buffers, shaders of a graph) to its folder.
bool is_within(const std::filesystem::path& path, const std::filesystem::path& folder);

// What an input file (a graph, a shader, a shader's include, a glTF file, a cache entry) must be
// before a byte of it is read: a regular file (not a folder, device, FIFO or socket: opened
// non-blocking, so a FIFO never blocks), at most `max_bytes` long (checked on the open file before
// reading, and again while reading, so a growing file cannot pass), and, when `roots` is not empty,
// inside one of them once symbolic links are resolved. `roots` must be canonical.
struct InputRules {
    uintmax_t max_bytes = uintmax_t(64) << 20;
    std::span<const std::filesystem::path> roots;
};

// Why read_input_file() refused a file; `none` when it did not.
enum class InputRefusal { none, not_found, outside_roots, not_regular, too_large, unreadable };

struct InputFile {
    InputRefusal refusal = InputRefusal::not_found;
    std::string bytes;   // the whole file when refusal == none
    std::string reason;  // which rule refused it, e.g. "is a folder, not a regular file"; never contents
    std::filesystem::path canonical; // the resolved path (set once it could be resolved)
    bool ok() const { return refusal == InputRefusal::none; }
};

// Reads `path` whole under `rules`. Never throws on a bad file; a message is built from `reason` by
// the caller, who knows how the file was named ("shader include 'x.h': " + reason).
InputFile read_input_file(const std::filesystem::path& path, const InputRules& rules);

// The same checks without keeping the bytes (a file found but refused says why: "not found" is
// reserved for a file that does not exist).
InputFile check_input_file(const std::filesystem::path& path, const InputRules& rules);

// Canonical forms of `folders` (links resolved, made absolute) for InputRules::roots; folders that
// cannot be resolved are left out.
std::vector<std::filesystem::path> canonical_roots(std::span<const std::filesystem::path> folders);

// "a, b and c" of the roots, for messages.
std::string describe_roots(std::span<const std::filesystem::path> roots);

// Writes `bytes` to `path` as above. On failure returns false with "PATH: cannot write: REASON" in
// *error and removes the temporary file.
bool write_file_atomic(const std::string& path, std::string_view bytes, std::string* error);

// Renames `from` over `to` (same file system): a reader sees the old file or the new one. False with
// "TO: cannot write: REASON" in *error; `from` is left for the caller to remove.
bool rename_file(const std::string& from, const std::string& to, std::string* error);

// A name beside `path` for a temporary file that only this call uses: PATH.tmp-PID-N.
std::string temporary_name(const std::string& path);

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
