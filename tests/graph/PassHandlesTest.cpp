// C++ pass types in one file (engine/render/PassHandles.h): handles are checked against the declaration
// when the type is registered, so a misspelt, mistyped, doubled or forgotten slot or parameter fails
// there with its name, never later as a wrong picture or a terminate. No GPU: a pass is never set up.
#include "GraphText.h"
#include "TestRegistry.h"

#include "engine/graph/PassTypeHelpers.h"
#include "engine/render/Pass.h"
#include "game/passes/GamePasses.h"

#include <gtest/gtest.h>

namespace shroud::graph::test {
namespace {

using namespace graph::decl;

PassTypeInfo glow_declaration() {
    return {.name = "glow",
            .queue = QueueKind::graphics,
            .slots = {{.name = "src", .accesses = kSampled}, {.name = "out", .accesses = kColor}},
            .params = {number("strength", 1.0, 0.0, 4.0, "unitless"),
                       integer("taps", 5, 1, 15, "taps"),
                       {.name = "mode",
                        .type = ParamType::string,
                        .default_value = std::string("add"),
                        .choices = {"add", "screen"}}},
            .doc = "a test pass"};
}

// A pass that records nothing: registration and reading parameters are what is tested.
struct NoRecord : render::Pass {
    bool setup(const render::SetupContext&, std::string*) override { return true; }
    void record(const render::RecordContext&) override {}
};

// The type glow_declaration() declares, its record half reading it through `H`: registering it checks
// H against the declaration.
template <class H>
struct GlowWith : NoRecord {
    static PassTypeInfo declaration() { return glow_declaration(); }
    using Handles = H;
    explicit GlowWith(const Handles&) {}
};

// Declared in another order than the declaration: handles go by name.
struct GlowHandles : render::PassHandles {
    render::Param<std::string> mode{this, "mode"};
    render::Param<int64_t> taps{this, "taps"};
    render::Param<float> strength{this, "strength"};
    render::Slot out{this, "out"}, src{this, "src"};
};
using Glow = GlowWith<GlowHandles>;

struct MisspeltSlot : render::PassHandles {
    render::Slot src{this, "source"}, out{this, "out"};
    render::Param<float> strength{this, "strength"};
    render::Param<int64_t> taps{this, "taps"};
    render::Param<std::string> mode{this, "mode"};
};

struct WrongType : render::PassHandles {
    render::Slot src{this, "src"}, out{this, "out"};
    render::Param<float> strength{this, "strength"};
    render::Param<float> taps{this, "taps"}; // an integer in the declaration
    render::Param<std::string> mode{this, "mode"};
};

struct Forgotten : render::PassHandles {
    render::Slot src{this, "src"};
    render::Param<float> strength{this, "strength"};
    render::Param<int64_t> taps{this, "taps"};
};

struct Doubled : render::PassHandles {
    render::Slot src{this, "src"}, out{this, "out"}, again{this, "src"};
    render::Param<float> strength{this, "strength"};
    render::Param<int64_t> taps{this, "taps"};
    render::Param<std::string> mode{this, "mode"};
};

struct TakenName : NoRecord {
    static PassTypeInfo declaration() {
        PassTypeInfo t = glow_declaration();
        t.name = "blur"; // a built-in
        return t;
    }
    using Handles = GlowHandles;
    explicit TakenName(const Handles&) {}
};

TEST(PassHandles, APassTypeInOneFileRegistersAndGraphsUseItByName) {
    render::PassFactories passes = render::builtin_pass_factories();
    std::string error;
    ASSERT_TRUE(passes.add<Glow>(&error)) << error;
    EXPECT_EQ(passes.missing(), "");
    uint32_t index = 0;
    ASSERT_NE(passes.registry().find("glow", &index), nullptr);
    ASSERT_TRUE(passes.get(index));
    EXPECT_NE(passes.get(index)(), nullptr);
    // The built-ins are unchanged; the copy has one type more.
    EXPECT_EQ(passes.registry().size(), render::builtin_pass_factories().registry().size() + 1);
    EXPECT_EQ(render::builtin_pass_factories().registry().find("glow"), nullptr);

    const Compiled c = compile_text(GraphText()
                                        .outputs({"out"})
                                        .image("src", "rgba8_unorm", {.import = "external"})
                                        .image("out", "rgba8_unorm", {.import = "external"})
                                        .pass("g", "glow",
                                              {.sampled = {{"src", "src"}},
                                               .color = {{"out", "out"}},
                                               .params = R"(taps = 9, mode = "screen")"}),
                                    passes.registry());
    ASSERT_TRUE(c.ok) << c.errors();
    ASSERT_EQ(c.plan.passes.size(), 1u);

    // Read through handles declared in another order than the declaration, each value is its own.
    Glow::Handles h;
    ASSERT_TRUE(h.resolve(glow_declaration(), &error)) << error;
    const render::PassParams p(c.plan.passes[0].params);
    EXPECT_EQ(p[h.taps], 9);
    EXPECT_EQ(p[h.mode], "screen");
    EXPECT_FLOAT_EQ(p[h.strength], 1.0f); // the default
    EXPECT_EQ(h.src.index(), 0u);
    EXPECT_EQ(h.out.index(), 1u);
}

TEST(PassHandles, AMisspeltHandleFailsRegistrationNamingIt) {
    render::PassFactories passes = render::builtin_pass_factories();
    std::string error;
    EXPECT_FALSE(passes.add<GlowWith<MisspeltSlot>>(&error));
    EXPECT_NE(error.find("pass type 'glow': the declaration has no slot named 'source'"), std::string::npos)
        << error;
    EXPECT_NE(error.find("slot 'src' has no handle"), std::string::npos) << error;
    EXPECT_EQ(passes.registry().find("glow"), nullptr); // nothing half-registered
}

TEST(PassHandles, AHandleOfTheWrongTypeFailsRegistration) {
    render::PassFactories passes = render::builtin_pass_factories();
    std::string error;
    EXPECT_FALSE(passes.add<GlowWith<WrongType>>(&error));
    EXPECT_NE(error.find("parameter 'taps' is an integer in the declaration, but its handle reads a number"),
              std::string::npos)
        << error;
}

TEST(PassHandles, ADeclaredSlotOrParameterWithoutAHandleFailsRegistration) {
    render::PassFactories passes = render::builtin_pass_factories();
    std::string error;
    EXPECT_FALSE(passes.add<GlowWith<Forgotten>>(&error));
    EXPECT_NE(error.find("slot 'out' has no handle"), std::string::npos) << error;
    EXPECT_NE(error.find("parameter 'mode' has no handle"), std::string::npos) << error;
}

TEST(PassHandles, TwoHandlesForOneSlotFailRegistration) {
    render::PassFactories passes = render::builtin_pass_factories();
    std::string error;
    EXPECT_FALSE(passes.add<GlowWith<Doubled>>(&error));
    EXPECT_NE(error.find("two handles for slot 'src'"), std::string::npos) << error;
}

TEST(PassHandles, ATakenNameFailsRegistration) {
    render::PassFactories passes = render::builtin_pass_factories();
    std::string error;
    EXPECT_FALSE(passes.add<TakenName>(&error));
    EXPECT_NE(error.find("pass type 'blur' is already registered"), std::string::npos) << error;
    std::string again;
    ASSERT_TRUE(passes.add<Glow>(&again)) << again;
    EXPECT_FALSE(passes.add<Glow>(&again));
}

// Every built-in record half's handles match its declaration (checked when the set is first built,
// which would stop the program), and the game's own type is registered beside them from game/.
TEST(PassHandles, TheBuiltInsAndTheGamesTypesAreComplete) {
    EXPECT_EQ(render::builtin_pass_factories().missing(), "");
    const render::PassFactories& game = game::game_pass_factories();
    EXPECT_EQ(game.missing(), "");
    uint32_t grade = 0;
    ASSERT_NE(game.registry().find("grade", &grade), nullptr);
    EXPECT_TRUE(game.get(grade));
    EXPECT_EQ(render::builtin_pass_factories().registry().find("grade"), nullptr);
}

} // namespace
} // namespace shroud::graph::test
