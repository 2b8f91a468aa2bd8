#include "GraphText.h"

namespace shroud::graph::test {
namespace {

std::string quoted(std::string_view s) {
    std::string out = "\""; // appended to an lvalue: GCC 12 misfires -Wrestrict on "\"" + rvalue
    out += s;
    out += '"';
    return out;
}

// ["a", "b"]
std::string quoted_list(const std::vector<std::string>& names) {
    std::string out = "[";
    for (size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + quoted(names[i]);
    return out + "]";
}

// key = { slot = "resource", ... }
void write_bindings(std::string& out, std::string_view key, const Bindings& bindings) {
    if (bindings.empty()) return;
    out += std::string(key) + " = { ";
    for (size_t i = 0; i < bindings.size(); ++i)
        out += (i ? ", " : "") + bindings[i].first + " = " + quoted(bindings[i].second);
    out += " }\n";
}

// key = value, where value is TOML as written; nothing for an empty value.
void write_key(std::string& out, std::string_view key, std::string_view value) {
    if (!value.empty()) out += std::string(key) + " = " + std::string(value) + "\n";
}

// key = "value"; nothing for an empty value.
void write_string(std::string& out, std::string_view key, std::string_view value) {
    if (!value.empty()) write_key(out, key, quoted(value));
}

} // namespace

GraphText& GraphText::outputs(const std::vector<std::string>& names) {
    write_key(text_, "outputs", quoted_list(names));
    return *this;
}

GraphText& GraphText::imported(std::string_view name, std::string_view kind) {
    text_ += "[resources." + std::string(name) + "]\n";
    write_string(text_, "import", kind);
    return *this;
}

GraphText& GraphText::image(std::string_view name, std::string_view format, const ImageKeys& keys) {
    text_ += "[resources." + std::string(name) + "]\n";
    write_string(text_, "format", format);
    write_string(text_, "import", keys.import);
    write_key(text_, "scale", keys.scale);
    write_key(text_, "size", keys.size);
    write_key(text_, "clear", keys.clear);
    return *this;
}

GraphText& GraphText::images(std::string_view format, const std::vector<std::string>& names) {
    for (const std::string& name : names) image(name, format);
    return *this;
}

GraphText& GraphText::pass(std::string_view name, std::string_view type, const PassKeys& keys) {
    text_ += "[passes." + std::string(name) + "]\n";
    write_string(text_, "type", type);
    const std::pair<const char*, const Bindings*> accesses[] = {{"sampled", &keys.sampled},
                                                                {"storage_read", &keys.storage_read},
                                                                {"storage", &keys.storage},
                                                                {"color", &keys.color},
                                                                {"depth", &keys.depth}};
    for (const auto& [key, bindings] : accesses) write_bindings(text_, key, *bindings);
    if (!keys.params.empty()) write_key(text_, "params", "{ " + keys.params + " }");
    if (!keys.after.empty()) write_key(text_, "after", quoted_list(keys.after));
    if (keys.side_effect) write_key(text_, "side_effect", "true");
    if (!keys.enabled) write_key(text_, "enabled", "false");
    return *this;
}

GraphText& GraphText::present(const std::vector<std::string>& sampled, std::string_view name) {
    Bindings s;
    for (size_t i = 0; i < sampled.size(); ++i) {
        std::string slot = "s"; // as in quoted()
        slot += std::to_string(i);
        s.emplace_back(slot, sampled[i]);
    }
    return pass(name, "draw", {.sampled = s, .color = {{"c0", "swapchain"}}});
}

GraphText& GraphText::view(std::string_view name, std::string_view resource, std::string_view slot,
                           std::string_view set) {
    text_ += "[views." + std::string(name) + "]\n";
    write_string(text_, "slot", slot);
    write_string(text_, "resource", resource);
    if (!set.empty()) write_key(text_, "set", "{ " + std::string(set) + " }");
    return *this;
}

GraphText& GraphText::line(std::string_view toml) {
    text_ += std::string(toml) + "\n";
    return *this;
}

GraphText to_swapchain() {
    GraphText g;
    g.outputs({"swapchain"}).imported("swapchain", "swapchain");
    return g;
}

uint32_t line_of(std::string_view text, std::string_view needle) {
    const size_t at = text.find(needle);
    if (at == std::string_view::npos) return 0;
    uint32_t line = 1;
    for (size_t i = 0; i < at; ++i) line += text[i] == '\n';
    return line;
}

} // namespace shroud::graph::test
