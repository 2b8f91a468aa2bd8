// The glTF JSON checked before tinygltf reads it. tinygltf turns a field of the wrong type into its
// default without a word, and an index of 2^32 into 0; this check refuses both, with the line and
// column of the value, so a number a field cannot hold is an error, never a default.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace shroud::scene {

struct JsonProblem {
    uint32_t line = 1;   // 1-based
    uint32_t column = 1; // 1-based, in bytes
    std::string message;
};

// Checks that `text` is one JSON value (RFC 8259) nested at most `max_depth` arrays and objects deep,
// and that every glTF 2.0 field the loader reads (accessors, bufferViews, buffers, meshes, nodes,
// scenes, materials and the default scene) has the type and range the specification gives it:
// indices are whole numbers from 0 to 2^31-1, counts and lengths whole numbers, factors finite and in
// range, enums one of their values, required fields present. Fields the loader never reads are not
// looked at. Returns the first problem, or nothing when the text passes.
std::optional<JsonProblem> check_gltf_json(std::string_view text, uint32_t max_depth);

} // namespace shroud::scene
