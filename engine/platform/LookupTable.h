// Tables of facts in place of one switch per fact: a constexpr array of rows, each row a plain struct
// whose member `key` names what the row is about and whose other members are the facts about it, e.g.
//
//     struct StageFacts { Stage key; const char* name; VkShaderStageFlagBits vk; };
//     constexpr StageFacts kStages[] = {{Stage::vertex, "vertex", VK_SHADER_STAGE_VERTEX_BIT}, ...};
//     static_assert(platform::rows_follow_enum(kStages, Stage::compute));
//     const StageFacts* facts = platform::find_row(kStages, stage); // nullptr where no row has it
//
// Several facts about one key are columns of one table, so they cannot drift apart. Header-only and
// without dependencies: every library may include it.
#pragma once

#include <cstddef>
#include <type_traits>

namespace shroud::platform {

// The row of a table that only names its keys.
template <class Key>
struct KeyName {
    Key key;
    const char* name;
};

// The first row of `table` whose `key` equals `key`, or nullptr where none does.
template <class Row, std::size_t N, class Key>
constexpr const Row* find_row(const Row (&table)[N], const Key& key) {
    for (const Row& row : table)
        if (row.key == key) return &row;
    return nullptr;
}

// The first row of `table` whose `key` equals `key`, or `fallback` where none does.
template <class Row, std::size_t N, class Key>
constexpr Row find_row_or(const Row (&table)[N], const Key& key, const Row& fallback) {
    const Row* row = find_row(table, key);
    return row ? *row : fallback;
}

// The name of `key` in a table of KeyName rows, or `unknown` where it has no row.
template <class Key, std::size_t N>
constexpr const char* name_of(const KeyName<Key> (&table)[N], std::type_identity_t<Key> key,
                              const char* unknown) {
    const KeyName<Key>* row = find_row(table, key);
    return row ? row->name : unknown;
}

// For a table keyed by an enum whose enumerators count up from 0: true when row i holds enumerator i
// for every i and the last row holds `last`, the enum's last enumerator. As a static_assert next to the
// table it stands where -Wswitch stood for a switch: a row missing, doubled or out of order fails the
// build. It cannot see an enumerator added after `last`, so the enum's declaration should name the
// tables a new enumerator needs a row in.
template <class Row, std::size_t N, class Enum>
constexpr bool rows_follow_enum(const Row (&table)[N], Enum last) {
    static_assert(std::is_enum_v<Enum>);
    for (std::size_t i = 0; i < N; ++i)
        if (static_cast<std::size_t>(table[i].key) != i) return false;
    return table[N - 1].key == last;
}

} // namespace shroud::platform
