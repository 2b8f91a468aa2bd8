// Record halves of the SSAO pass types declared in engine/graph/BuiltinPasses.cpp (their handles are
// checked against those declarations when the built-ins are first used). Shaders: shaders/ssao/.
#include "engine/passes/SsaoPasses.h"

#include "engine/passes/AoSampling.h"

#include "engine/render/Descriptors.h"
#include "engine/render/GpuScene.h"
#include "engine/render/ShaderLibrary.h"
#include "engine/render/Upload.h"
#include "shared/rtao.h"
#include "shared/ssao.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace shroud::passes {
namespace {

using render::RecordContext;
using render::SetupContext;

// ------------------------------------------------------------------------------------------------

struct GBufferHandles : render::PassHandles {
    render::Slot depth{this, "depth"}, linear_depth{this, "linear_depth"}, normals{this, "normals"},
        velocity{this, "velocity"};
    render::Param<std::string> cull{this, "cull"};
};

class GBufferPass final : public SceneDrawPass<GBufferHandles> {
  public:
    using SceneDrawPass::SceneDrawPass;

    bool setup(const SetupContext& ctx, std::string* error) override {
        const bool velocity = ctx.bound(h_.velocity);
        const VkFormat colors[] = {ctx.image(h_.linear_depth).format, ctx.image(h_.normals).format,
                                   velocity ? ctx.image(h_.velocity).format : VK_FORMAT_UNDEFINED};
        const VkCullModeFlags cull =
            ctx.params()[h_.cull] == "back" ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
        return create(ctx, "ssao/gbuffer.frag", {{"HAS_VELOCITY", velocity ? "1" : "0"}},
                      std::span(colors, velocity ? 3 : 2), ctx.image(h_.depth).format, true, cull, {}, error);
    }
};

// Depth only: scene.vert and no fragment shader.
struct DepthOnlyHandles : render::PassHandles {
    render::Slot depth{this, "depth"};
    render::Param<std::string> cull{this, "cull"};
};

class DepthOnlyPass final : public SceneDrawPass<DepthOnlyHandles> {
  public:
    using SceneDrawPass::SceneDrawPass;

    bool setup(const SetupContext& ctx, std::string* error) override {
        const std::string& c = ctx.params()[h_.cull];
        const VkCullModeFlags cull = c == "back"    ? VK_CULL_MODE_BACK_BIT
                                     : c == "front" ? VK_CULL_MODE_FRONT_BIT
                                                    : VK_CULL_MODE_NONE;
        return create(ctx, nullptr, {}, {}, ctx.image(h_.depth).format, true, cull, {}, error);
    }
};

// Front faces culled, its own depth buffer: the nearest back face's linear depth. Solid meshes (the
// terrain) are left out: SSAO treats a pixel with no back face as infinitely thick.
struct BackDepthHandles : render::PassHandles {
    render::Slot depth{this, "depth"}, front{this, "front"}, back_depth{this, "back_depth"};
};

class BackDepthPass final : public SceneDrawPass<BackDepthHandles> {
  public:
    using SceneDrawPass::SceneDrawPass;

    void record(const RecordContext& ctx) override {
        bind(ctx, pipeline_, program_, sets_[ctx.frame_slot].handle());
        ctx.scene->draw(ctx.cmd, ctx.frame_slot, render::DrawFilter::skip_solid, ctx.pass.camera);
    }

    bool setup(const SetupContext& ctx, std::string* error) override {
        const VkFormat color = ctx.image(h_.back_depth).format;
        const render::ImageBinding front = {"front_depth", ctx.image(h_.front).view,
                                            ctx.image(h_.front).layout, ctx.nearest_sampler};
        return create(ctx, "ssao/back_depth.frag", {}, std::span(&color, 1), ctx.image(h_.depth).format, true,
                      VK_CULL_MODE_FRONT_BIT, std::span(&front, 1), error);
    }
};

// ------------------------------------------------------------------------------------------------

struct SsaoHandles : AoHandles {
    render::Slot back_depth{this, "back_depth"}, guard_depth{this, "guard_depth"},
        guard_normals{this, "guard_normals"}, guard_back_depth{this, "guard_back_depth"};
    render::Param<float> epsilon{this, "epsilon"}, full_threshold{this, "full_threshold"},
        no_threshold{this, "no_threshold"}, power{this, "power"}, normal_influence{this, "normal_influence"},
        far_boost{this, "far_boost"}, boost_pixels{this, "boost_pixels"}, thin_limit{this, "thin_limit"},
        coplanar_band{this, "coplanar_band"};
    render::Param<bool> temporal_noise{this, "temporal_noise"};
};

// The camera (0: the main one, else the plan's cameras[camera - 1]) of the pass that writes `slot`'s
// image as `access` (a colour or depth attachment): the image is that camera's view. An error when no
// pass of the plan writes it so.
bool writer_camera(const SetupContext& ctx, const render::Slot& slot, graph::Access access, uint32_t& camera,
                   std::string* error) {
    const uint32_t resource = ctx.pass.slots[slot.index()].resource;
    for (const graph::PlanPass& writer : ctx.graph.passes)
        for (const graph::PlanSlot& s : writer.slots)
            if (s.resource == resource && s.access == access) {
                camera = writer.camera;
                return true;
            }
    return fail(error, "slot " + std::string(slot.name()) + ": no pass of the graph draws its image");
}

class SsaoPass final : public AoPass<SsaoHandles, shared::SsaoParams> {
  public:
    using AoPass::AoPass;

    bool setup(const SetupContext& ctx, std::string* error) override {
        const render::PassParams p = ctx.params();
        const bool guard = ctx.bound(h_.guard_depth);
        float widen = 1.0f;
        if (guard) {
            // The widening of the camera that drew guard_depth (1: the main camera, or another kind). The
            // guard slots' combinations, sizes and cameras are the type's plan check (check_ssao).
            uint32_t depth_camera = 0;
            if (!writer_camera(ctx, h_.guard_depth, graph::Access::color, depth_camera, error)) return false;
            if (depth_camera && ctx.graph.cameras[depth_camera - 1].desc.kind == graph::CameraKind::widened)
                widen = float(ctx.graph.cameras[depth_camera - 1].desc.widen);
        }
        const bool has_back = guard ? ctx.bound(h_.guard_back_depth) : ctx.bound(h_.back_depth);
        const bool packed = ctx.image(h_.ao).format == VK_FORMAT_R16G16B16A16_SFLOAT;
        const uint64_t seed = static_cast<uint64_t>(p[h_.seed]);
        std::vector<render::ImageBinding> extra;
        const auto bind = [&](const char* name, const render::Slot& slot) {
            extra.push_back({name, ctx.image(slot).view, ctx.image(slot).layout, ctx.nearest_sampler});
        };
        if (guard) {
            bind("guard_depth", h_.guard_depth);
            bind("guard_normals", h_.guard_normals);
            if (has_back) bind("guard_back_depth", h_.guard_back_depth);
        } else if (has_back) {
            bind("back_depth", h_.back_depth);
        }
        if (!create(ctx, "ssao/ssao.frag",
                    {{"HAS_BACK_DEPTH", has_back ? "1" : "0"},
                     {"GUARD", guard ? "1" : "0"},
                     {"PACKED", packed ? "1" : "0"},
                     {"FALLOFF_SQUARE", p[h_.power] == 2.0f ? "1" : "0"}},
                    "ssao", ssao_noise(static_cast<uint32_t>(p[h_.noise_size]), seed),
                    ssao_kernel(shared::kSsaoMaxSamples, seed), extra, error))
            return false;
        params_.guard_widen = widen;
        params_.epsilon = p[h_.epsilon];
        params_.full_threshold = p[h_.full_threshold];
        params_.no_threshold = p[h_.no_threshold];
        params_.falloff_power = p[h_.power];
        params_.normal_influence = p[h_.normal_influence];
        params_.far_boost = p[h_.far_boost];
        params_.boost_pixels = p[h_.boost_pixels];
        params_.thin_limit = p[h_.thin_limit];
        params_.coplanar_band = p[h_.coplanar_band];
        params_.temporal_noise = p[h_.temporal_noise] ? 1u : 0u;
        return true;
    }
};

// ------------------------------------------------------------------------------------------------

// Rays against the scene's own triangles (GpuScene::rays(): the meshes' hierarchies, and per frame slot
// the instances' hierarchy that the main camera's update() rebuilds), from every AO texel's G-buffer
// point: one descriptor set per frame slot, since the instances' buffers are per slot.
struct RtaoHandles : render::PassHandles {
    render::Slot depth{this, "depth"}, normals{this, "normals"}, ao{this, "ao"};
    render::Param<int64_t> rays{this, "rays"}, seed{this, "seed"};
    render::Param<float> radius{this, "radius"};
    render::Param<bool> temporal_noise{this, "temporal_noise"};
};

class RtaoPass final : public render::PassWith<RtaoHandles> {
  public:
    using PassWith::PassWith;

    bool setup(const SetupContext& ctx, std::string* error) override {
        if (!ctx.scene)
            return fail(error,
                        "pass " + ctx.pass.name + " traces rays against the scene, but no scene was given");
        const render::GpuScene::RayBuffers* rays = ctx.scene->rays(error);
        if (!rays) return false;
        if (!fullscreen_program(ctx, "rtao/rtao.frag", {}, h_.ao, "rtao", program_, pipeline_, error))
            return false;
        const render::ImageBinding images[] = {
            {"depth", ctx.image(h_.depth).view, ctx.image(h_.depth).layout, ctx.nearest_sampler},
            {"normals", ctx.image(h_.normals).view, ctx.image(h_.normals).layout, ctx.nearest_sampler}};
        for (uint32_t f = 0; f < ctx.frames_in_flight; ++f) {
            const render::BufferBinding buffers[] = {{"Frame", ctx.frame_buffers[f]},
                                                     {"RayNodes", rays->nodes.buffer()},
                                                     {"RayTriangles", rays->triangles.buffer()},
                                                     {"InstanceNodes", rays->instance_nodes[f].buffer()},
                                                     {"RayInstances", rays->instances[f].buffer()}};
            if (!sets_[f].create(ctx.vk, program_.layout, 0, images, buffers, error, ctx.pass.name.c_str()))
                return false;
        }
        const render::PassParams p = ctx.params();
        params_.radius = p[h_.radius];
        params_.rays = static_cast<uint32_t>(p[h_.rays]);
        params_.temporal_noise = p[h_.temporal_noise] ? 1u : 0u;
        params_.seed = static_cast<uint32_t>(p[h_.seed]);
        return true;
    }

    void record(const RecordContext& ctx) override {
        draw_fullscreen(ctx, pipeline_, program_, sets_[ctx.frame_slot].handle(), params_);
    }

  private:
    shader::Program program_;
    shader::Pipeline pipeline_;
    std::array<render::DescriptorSet, render::kMaxFramesInFlight> sets_;
    shared::RtaoParams params_{};
};

// ------------------------------------------------------------------------------------------------

// An AO image and the full-size G-buffer that guides it ("ao_src", "linear_depth", "normals"), nearest.
std::array<render::ImageBinding, 3> guided_ao_images(const SetupContext& ctx, const render::Slot& ao,
                                                     const render::Slot& depth, const render::Slot& normals) {
    return {{{"ao_src", ctx.image(ao).view, ctx.image(ao).layout, ctx.nearest_sampler},
             {"linear_depth", ctx.image(depth).view, ctx.image(depth).layout, ctx.nearest_sampler},
             {"normals", ctx.image(normals).view, ctx.image(normals).layout, ctx.nearest_sampler}}};
}

// Thresholds and target size of the packed blur and the upsample.
shared::PackedBlurParams packed_params(const SetupContext& ctx, const render::Param<float>& depth_threshold,
                                       const render::Param<float>& normal_threshold,
                                       const render::Slot& out) {
    const render::PassParams p = ctx.params();
    shared::PackedBlurParams b{};
    b.depth_threshold = p[depth_threshold];
    b.normal_threshold = p[normal_threshold];
    b.target_w = float(ctx.image(out).extent.width);
    b.target_h = float(ctx.image(out).extent.height);
    return b;
}

struct BlurHandles : render::PassHandles {
    render::Slot ao{this, "ao"}, depth{this, "depth"}, normals{this, "normals"}, out{this, "out"};
    render::Param<std::string> direction{this, "direction"};
    render::Param<int64_t> kernel{this, "kernel"}, interleave{this, "interleave"};
    render::Param<float> sigma{this, "sigma"}, depth_threshold{this, "depth_threshold"},
        normal_threshold{this, "normal_threshold"};
};

class BlurPass final : public FullscreenPass<BlurHandles, shared::BlurParams> {
  public:
    using FullscreenPass::FullscreenPass;

  private:
    shared::PackedBlurParams packed_params_{};
    bool packed_ = false;

    // Packed AO: one fetch per tap at the AO's own size, the kernel compiled into the shader.
    // (Which slots and formats go together is the type's plan check, check_blur.)
    bool setup_packed(const SetupContext& ctx, std::string* error) {
        const render::PassParams p = ctx.params();
        const std::string& dir = p[h_.direction];
        const int radius = std::min(static_cast<int>(p[h_.kernel] / 2), int(shared::kBlurMaxRadius));
        const float sigma = p[h_.sigma] > 0 ? p[h_.sigma] : float(2 * radius + 2) / 6.0f;
        char sigma_text[32];
        std::snprintf(sigma_text, sizeof sigma_text, "%.9g", double(sigma));
        const render::ImageBinding image = {"ao_src", ctx.image(h_.ao).view, ctx.image(h_.ao).layout,
                                            ctx.nearest_sampler};
        packed_params_ = packed_params(ctx, h_.depth_threshold, h_.normal_threshold, h_.out);
        return create(ctx, "ssao/blur_packed.frag",
                      {{"RADIUS", std::to_string(radius)},
                       {"SIGMA", sigma_text},
                       {"STEP", std::to_string(p[h_.interleave])},
                       {"DIR_X", dir == "y" ? "0" : "1"},
                       {"DIR_Y", dir == "x" ? "0" : "1"}},
                      h_.out, std::span(&image, 1), {}, "blur", error);
    }

  public:
    bool setup(const SetupContext& ctx, std::string* error) override {
        packed_ = ctx.image(h_.ao).format == VK_FORMAT_R16G16B16A16_SFLOAT;
        if (packed_) return setup_packed(ctx, error);
        if (!create(ctx, "ssao/blur.frag", {}, h_.out, guided_ao_images(ctx, h_.ao, h_.depth, h_.normals), {},
                    "blur", error))
            return false;
        const render::PassParams p = ctx.params();
        const std::string& dir = p[h_.direction];
        const int radius = static_cast<int>(p[h_.kernel] / 2);
        params_.step_x = dir == "y" ? 0.0f : 1.0f;
        params_.step_y = dir == "x" ? 0.0f : 1.0f;
        params_.radius = radius;
        params_.interleave = static_cast<int>(p[h_.interleave]);
        params_.sigma = p[h_.sigma] > 0 ? p[h_.sigma] : float(2 * radius + 2) / 6.0f;
        params_.depth_threshold = p[h_.depth_threshold];
        params_.normal_threshold = p[h_.normal_threshold];
        params_.two_d = dir == "2d" ? 1 : 0;
        params_.target_w = float(ctx.image(h_.out).extent.width);
        params_.target_h = float(ctx.image(h_.out).extent.height);
        return true;
    }

    void record(const RecordContext& ctx) override {
        if (packed_)
            draw_fullscreen(ctx, pipeline_, program_, set_.handle(), packed_params_);
        else
            draw_fullscreen(ctx, pipeline_, program_, set_.handle(), params_);
    }
};

// ------------------------------------------------------------------------------------------------

struct AoUpsampleHandles : render::PassHandles {
    render::Slot ao{this, "ao"}, depth{this, "depth"}, normals{this, "normals"}, out{this, "out"};
    render::Param<float> depth_threshold{this, "depth_threshold"}, normal_threshold{this, "normal_threshold"};
};

class AoUpsamplePass final : public FullscreenPass<AoUpsampleHandles, shared::PackedBlurParams> {
  public:
    using FullscreenPass::FullscreenPass;

    bool setup(const SetupContext& ctx, std::string* error) override {
        params_ = packed_params(ctx, h_.depth_threshold, h_.normal_threshold, h_.out);
        return create(ctx, "ssao/ao_upsample.frag", {}, h_.out,
                      guided_ao_images(ctx, h_.ao, h_.depth, h_.normals), {}, "ao_upsample", error);
    }
};

// ------------------------------------------------------------------------------------------------

struct PhongHandles : render::PassHandles {
    render::Slot out{this, "out"}, depth{this, "depth"}, ao{this, "ao"}, shadow{this, "shadow"};
    render::Param<float> ambient{this, "ambient"}, diffuse{this, "diffuse"}, specular{this, "specular"},
        shininess{this, "shininess"}, ao_strength{this, "ao_strength"},
        ao_depth_threshold{this, "ao_depth_threshold"}, ao_normal_threshold{this, "ao_normal_threshold"},
        shadow_bias{this, "shadow_bias"}, shadow_strength{this, "shadow_strength"};
    render::Param<std::string> shadow_filter{this, "shadow_filter"};
    render::Param<bool> occlude_ambient{this, "occlude_ambient"}, occlude_diffuse{this, "occlude_diffuse"},
        occlude_specular{this, "occlude_specular"};
};

class PhongPass final : public SceneDrawPass<PhongHandles> {
  public:
    using SceneDrawPass::SceneDrawPass;

    bool setup(const SetupContext& ctx, std::string* error) override {
        const bool has_ao = ctx.bound(h_.ao);
        const VkFormat color = ctx.image(h_.out).format;
        const bool packed = has_ao && ctx.image(h_.ao).format == VK_FORMAT_R16G16B16A16_SFLOAT;
        const render::ImageBinding ao = {"ao_tex", ctx.image(h_.ao).view, ctx.image(h_.ao).layout,
                                         packed ? ctx.nearest_sampler : ctx.linear_sampler};
        const render::PassParams p = ctx.params();
        const bool has_shadow = ctx.bound(h_.shadow);
        uint32_t sun = 0;
        if (has_shadow) {
            // A sun camera's map (the type's plan check, check_phong).
            if (!writer_camera(ctx, h_.shadow, graph::Access::depth, sun, error)) return false;
            // bilinear where the device filters the map's format linearly: one lookup through a comparison
            // sampler (reverse Z: lit where the point is at least as near the light); every other filter,
            // and bilinear where it cannot (lavapipe's depth formats), fetches the depths and compares
            // them in the shader (SHADOW_FILTER 1 nearest, 2 the 2x2 bilinearly, 3 the 3x3).
            const std::string& filter = p[h_.shadow_filter];
            VkFormatProperties props{};
            vkGetPhysicalDeviceFormatProperties(ctx.vk.physical_device(), ctx.image(h_.shadow).format, &props);
            const bool linear = (props.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT) != 0;
            shadow_compare_ = filter == "bilinear" && linear;
            shadow_filter_ = shadow_compare_ ? 0 : filter == "3x3" ? 3 : filter == "bilinear" ? 2 : 1;
            if (shadow_compare_)
                shadow_sampler_ = vk::Sampler::create(ctx.vk, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                                                      "shadow comparison", VK_COMPARE_OP_GREATER_OR_EQUAL);
        }
        const ShaderDefines defines = {{"HAS_AO", has_ao ? "1" : "0"},
                                       {"AO_PACKED", packed ? "1" : "0"},
                                       {"HAS_SHADOW", has_shadow ? "1" : "0"},
                                       {"SHADOW_FILTER", std::to_string(has_shadow ? shadow_filter_ : 0)}};
        std::vector<render::ImageBinding> images;
        if (has_ao) images.push_back(ao);
        if (has_shadow)
            images.push_back({"shadow_map", ctx.image(h_.shadow).view, ctx.image(h_.shadow).layout,
                              shadow_compare_ ? shadow_sampler_.sampler() : ctx.nearest_sampler});
        if (!create(ctx, "ssao/phong.frag", defines, std::span(&color, 1), ctx.image(h_.depth).format, false,
                    VK_CULL_MODE_BACK_BIT, images, error, has_shadow ? "Sun" : nullptr, sun))
            return false;
        params_ = {
            .ambient = p[h_.ambient],
            .diffuse = p[h_.diffuse],
            .specular = p[h_.specular],
            .shininess = p[h_.shininess],
            .ao_strength = p[h_.ao_strength],
            .occlude_flags = (p[h_.occlude_ambient] ? 1u : 0u) | (p[h_.occlude_diffuse] ? 2u : 0u) |
                             (p[h_.occlude_specular] ? 4u : 0u),
            .shadow_bias = p[h_.shadow_bias],
            .shadow_strength = p[h_.shadow_strength],
            .ao_depth_threshold = p[h_.ao_depth_threshold],
            .ao_normal_threshold = p[h_.ao_normal_threshold],
            .shadow_map_size = has_shadow ? float(std::max(ctx.image(h_.shadow).extent.width,
                                                           ctx.image(h_.shadow).extent.height))
                                          : 0.0f,
        };
        return true;
    }

    void record(const RecordContext& ctx) override {
        bind(ctx, pipeline_, program_, sets_[ctx.frame_slot].handle());
        push(ctx, program_, params_);
        ctx.scene->draw(ctx.cmd, ctx.frame_slot, render::DrawFilter::all, ctx.pass.camera);
    }

  private:
    vk::Sampler shadow_sampler_;
    int shadow_filter_ = 0;       // phong.frag's SHADOW_FILTER
    bool shadow_compare_ = false; // the comparison sampler (SHADOW_FILTER 0)
    shared::PhongParams params_{};
};

// ------------------------------------------------------------------------------------------------

struct ViewHandles : render::PassHandles {
    render::Slot src{this, "src"}, out{this, "out"};
    render::Param<std::string> mode{this, "mode"};
    render::Param<float> depth_scale{this, "depth_scale"};
};

class ViewPass final : public FullscreenPass<ViewHandles, shared::ViewParams> {
  public:
    using FullscreenPass::FullscreenPass;

    bool setup(const SetupContext& ctx, std::string* error) override {
        const std::string& mode = ctx.params()[h_.mode];
        // Packed AO is never filtered: its sign bit and depth do not interpolate.
        const bool packed_ao = mode == "ao" && ctx.image(h_.src).format == VK_FORMAT_R16G16B16A16_SFLOAT;
        const render::ImageBinding image = {
            "src", ctx.image(h_.src).view, ctx.image(h_.src).layout,
            (mode == "ao" || mode == "color") && !packed_ao ? ctx.linear_sampler : ctx.nearest_sampler};
        if (!create(ctx, "ssao/view.frag", {}, h_.out, std::span(&image, 1), {}, "view", error)) return false;
        params_.mode = mode == "depth"     ? 1u
                       : mode == "normals" ? 2u
                       : packed_ao         ? 4u
                       : mode == "ao"      ? 3u
                                           : 0u;
        params_.depth_scale = ctx.params()[h_.depth_scale];
        params_.target_w = float(ctx.image(h_.out).extent.width);
        params_.target_h = float(ctx.image(h_.out).extent.height);
        return true;
    }
};

} // namespace

std::vector<float> ssao_kernel(uint32_t count, uint64_t seed) {
    Random rng{seed * 2654435761ull + 1};
    std::vector<float> out;
    out.reserve(size_t(count) * 4);
    while (out.size() < size_t(count) * 4) {
        const float x = rng.signed_unit(), y = rng.signed_unit(), z = rng.signed_unit();
        const float len2 = x * x + y * y + z * z;
        if (len2 > 1.0f || len2 < 0.01f) continue; // uniform in the ball, not too close to the centre
        out.insert(out.end(), {x, y, z, 0.0f});
    }
    return out;
}

std::vector<float> ssao_noise(uint32_t size, uint64_t seed) {
    Random rng{seed * 0x2545f4914f6cdd1dull + 7};
    std::vector<float> out;
    out.reserve(size_t(size) * size * 4);
    while (out.size() < size_t(size) * size * 4) {
        const float x = rng.signed_unit(), y = rng.signed_unit(), z = rng.signed_unit();
        const float len2 = x * x + y * y + z * z;
        if (len2 > 1.0f || len2 < 1e-4f) continue;
        const float inv = 1.0f / std::sqrt(len2);
        out.insert(out.end(), {x * inv, y * inv, z * inv, 0.0f});
    }
    return out;
}

void register_ssao_passes(render::PassFactories& factories) {
    factories.implement<GBufferPass>("gbuffer");
    factories.implement<BackDepthPass>("back_depth");
    factories.implement<DepthOnlyPass>("depth_only");
    factories.implement<SsaoPass>("ssao");
    factories.implement<RtaoPass>("rtao");
    factories.implement<BlurPass>("blur");
    factories.implement<AoUpsamplePass>("ao_upsample");
    factories.implement<PhongPass>("phong");
    factories.implement<ViewPass>("view");
}

} // namespace shroud::passes
