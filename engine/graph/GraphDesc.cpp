#include "engine/graph/GraphDesc.h"

#include <cstdio>

namespace shroud::graph {
namespace {

template <class... F>
struct Overloaded : F... {
    using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>; // clang 14 has no deduction for aggregates

std::string plan_number_text(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
}

} // namespace

const char* access_name(Access a) {
    switch (a) {
    case Access::sampled:
        return "sampled";
    case Access::storage_read:
        return "storage_read";
    case Access::storage:
        return "storage";
    case Access::color:
        return "color";
    case Access::depth:
        return "depth";
    case Access::depth_read:
        return "depth_read";
    }
    return "?";
}

const char* import_name(ImportKind k) {
    switch (k) {
    case ImportKind::none:
        return "transient";
    case ImportKind::swapchain:
        return "swapchain";
    case ImportKind::external:
        return "external";
    case ImportKind::history:
        return "history";
    }
    return "?";
}

std::string number_text(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", x);
    return buf;
}

std::string param_value_text(const ParamValue& v, ValueText style) {
    const auto number = [style](double x) {
        return style == ValueText::plan ? plan_number_text(x) : number_text(x);
    };
    return std::visit(Overloaded{[](bool b) -> std::string { return b ? "true" : "false"; },
                                 [](int64_t i) -> std::string { return std::to_string(i); },
                                 [&](double x) -> std::string { return number(x); },
                                 [](const std::string& s) -> std::string { return "\"" + s + "\""; },
                                 [&](const std::vector<double>& xs) -> std::string {
                                     // A message names the element at fault itself.
                                     if (style == ValueText::message) return "[...]";
                                     std::string out = "[";
                                     for (double x : xs) out += (out.size() > 1 ? ", " : "") + number(x);
                                     return out + "]";
                                 }},
                      v);
}

} // namespace shroud::graph
