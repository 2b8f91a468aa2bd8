// glTF 2.0 loading (.gltf with external or data: buffers, and .glb) into a SceneData.
#pragma once

#include "engine/scene/Scene.h"

#include <string>

namespace shroud::scene {

// Limits beyond which a file is rejected rather than loaded.
inline constexpr uint64_t kGltfMaxFileBytes = 1ull << 30; // the model file and each buffer file
inline constexpr uint32_t kGltfMaxNodeDepth = 64;         // root nodes have depth 1
inline constexpr uint64_t kGltfMaxInstances = 1ull << 20; // node x primitive pairs
inline constexpr uint64_t kGltfMaxVertices = 1ull << 26;  // in `out` after loading
inline constexpr uint64_t kGltfMaxIndices = 1ull << 28;   // in `out` after loading
inline constexpr uint32_t kGltfMaxJsonDepth = 128;        // nesting of JSON arrays and objects

// Appends the meshes and instances of the glTF file at `path` to `out` (camera and light untouched).
//
// - Every triangle-list primitive becomes one Mesh ("<mesh name>" or "<mesh name>#<primitive>");
//   primitives of other modes (points, lines, strips, fans) are skipped. POSITION is required (float
//   VEC3, finite); NORMAL (float VEC3) is optional and computed, area-weighted and smooth over shared
//   vertices, when absent; non-finite normals in the file are kept. TEXCOORD_0 (float, or normalised
//   unsigned byte/short VEC2) is optional. COLOR_0 (float, or normalised unsigned byte/short, VEC3
//   or VEC4, linear, finite, clamped to [0, 1]) is optional, white when absent. Indices (unsigned
//   byte/short/int) are optional.
// - Every node of the default scene (scene 0 when none is named, every root node when the file has no
//   scene) with a mesh gives one Instance per loaded primitive, with the node's world transform
//   (matrix or TRS down the hierarchy), its material's baseColorFactor and KHR_materials_specular
//   specularFactor (Instance's defaults when the primitive has no material or the factor is absent).
// - Buffer uris: data: URIs, or files inside the folder of `path` (after resolving symbolic links).
//   Absolute paths and paths that leave the folder are rejected; uris are never expanded or run by a
//   shell. Images are not decoded (the renderer uses base colours only).
//
// Never reads out of bounds and never crashes on malformed input: returns false, leaves `out`
// unchanged and, when `error` is not null, sets it to one line "<path>: error: <what is wrong>", e.g.
// "rock.gltf: error: accessor 3 (POSITION of mesh 'rock') reads past the end of buffer view 1", or,
// for a problem in the JSON itself (see check_gltf_json), "<path>:<line>:<column>: error: ...", e.g.
// "rock.gltf:12:18: error: accessors[0].count: expected a whole number from 1 to 2^53-1, found -1".
bool load_gltf(const std::string& path, SceneData& out, std::string* error);

} // namespace shroud::scene
