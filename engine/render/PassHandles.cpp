#include "engine/render/PassHandles.h"

namespace shroud::render {
namespace {

std::string with_article(const char* noun) {
    return (std::string("aeiou").find(noun[0]) != std::string::npos ? "an " : "a ") + std::string(noun);
}

} // namespace

bool PassHandles::resolve(const graph::PassTypeInfo& type, std::string* error) {
    const std::string where = "pass type '" + type.name + "': ";
    std::string problems;
    std::vector<uint8_t> slot_reached(type.slots.size()), param_reached(type.params.size());
    for (Handle* h : handles_) {
        h->index_ = Handle::kUnresolved;
        const bool slot = h->kind_ == Handle::Kind::slot;
        const int i = slot ? type.find_slot(h->name_) : type.find_param(h->name_);
        if (i < 0) {
            problems += where + "the declaration has no " + (slot ? "slot" : "parameter") + " named '" +
                        h->name_ + "' for its handle\n";
            continue;
        }
        std::vector<uint8_t>& reached = slot ? slot_reached : param_reached;
        if (reached[i]) {
            problems += where + "two handles for " + (slot ? "slot '" : "parameter '") + h->name_ + "'\n";
            continue;
        }
        reached[i] = 1;
        if (!slot && type.params[i].type != h->type_) {
            problems += where + "parameter '" + h->name_ + "' is " +
                        with_article(graph::param_type_name(type.params[i].type)) +
                        " in the declaration, but its handle reads " +
                        with_article(graph::param_type_name(h->type_)) + "\n";
            continue;
        }
        h->index_ = static_cast<uint32_t>(i);
    }
    // What the declaration offers and no handle reads would be ignored silently, as a slot bound in a
    // graph file but never sampled: say so now.
    for (size_t i = 0; i < type.slots.size(); ++i)
        if (!slot_reached[i]) problems += where + "slot '" + type.slots[i].name + "' has no handle\n";
    for (size_t i = 0; i < type.params.size(); ++i)
        if (!param_reached[i]) problems += where + "parameter '" + type.params[i].name + "' has no handle\n";
    if (error) *error += problems;
    return problems.empty();
}

} // namespace shroud::render
