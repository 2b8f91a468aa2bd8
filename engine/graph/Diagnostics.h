// Diagnostics: how the graph layer reports a user's mistake.
//
// Bad content (a graph file, a pass parameter) is never a crash: the parser and the compiler return a
// list of diagnostics. Each names a file, line and column (1-based), and its message says what is wrong
// and what would fix it. Format: `file:line:col: error: message`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace shroud::graph {

// Where a value came from. `file` indexes GraphDesc::files; line and column are 1-based; 0 means unknown.
struct SourceLoc {
    uint32_t file = 0, line = 0, column = 0;
};

enum class Severity : uint8_t { error, warning, note };

struct Diagnostic {
    Severity severity = Severity::error;
    SourceLoc loc;
    std::string message;
};

// Collects diagnostics for one parse or compile. Cheap to pass by reference; never throws.
class Diagnostics {
  public:
    void error(SourceLoc loc, std::string message) { add(Severity::error, loc, std::move(message)); }
    void warning(SourceLoc loc, std::string message) { add(Severity::warning, loc, std::move(message)); }
    void note(SourceLoc loc, std::string message) { add(Severity::note, loc, std::move(message)); }
    void add(Severity s, SourceLoc loc, std::string message) {
        items_.push_back({s, loc, std::move(message)});
    }

    bool has_errors() const {
        for (const Diagnostic& d : items_)
            if (d.severity == Severity::error) return true;
        return false;
    }
    uint32_t error_count() const {
        uint32_t n = 0;
        for (const Diagnostic& d : items_) n += d.severity == Severity::error;
        return n;
    }
    const std::vector<Diagnostic>& items() const { return items_; }
    void append(const Diagnostics& other) {
        items_.insert(items_.end(), other.items_.begin(), other.items_.end());
    }
    void clear() { items_.clear(); }

    // Sorts by file, line, column so output is stable and reads top to bottom.
    void sort();

    // One diagnostic as `file:line:col: error: message`, with file names from `files`.
    static std::string format(const Diagnostic& d, const std::vector<std::string>& files);
    // All of them, one per line.
    std::string format_all(const std::vector<std::string>& files) const;

  private:
    std::vector<Diagnostic> items_;
};

} // namespace shroud::graph
