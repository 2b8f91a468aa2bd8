#include "engine/graph/PassRegistry.h"

#include "engine/platform/LookupTable.h"

#include <cassert>

namespace shroud::graph {

namespace {

constexpr platform::KeyName<ParamType> kParamTypeNames[] = {
    {ParamType::boolean, "boolean"}, {ParamType::integer, "integer"},         {ParamType::number, "number"},
    {ParamType::string, "string"},   {ParamType::vector, "array of numbers"},
};
static_assert(platform::rows_follow_enum(kParamTypeNames, ParamType::vector), "a name per ParamType");

} // namespace

const char* param_type_name(ParamType t) {
    return platform::name_of(kParamTypeNames, t, "?");
}

int PassTypeInfo::find_slot(std::string_view slot) const {
    for (size_t i = 0; i < slots.size(); ++i)
        if (slots[i].name == slot) return static_cast<int>(i);
    return -1;
}

int PassTypeInfo::find_param(std::string_view param) const {
    for (size_t i = 0; i < params.size(); ++i)
        if (params[i].name == param) return static_cast<int>(i);
    return -1;
}

uint32_t PassRegistry::add(PassTypeInfo info) {
    assert(!find(info.name) && "pass type registered twice");
    types_.push_back(std::move(info));
    return static_cast<uint32_t>(types_.size() - 1);
}

const PassTypeInfo* PassRegistry::find(std::string_view name, uint32_t* index) const {
    for (size_t i = 0; i < types_.size(); ++i) {
        if (types_[i].name == name) {
            if (index) *index = static_cast<uint32_t>(i);
            return &types_[i];
        }
    }
    return nullptr;
}

std::string PassRegistry::names() const {
    std::string out;
    for (const PassTypeInfo& t : types_) {
        if (!out.empty()) out += ", ";
        out += t.name;
    }
    return out;
}

} // namespace shroud::graph
