// Declaration of the `imgui` pass type: a Dear ImGui overlay drawn onto a colour target that an
// earlier pass wrote (the record half lives in engine/ui/ImGuiPass.cpp).
#include "engine/graph/PassRegistry.h"
#include "engine/graph/PassTypeHelpers.h"

namespace shroud::graph {

void add_ui_types(PassRegistry& r) {
    using namespace decl;
    r.add({.name = "imgui",
           .queue = QueueKind::graphics,
           .slots = {color_output("out",
                                  "target the overlay is drawn over; its contents are kept (write it in an "
                                  "earlier pass and order this one with after = [...])")},
           .doc =
               "Dear ImGui overlay of the program that installed one (engine/ui/Overlay.h); records nothing "
               "when none is installed (headless runs, tests). Begins its own VkRenderPass, since ImGui 1.86 "
               "has no dynamic rendering.",
           .custom_rendering = true});
}

} // namespace shroud::graph
