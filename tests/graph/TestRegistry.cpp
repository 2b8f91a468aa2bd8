#include "TestRegistry.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace shroud::graph::test {
namespace {

constexpr uint32_t kSampled = access_bit(Access::sampled);
constexpr uint32_t kStorageRead = access_bit(Access::storage_read);
constexpr uint32_t kStorage = access_bit(Access::storage);
constexpr uint32_t kColor = access_bit(Access::color);
constexpr uint32_t kDepth = access_bit(Access::depth) | access_bit(Access::depth_read);

// A slot a graph may leave unbound.
SlotInfo optional(const char* name, uint32_t accesses) {
    return {.name = name, .accesses = accesses, .required = false};
}

PassRegistry make_test_registry() {
    PassRegistry r;
    r.add({.name = "draw",
           .queue = QueueKind::graphics,
           .slots = {optional("c0", kColor), optional("c1", kColor), optional("depth", kDepth),
                     optional("s0", kSampled), optional("s1", kSampled), optional("s2", kSampled)},
           .doc = "generic graphics pass"});
    r.add({.name = "comp",
           .queue = QueueKind::compute,
           .slots = {optional("s0", kSampled),
                     optional("s1", kSampled),
                     optional("s2", kSampled),
                     optional("r0", kStorageRead),
                     optional("r1", kStorageRead),
                     {.name = "w0", .accesses = kStorage},
                     optional("w1", kStorage)},
           .params = {{.name = "radius",
                       .type = ParamType::integer,
                       .default_value = int64_t{4},
                       .min = 1,
                       .max = 64},
                      {.name = "sigma", .type = ParamType::number, .default_value = 1.5, .min = 0, .max = 10},
                      {.name = "mode",
                       .type = ParamType::string,
                       .default_value = std::string("fast"),
                       .choices = {"fast", "slow"}},
                      {.name = "sharp", .type = ParamType::boolean, .default_value = false},
                      {.name = "weights",
                       .type = ParamType::vector,
                       .default_value = std::vector<double>{1.0}}},
           .doc = "generic compute pass"});
    r.add({.name = "tinted",
           .queue = QueueKind::compute,
           .slots = {{.name = "w0", .accesses = kStorage}},
           .params = {{.name = "tint",
                       .type = ParamType::vector,
                       .default_value = std::vector<double>{1.0, 1.0, 1.0, 1.0},
                       .min = 0,
                       .max = 1,
                       .sizes = {3, 4}},
                      {.name = "low", .type = ParamType::number, .default_value = 0.25, .min = 0, .max = 1},
                      {.name = "high", .type = ParamType::number, .default_value = 0.75, .min = 0, .max = 1}},
           .rules = {{.lower = "low", .upper = "high", .why = "the band runs from low to high"}},
           .doc = "compute pass with a vector parameter of 3 or 4 elements in [0, 1], and low < high"});
    const std::vector<VkFormat> narrow_formats = {VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R16_SFLOAT};
    r.add({.name = "narrow",
           .queue = QueueKind::compute,
           .slots = {{.name = "src", .accesses = kSampled},
                     {.name = "out", .accesses = kStorage, .formats = narrow_formats}},
           .doc = "compute pass with restricted output formats"});
    constexpr VkPipelineStageFlags2 kVertexAndFragment =
        VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    r.add({.name = "fsread",
           .queue = QueueKind::graphics,
           .slots = {{.name = "c0", .accesses = kColor}, {.name = "r0", .accesses = kStorageRead}},
           .doc = "graphics pass that reads a storage image in its fragment shader"});
    r.add({.name = "vsdraw",
           .queue = QueueKind::graphics,
           .slots = {{.name = "out", .accesses = kColor},
                     {.name = "v0", .accesses = kSampled, .required = false, .stages = kVertexAndFragment}},
           .doc = "graphics pass that samples in the vertex shader too"});
    r.add({.name = "scene",
           .queue = QueueKind::graphics,
           .slots = {optional("c0", kColor), optional("depth", kDepth)},
           .draws_scene = true,
           .doc = "graphics pass that draws the scene (may name a camera)"});
    return r;
}

} // namespace

const PassRegistry& test_registry() {
    static const PassRegistry registry = make_test_registry();
    return registry;
}

Compiled compile_text(std::string_view text, const PassRegistry& registry, VkExtent2D size,
                      const std::string& name) {
    Compiled c;
    c.parsed = parse_graph_string(text, name, c.desc, c.diags);
    if (c.parsed)
        c.ok = compile(c.desc, registry, CompileOptions{size, VK_FORMAT_B8G8R8A8_SRGB}, c.plan, c.diags);
    return c;
}

Compiled compile_file(const std::string& path, const PassRegistry& registry, VkExtent2D size) {
    Compiled c;
    c.parsed = parse_graph_file(path, c.desc, c.diags);
    if (c.parsed)
        c.ok = compile(c.desc, registry, CompileOptions{size, VK_FORMAT_B8G8R8A8_SRGB}, c.plan, c.diags);
    return c;
}

std::vector<std::string> list_files(const std::string& dir, std::string_view prefix,
                                    std::string_view suffix) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
        if (!e.is_regular_file()) continue;
        const std::string n = e.path().filename().string();
        if (n.size() >= prefix.size() + suffix.size() && n.starts_with(prefix) && n.ends_with(suffix))
            names.push_back(n);
    }
    std::sort(names.begin(), names.end());
    return names;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

} // namespace shroud::graph::test
