#include "engine/graph/GraphDesc.h"

#include "engine/platform/LookupTable.h"

#include <cstdio>
#include <iterator>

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

constexpr platform::KeyName<Access> kAccessNames[] = {
    {Access::sampled, "sampled"}, {Access::storage_read, "storage_read"},
    {Access::storage, "storage"}, {Access::color, "color"},
    {Access::depth, "depth"},     {Access::depth_read, "depth_read"},
};
static_assert(platform::rows_follow_enum(kAccessNames, Access::depth_read) &&
                  std::size(kAccessNames) == kAccessCount,
              "a name per Access");

constexpr platform::KeyName<ImportKind> kImportNames[] = {
    {ImportKind::none, "transient"},
    {ImportKind::swapchain, "swapchain"},
    {ImportKind::external, "external"},
    {ImportKind::history, "history"},
};
static_assert(platform::rows_follow_enum(kImportNames, ImportKind::history), "a name per ImportKind");

} // namespace

const char* access_name(Access a) {
    return platform::name_of(kAccessNames, a, "?");
}

const char* import_name(ImportKind k) {
    return platform::name_of(kImportNames, k, "?");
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
