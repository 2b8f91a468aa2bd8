// Typed handles to a pass type's slots and parameters, for record halves written in C++.
//
// A pass keeps its handles in one struct derived from PassHandles (render::PassWith<Handles>, Pass.h,
// holds it for the pass); each handle names a slot or a parameter of the declaration and, for a
// parameter, the C++ type it is read as:
//
//     struct Handles : render::PassHandles {
//         render::Slot src{this, "src"}, out{this, "out"};
//         render::Param<float> exposure{this, "exposure"};
//         render::Param<std::string> curve{this, "curve"};
//     };
//
// PassFactories resolves them against the declaration once, when the type is registered: a name the
// declaration lacks, a parameter read as the wrong type, or a declared slot or parameter no handle
// reaches is an error then (never a wrong picture or a terminate at run time). After that a handle is
// an index, and reading a parameter through it cannot fail (PassParams::operator[]).
#pragma once

#include "engine/graph/PassRegistry.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace shroud::render {

// A vector parameter's elements (their count is one of the declaration's `sizes`).
using Vector = std::span<const double>;

class PassHandles;

// What every handle shares: the name it was declared with and, once resolved, its index.
class Handle {
  public:
    static constexpr uint32_t kUnresolved = ~0u;
    const char* name() const { return name_; }
    uint32_t index() const { return index_; }

  protected:
    enum class Kind : uint8_t { slot, param };
    Handle(PassHandles* owner, const char* name, Kind kind, graph::ParamType type);
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;

  private:
    friend class PassHandles;
    const char* name_;
    Kind kind_;
    graph::ParamType type_;
    uint32_t index_ = kUnresolved;
};

class Slot : public Handle {
  public:
    Slot(PassHandles* owner, const char* name) : Handle(owner, name, Kind::slot, graph::ParamType::number) {}
};

template <class T>
struct ParamTraits; // the parameter types a handle may read, and what it reads them as
template <>
struct ParamTraits<bool> {
    static constexpr graph::ParamType type = graph::ParamType::boolean;
};
template <>
struct ParamTraits<int64_t> {
    static constexpr graph::ParamType type = graph::ParamType::integer;
};
template <>
struct ParamTraits<float> {
    static constexpr graph::ParamType type = graph::ParamType::number;
};
template <>
struct ParamTraits<std::string> {
    static constexpr graph::ParamType type = graph::ParamType::string;
};
template <>
struct ParamTraits<Vector> {
    static constexpr graph::ParamType type = graph::ParamType::vector;
};

template <class T>
class Param : public Handle {
  public:
    using value_type = T;
    Param(PassHandles* owner, const char* name) : Handle(owner, name, Kind::param, ParamTraits<T>::type) {}
};

// The base of a pass's handle struct. Not copyable: the handles register themselves with it.
class PassHandles {
  public:
    PassHandles() = default;
    PassHandles(const PassHandles&) = delete;
    PassHandles& operator=(const PassHandles&) = delete;

    // Resolves every handle against `type`. False with one line per problem in `error`.
    bool resolve(const graph::PassTypeInfo& type, std::string* error);

  private:
    friend class Handle;
    std::vector<Handle*> handles_;
};

inline Handle::Handle(PassHandles* owner, const char* name, Kind kind, graph::ParamType type)
    : name_(name), kind_(kind), type_(type) {
    owner->handles_.push_back(this);
}

} // namespace shroud::render
