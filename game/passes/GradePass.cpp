// The `grade` pass type: the game's colour grade, declared and implemented in this one file and
// registered from the game (game/passes/GamePasses.cpp), as a user's own pass would be. It is C++
// rather than a shader-declared pass because it wants what a shader cannot declare: defaults, ranges
// and a choice of tone curves compiled into the shader. Shader: shaders/game/grade.frag.
#include "game/passes/GamePasses.h"

#include "engine/graph/PassTypeHelpers.h"
#include "engine/passes/PassHelpers.h"
#include "engine/render/PassSets.h"
#include "engine/render/ShaderLibrary.h"

#include <cmath>

namespace shroud::game {
namespace {

// The handles: what the record half reads, each by name and type.
struct GradeHandles : render::PassHandles {
    render::Slot src{this, "src"}, out{this, "out"};
    render::Param<float> exposure{this, "exposure"}, contrast{this, "contrast"},
        saturation{this, "saturation"};
    render::Param<render::Vector> tint{this, "tint"};
    render::Param<std::string> curve{this, "curve"};
};

// Its push constants: grade.frag's block.
struct GradePush {
    float tint_exposure[4]; // white-balance gains; w: 2^exposure
    float contrast, saturation;
};

// FullscreenSlotsPass (engine/passes/PassHelpers.h) is a render::PassWith: it keeps the handles
// PassFactories resolved (as h_) and supplies the constructor it calls. It draws grade.frag over `out`
// with `src` bound by its GLSL name, so src may be an imported image.
class GradePass final : public passes::FullscreenSlotsPass<GradeHandles, GradePush> {
  public:
    using FullscreenSlotsPass::FullscreenSlotsPass;

    static graph::PassTypeInfo declaration() {
        using namespace graph::decl;
        return {.name = "grade",
                .queue = graph::QueueKind::graphics,
                .slots = {{.name = "src", .accesses = kSampled, .doc = "linear colour to grade"},
                          {.name = "out", .accesses = kColor, .doc = "graded colour, the size of src"}},
                .params = {number("exposure", 0.0, -8.0, 8.0, "stops: the colour is scaled by 2^exposure"),
                           {.name = "tint",
                            .type = graph::ParamType::vector,
                            .default_value = std::vector<double>{1.0, 1.0, 1.0},
                            .min = 0.0,
                            .max = 4.0,
                            .sizes = {3},
                            .doc = "white balance: per-channel gains, linear RGB"},
                           number("contrast", 1.0, 0.0, 4.0, "power about middle grey (0.18); 1 = none"),
                           number("saturation", 1.0, 0.0, 4.0, "0 = grey, 1 = none, 2 = doubled chroma"),
                           {.name = "curve",
                            .type = graph::ParamType::string,
                            .default_value = std::string("none"),
                            .choices = {"none", "reinhard", "aces"},
                            .doc = "tone curve after the grade"}},
                .doc = "Colour grade: exposure, white balance, contrast, saturation and a tone curve."};
    }

    bool setup(const render::SetupContext& ctx, std::string* error) override {
        if (!passes::same_size(ctx, h_.src, h_.out, error)) return false;
        const std::string& curve = ctx.params()[h_.curve];
        const char* curve_define = curve == "reinhard" ? "1" : curve == "aces" ? "2" : "0";
        return create(ctx, "game/grade.frag", {{"CURVE", curve_define}}, h_.out,
                      {{h_.src.index(), "src", ctx.nearest_sampler}}, "grade", error);
    }

  private:
    // Every frame: the parameters as the shader reads them (a live edit changes them without a rebuild).
    GradePush push_constants(const render::RecordContext& ctx) const override {
        const render::PassParams p = ctx.params();
        return {
            {p.element(h_.tint, 0), p.element(h_.tint, 1), p.element(h_.tint, 2), std::exp2(p[h_.exposure])},
            p[h_.contrast],
            p[h_.saturation]};
    }
};

} // namespace

bool register_grade_pass(render::PassFactories& passes, std::string* error) {
    return passes.add<GradePass>(error);
}

} // namespace shroud::game
