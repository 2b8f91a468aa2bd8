// Shared by the fuzz targets: turns one fuzz input into a few small files in a private folder, so a
// target can exercise what reads several files (includes, glTF buffers) through the same paths users
// hit. Parts are separated by a line holding exactly "#~~~"; part 0 is the main file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace shroud::fuzz {

inline constexpr std::string_view kPartSeparator = "\n#~~~\n";

// The output size a target compiles a graph for, taken from the input: small, so allocations stay
// small, and odd, so the rounding of relative sizes is reached.
inline void output_extent_for(size_t size, uint32_t& width, uint32_t& height) {
    width = 1 + uint32_t(size % 97);
    height = 1 + uint32_t(size % 61);
}

// Splits `data` at each separator, keeping at most `max_parts` parts (the last keeps the rest).
std::vector<std::string_view> split_parts(const uint8_t* data, size_t size, size_t max_parts);

// A folder made once per process (removed at exit). write() replaces the files named in `names`
// with `parts` (a name without a part is removed, so a missing include is exercised too).
class FuzzFolder {
  public:
    FuzzFolder();
    ~FuzzFolder();
    const std::string& path() const { return path_; }
    // Returns false when a file could not be written (the input is then skipped).
    bool write(const std::vector<std::string>& names, const std::vector<std::string_view>& parts);

  private:
    std::string path_;
};

// A FuzzFolder for a target whose input is a fixed list of files (which may name subfolders, made
// once): write() splits each input into one part per name and writes them.
class FuzzFiles {
  public:
    explicit FuzzFiles(std::vector<std::string> names);
    const std::string& folder() const { return folder_.path(); }
    // The path of the file named names[i].
    std::string path(size_t i) const { return folder_.path() + "/" + names_[i]; }
    // Returns false when a file could not be written (the input is then skipped).
    bool write(const uint8_t* data, size_t size) {
        return folder_.write(names_, split_parts(data, size, names_.size()));
    }

  private:
    FuzzFolder folder_;
    std::vector<std::string> names_;
};

} // namespace shroud::fuzz
