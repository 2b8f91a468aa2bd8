#include "engine/graph/Diagnostics.h"

#include <algorithm>

namespace shroud::graph {

void Diagnostics::sort() {
    std::stable_sort(items_.begin(), items_.end(), [](const Diagnostic& a, const Diagnostic& b) {
        if (a.loc.file != b.loc.file) return a.loc.file < b.loc.file;
        if (a.loc.line != b.loc.line) return a.loc.line < b.loc.line;
        return a.loc.column < b.loc.column;
    });
}

std::string Diagnostics::format(const Diagnostic& d, const std::vector<std::string>& files) {
    std::string out = d.loc.file < files.size() ? files[d.loc.file] : std::string("<graph>");
    out += ':' + std::to_string(d.loc.line) + ':' + std::to_string(d.loc.column) + ": ";
    switch (d.severity) {
    case Severity::error:
        out += "error: ";
        break;
    case Severity::warning:
        out += "warning: ";
        break;
    case Severity::note:
        out += "note: ";
        break;
    }
    out += d.message;
    return out;
}

std::string Diagnostics::format_all(const std::vector<std::string>& files) const {
    std::string out;
    for (const Diagnostic& d : items_) out += format(d, files) + '\n';
    return out;
}

} // namespace shroud::graph
