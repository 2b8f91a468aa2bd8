#include "GltfWriter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace shroud::assetgen {
namespace {

constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
constexpr int kFloat = 5126;
constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;

// Shortest text that reads back as the same float (the validator compares min/max exactly).
std::string num(double v) {
    char text[64];
    const float f = static_cast<float>(v);
    for (int precision = 1; precision <= 17; ++precision) {
        std::snprintf(text, sizeof(text), "%.*g", precision, static_cast<double>(f));
        if (std::strtof(text, nullptr) == f && std::strtod(text, nullptr) == static_cast<double>(f))
            return text;
    }
    std::snprintf(text, sizeof(text), "%.17g", static_cast<double>(f));
    return text;
}

std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

std::string base64(const std::vector<uint8_t>& bytes) {
    static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t v = (bytes[i] << 16) | (bytes[i + 1] << 8) | bytes[i + 2];
        for (int s = 18; s >= 0; s -= 6) out += kAlphabet[(v >> s) & 63];
    }
    if (i + 1 == bytes.size()) {
        const uint32_t v = bytes[i] << 16;
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += "==";
    } else if (i + 2 == bytes.size()) {
        const uint32_t v = (bytes[i] << 16) | (bytes[i + 1] << 8);
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += kAlphabet[(v >> 6) & 63];
        out += '=';
    }
    return out;
}

void pad(std::vector<uint8_t>& bytes, size_t alignment, uint8_t value = 0) {
    while (bytes.size() % alignment != 0) bytes.push_back(value);
}

template <typename T>
void put(std::vector<uint8_t>& bytes, const T& value) {
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    bytes.insert(bytes.end(), raw, raw + sizeof(T));
}

float quantize(double v) {
    return static_cast<float>(std::round(v * 4096.0) / 4096.0);
}

struct Builder {
    std::vector<uint8_t> bin;
    std::vector<std::string> views;
    std::vector<std::string> accessors;

    int add_view(size_t offset, size_t length, int target) {
        views.push_back("{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) + ",\"byteLength\":" +
                        std::to_string(length) + ",\"target\":" + std::to_string(target) + "}");
        return static_cast<int>(views.size() - 1);
    }

    int add_vec3(const std::vector<glm::vec3>& data, bool with_bounds) {
        pad(bin, 4);
        const size_t offset = bin.size();
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (const glm::vec3& v : data) {
            put(bin, v.x);
            put(bin, v.y);
            put(bin, v.z);
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
        }
        const int view = add_view(offset, bin.size() - offset, kArrayBuffer);
        std::string a = "{\"bufferView\":" + std::to_string(view) +
                        ",\"componentType\":" + std::to_string(kFloat) +
                        ",\"count\":" + std::to_string(data.size()) + ",\"type\":\"VEC3\"";
        if (with_bounds) {
            a += ",\"min\":[" + num(lo.x) + "," + num(lo.y) + "," + num(lo.z) + "]";
            a += ",\"max\":[" + num(hi.x) + "," + num(hi.y) + "," + num(hi.z) + "]";
        }
        accessors.push_back(a + "}");
        return static_cast<int>(accessors.size() - 1);
    }

    // Linear RGB as normalised unsigned bytes, VEC4 (alpha 1) so that each element is 4-byte aligned.
    int add_colors(const std::vector<glm::dvec3>& data) {
        pad(bin, 4);
        const size_t offset = bin.size();
        for (const glm::dvec3& c : data) {
            for (int k = 0; k < 3; ++k)
                bin.push_back(static_cast<uint8_t>(std::lround(std::clamp(c[k], 0.0, 1.0) * 255.0)));
            bin.push_back(255);
        }
        const int view = add_view(offset, bin.size() - offset, kArrayBuffer);
        accessors.push_back("{\"bufferView\":" + std::to_string(view) +
                            ",\"componentType\":" + std::to_string(kUnsignedByte) +
                            ",\"normalized\":true,\"count\":" + std::to_string(data.size()) +
                            ",\"type\":\"VEC4\"}");
        return static_cast<int>(accessors.size() - 1);
    }

    int add_indices(const std::vector<uint32_t>& data, size_t vertex_count) {
        pad(bin, 4);
        const size_t offset = bin.size();
        const bool shorts = vertex_count < 65535;
        for (uint32_t i : data) {
            if (shorts) {
                put(bin, static_cast<uint16_t>(i));
            } else {
                put(bin, i);
            }
        }
        const int view = add_view(offset, bin.size() - offset, kElementArrayBuffer);
        accessors.push_back("{\"bufferView\":" + std::to_string(view) +
                            ",\"componentType\":" + std::to_string(shorts ? kUnsignedShort : kUnsignedInt) +
                            ",\"count\":" + std::to_string(data.size()) + ",\"type\":\"SCALAR\"}");
        return static_cast<int>(accessors.size() - 1);
    }
};

bool write_bytes(const std::filesystem::path& path, const std::vector<uint8_t>& bytes, std::string* error) {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    if (file)
        file.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!file) {
        if (error) *error = path.string() + ": error: cannot write the file";
        return false;
    }
    return true;
}

} // namespace

bool write_gltf(const Document& doc, const std::string& folder, const std::string& stem, Container container,
                std::string* error) {
    Builder b;
    std::string meshes;
    for (size_t m = 0; m < doc.meshes.size(); ++m) {
        const MeshDesc& desc = doc.meshes[m];
        std::string prims;
        for (const Primitive& p : desc.primitives) {
            std::vector<glm::vec3> pos, nrm;
            for (const glm::dvec3& v : p.mesh.positions)
                pos.push_back({quantize(v.x), quantize(v.y), quantize(v.z)});
            for (const glm::dvec3& n : p.mesh.normals) nrm.push_back(glm::vec3(glm::normalize(n)));
            const int ap = b.add_vec3(pos, true);
            const int an = b.add_vec3(nrm, false);
            if (!p.mesh.colors.empty() && p.mesh.colors.size() != p.mesh.positions.size()) {
                if (error) *error = desc.name + ": error: " + std::to_string(p.mesh.colors.size()) +
                                    " vertex colours for " + std::to_string(p.mesh.positions.size()) + " vertices";
                return false;
            }
            std::string colors;
            if (!p.mesh.colors.empty()) colors = ",\"COLOR_0\":" + std::to_string(b.add_colors(p.mesh.colors));
            const int ai = b.add_indices(p.mesh.indices, pos.size());
            if (!prims.empty()) prims += ",";
            prims += "{\"attributes\":{\"POSITION\":" + std::to_string(ap) +
                     ",\"NORMAL\":" + std::to_string(an) + colors + "},\"indices\":" + std::to_string(ai) +
                     ",\"material\":" + std::to_string(p.material) + ",\"mode\":4}";
        }
        if (m > 0) meshes += ",";
        meshes += "{\"name\":" + quoted(desc.name) + ",\"primitives\":[" + prims + "]}";
    }
    pad(b.bin, 4);

    std::string materials;
    bool uses_specular = false;
    for (size_t i = 0; i < doc.materials.size(); ++i) {
        const Material& mat = doc.materials[i];
        if (i > 0) materials += ",";
        materials += "{\"name\":" + quoted(mat.name) + ",\"pbrMetallicRoughness\":{\"baseColorFactor\":[" +
                     num(mat.base_color.r) + "," + num(mat.base_color.g) + "," + num(mat.base_color.b) + "," +
                     num(mat.base_color.a) + "],\"metallicFactor\":" + num(mat.metallic) +
                     ",\"roughnessFactor\":" + num(mat.roughness) + "}";
        if (mat.specular != 1.0) {
            materials += ",\"extensions\":{\"KHR_materials_specular\":{\"specularFactor\":" + num(mat.specular) + "}}";
            uses_specular = true;
        }
        materials += "}";
    }
    std::string nodes, scene_nodes;
    for (size_t i = 0; i < doc.meshes.size(); ++i) {
        if (i > 0) {
            nodes += ",";
            scene_nodes += ",";
        }
        nodes += "{\"name\":" + quoted(doc.meshes[i].name) + ",\"mesh\":" + std::to_string(i) + "}";
        scene_nodes += std::to_string(i);
    }
    auto join = [](const std::vector<std::string>& items) {
        std::string out;
        for (size_t i = 0; i < items.size(); ++i) out += (i > 0 ? ",\n    " : "\n    ") + items[i];
        return out + "\n  ";
    };

    namespace fs = std::filesystem;
    const bool glb = container == Container::glb;
    const std::string ext = glb ? ".glb" : ".gltf";
    std::string buffer = "{\"byteLength\":" + std::to_string(b.bin.size());
    if (container == Container::gltf_embedded) {
        buffer += ",\"uri\":\"data:application/octet-stream;base64," + base64(b.bin) + "\"";
    } else if (container == Container::gltf_external_bin) {
        buffer += ",\"uri\":" + quoted(stem + ".bin");
    }
    buffer += "}";

    std::string json =
        "{\n  \"asset\":{\"version\":\"2.0\",\"generator\":\"shroud-assetgen\"},\n" +
        std::string(uses_specular ? "  \"extensionsUsed\":[\"KHR_materials_specular\"],\n" : "") +
        "  \"scene\":0,\n"
        "  \"scenes\":[{\"name\":" +
        quoted(stem) + ",\"nodes\":[" + scene_nodes +
        "]}],\n"
        "  \"nodes\":[" +
        nodes + "],\n  \"meshes\":[" + meshes + "],\n  \"materials\":[" + materials +
        "],\n  \"accessors\":[" + join(b.accessors) + "],\n  \"bufferViews\":[" + join(b.views) +
        "],\n  \"buffers\":[" + buffer + "]\n}\n";

    const fs::path base = fs::path(folder);
    if (!glb) {
        std::vector<uint8_t> text(json.begin(), json.end());
        if (!write_bytes(base / (stem + ext), text, error)) return false;
        if (container == Container::gltf_external_bin)
            return write_bytes(base / (stem + ".bin"), b.bin, error);
        return true;
    }
    std::vector<uint8_t> json_chunk(json.begin(), json.end());
    pad(json_chunk, 4, ' ');
    std::vector<uint8_t> out;
    put(out, uint32_t{0x46546C67}); // "glTF"
    put(out, uint32_t{2});
    put(out, static_cast<uint32_t>(12 + 8 + json_chunk.size() + 8 + b.bin.size()));
    put(out, static_cast<uint32_t>(json_chunk.size()));
    put(out, uint32_t{0x4E4F534A}); // "JSON"
    out.insert(out.end(), json_chunk.begin(), json_chunk.end());
    put(out, static_cast<uint32_t>(b.bin.size()));
    put(out, uint32_t{0x004E4942}); // "BIN\0"
    out.insert(out.end(), b.bin.begin(), b.bin.end());
    return write_bytes(base / (stem + ext), out, error);
}

} // namespace shroud::assetgen
