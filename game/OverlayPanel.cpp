#include "game/OverlayPanel.h"
#include "game/passes/GamePasses.h"

#include "engine/graph/GraphParser.h"
#include "engine/graph/PassRegistry.h"
#include "game/App.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <variant>

namespace shroud::game {

namespace {

namespace fs = std::filesystem;

// The registry's declaration of a parameter, for defaults and ranges.
const graph::ParamInfo* param_info(const graph::PassDesc& pass, const std::string& name) {
    const graph::PassTypeInfo* type = game_pass_factories().registry().find(pass.type);
    if (!type) return nullptr;
    const int i = type->find_param(name);
    return i < 0 ? nullptr : &type->params[size_t(i)];
}

double to_number(const graph::ParamValue& v, double fallback) {
    if (const double* d = std::get_if<double>(&v)) return *d;
    if (const int64_t* n = std::get_if<int64_t>(&v)) return double(*n);
    if (const bool* b = std::get_if<bool>(&v)) return *b ? 1.0 : 0.0;
    return fallback;
}

double get_param(const graph::PassDesc& pass, const std::string& name) {
    for (const graph::ParamDesc& p : pass.params)
        if (p.name == name) return to_number(p.value, 0.0);
    const graph::ParamInfo* info = param_info(pass, name);
    return info ? to_number(info->default_value, 0.0) : 0.0;
}

void set_param(graph::PassDesc& pass, const std::string& name, double value) {
    const graph::ParamInfo* info = param_info(pass, name);
    const graph::ParamValue v = info && info->type == graph::ParamType::integer
                                    ? graph::ParamValue(int64_t(std::llround(value)))
                                    : graph::ParamValue(value);
    for (graph::ParamDesc& p : pass.params)
        if (p.name == name) {
            p.value = v;
            return;
        }
    pass.params.push_back({name, v, pass.loc});
}

std::vector<graph::PassDesc*> passes_of_type(graph::GraphDesc& desc, const char* type) {
    std::vector<graph::PassDesc*> out;
    for (graph::PassDesc& p : desc.passes)
        if (p.type == type && p.enabled) out.push_back(&p);
    return out;
}

// A slider over one parameter of every pass in `passes` (shown with the first one's value).
bool param_slider(const char* label, std::vector<graph::PassDesc*>& passes, const char* name, float lo,
                  float hi, bool integer, bool log = false) {
    if (passes.empty()) return false;
    bool changed = false;
    if (integer) {
        int v = int(get_param(*passes[0], name));
        changed = ImGui::SliderInt(label, &v, int(lo), int(hi));
        if (changed)
            for (graph::PassDesc* p : passes) set_param(*p, name, v);
    } else {
        float v = float(get_param(*passes[0], name));
        changed = ImGui::SliderFloat(label, &v, lo, hi, "%.3f", log ? ImGuiSliderFlags_Logarithmic : 0);
        if (changed)
            for (graph::PassDesc* p : passes) set_param(*p, name, v);
    }
    if (const graph::ParamInfo* info = param_info(*passes[0], name); info && ImGui::IsItemHovered())
        ImGui::SetTooltip("%s.%s: %s", passes.size() == 1 ? passes[0]->name.c_str() : passes[0]->type.c_str(),
                          name, info->doc.c_str());
    return changed;
}

} // namespace

std::vector<std::string> window_graphs(const std::string& current, const std::vector<std::string>& include_roots) {
    std::vector<std::string> out;
    std::error_code ec;
    std::vector<fs::path> folders = {graphs_folder()};
    const fs::path here = fs::path(current).parent_path();
    if (!here.empty() && !fs::equivalent(here, graphs_folder(), ec)) folders.push_back(here);
    for (const fs::path& folder : folders)
        for (const fs::directory_entry& e : fs::directory_iterator(folder, ec))
            if (e.path().extension() == ".toml") {
                graph::GraphDesc desc;
                graph::Diagnostics diags;
                if (!graph::parse_graph_file(e.path().string(), desc, diags, {include_roots})) continue;
                // A graph the window can run: it presents to the swapchain image (and gets the overlay).
                if (add_overlay_pass(desc)) out.push_back(e.path().string());
            }
    std::sort(out.begin(), out.end());
    return out;
}

bool toggle_ao(LiveGraph& live) {
    constexpr const char* kNoAo = "final_no_ao";
    const std::vector<std::string> views = live.view_names();
    if (std::find(views.begin(), views.end(), kNoAo) == views.end()) return false;
    live.options().view = live.options().view == kNoAo ? "" : kNoAo;
    live.rebuild();
    return true;
}

void draw_panel(PanelState& state, LiveGraph& live, render::Renderer& renderer, const FrameStats& stats) {
    if (!live.errors().empty()) {
        // A broken file: its diagnostics, while the last good graph keeps running.
        ImGui::SetNextWindowPos(ImVec2(10, ImGui::GetIO().DisplaySize.y - 10), ImGuiCond_Always,
                                ImVec2(0, 1));
        ImGui::SetNextWindowBgAlpha(0.85f);
        ImGui::Begin("Errors", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings);
        ImGui::TextColored(ImVec4(1.0f, 0.55f, 0.4f, 1.0f), "%s", live.status().c_str());
        ImGui::TextUnformatted(live.errors().c_str());
        ImGui::End();
    }
    if (!state.visible) return;
    // Sized to its content, at most 45% of the view's width and its height less a margin (then it
    // scrolls); collapsible from its title bar, which always shows the frame rate.
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSizeConstraints(ImVec2(0, 0), ImVec2(std::max(200.0f, display.x * 0.45f),
                                                           std::max(100.0f, display.y - 20.0f)));
    ImGui::SetNextWindowBgAlpha(0.8f);
    // A small view starts with the panel's sections closed.
    const ImGuiTreeNodeFlags open = display.y >= 600.0f ? ImGuiTreeNodeFlags_DefaultOpen : 0;
    char title[96];
    std::snprintf(title, sizeof title, "Shroud  %.1f ms  %.0f fps  (F1)###panel", stats.frame_ms,
                  stats.frame_ms > 0 ? 1000.0 / stats.frame_ms : 0.0);
    if (!ImGui::Begin(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::End();
        return;
    }
    // Sliders and combos a fixed width: the labels right of them always fit.
    ImGui::PushItemWidth(ImGui::GetFontSize() * 11.0f);
    ImGui::Text("%ux%u, AO %s (O)", stats.extent.width, stats.extent.height,
                live.options().view == "final_no_ao" ? "off" : "on");
    ImGui::Text("drawn %u, culled %u, %u batches", stats.drawn, stats.culled, stats.batches);
    if (stats.units) ImGui::Text("units %u, selected %u", stats.units, stats.selected);
    bool vsync = stats.vsync, fullscreen = stats.fullscreen;
    if (ImGui::Checkbox("vsync (V)", &vsync)) state.toggle_vsync = true;
    ImGui::SameLine();
    if (ImGui::Checkbox("fullscreen (F11)", &fullscreen)) state.toggle_fullscreen = true;
    if (ImGui::Button("screenshot (F12)")) state.screenshot = true; // its own line: fits a small view
    if (!stats.screenshot_message.empty()) ImGui::TextDisabled("%s", stats.screenshot_message.c_str());

    if (ImGui::CollapsingHeader("GPU time per pass", open) &&
        renderer.executor().valid()) {
        const graph::CompiledGraph& plan = renderer.executor().plan();
        double total = 0.0;
        if (ImGui::BeginTable("passes", 2, ImGuiTableFlags_SizingFixedFit)) {
            for (size_t i = 0; i < plan.passes.size(); ++i) {
                const double ms = i < state.pass_ms.size() ? state.pass_ms[i] : 0.0;
                total += ms;
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(plan.passes[i].name.c_str());
                ImGui::TableNextColumn();
                ImGui::Text("%.3f ms", ms);
            }
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted("GPU total");
            ImGui::TableNextColumn();
            ImGui::Text("%.3f ms", total);
            // The rest of the frame: waiting, the CPU's work and the present (which, on lavapipe, also
            // waits for the GPU and copies the image to the window: it overlaps the passes above).
            const struct {
                const char* name;
                double ms;
            } rest[] = {{"waiting for the frame slot", stats.wait_ms},
                        {"CPU: game, overlay, record", stats.cpu_ms},
                        {"acquire, submit, present", stats.present_ms},
                        {"frame (present to present)", stats.frame_ms}};
            for (const auto& r : rest) {
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextDisabled("%s", r.name);
                ImGui::TableNextColumn();
                ImGui::TextDisabled("%.3f ms", r.ms);
            }
            ImGui::EndTable();
        }
    }

    bool rebuild = false;
    graph::GraphDesc& desc = live.desc();
    if (ImGui::CollapsingHeader("Graph and view", open)) {
        const std::string current = live.options().path;
        const std::string shown = fs::path(current).filename().string();
        if (ImGui::BeginCombo("graph", shown.c_str())) {
            if (ImGui::IsWindowAppearing()) state.graphs = window_graphs(current, live.options().include_roots);
            for (const std::string& f : state.graphs) {
                const bool selected = f == current;
                if (ImGui::Selectable(fs::path(f).filename().string().c_str(), selected) && !selected) {
                    render::GraphOptions o = live.options();
                    o.path = f;
                    o.overrides.clear(); // --set names passes of the first graph
                    o.view.clear();      // the new graph's own view (the old one's may not exist)
                    live.load(o);        // on failure the errors window says why
                }
            }
            ImGui::EndCombo();
        }
        const std::vector<std::string> views = live.view_names();
        const std::string view = live.options().view.empty()
                                     ? (desc.default_view.name.empty() ? "(none)" : desc.default_view.name)
                                     : live.options().view;
        if (ImGui::BeginCombo("view", view.c_str())) {
            for (const std::string& v : views)
                if (ImGui::Selectable(v.c_str(), v == view) && v != view) {
                    live.options().view = v;
                    rebuild = true;
                }
            ImGui::EndCombo();
        }
        if (!live.status().empty()) ImGui::TextDisabled("hot reload: %s", live.status().c_str());
    }

    std::vector<graph::PassDesc*> ssao = passes_of_type(desc, "ssao");
    std::vector<graph::PassDesc*> blur = passes_of_type(desc, "blur");
    if ((!ssao.empty() || !blur.empty()) && ImGui::CollapsingHeader("SSAO", open)) {
        rebuild |= param_slider("radius", ssao, "radius", 0.05f, 8.0f, false, true);
        rebuild |= param_slider("samples", ssao, "samples", 1, 64, true);
        rebuild |= param_slider("intensity", ssao, "intensity", 0.0f, 4.0f, false);
        rebuild |= param_slider("epsilon", ssao, "epsilon", 0.0f, 0.5f, false);
        rebuild |= param_slider("full threshold", ssao, "full_threshold", 0.0f, 2.0f, false);
        rebuild |= param_slider("no threshold", ssao, "no_threshold", 0.0f, 4.0f, false);
        rebuild |= param_slider("power", ssao, "power", 0.1f, 8.0f, false);
        // Resolution scale: the size of the resource the (first) ssao pass writes, and of what the packed
        // blur passes write from it (they run at the AO's size).
        if (!ssao.empty()) {
            std::vector<std::string> chain;
            for (const graph::SlotUse& u : ssao[0]->uses)
                if (u.access == graph::Access::color && u.slot == "ao") chain.push_back(u.resource);
            const auto find = [&](const std::string& name) -> graph::ResourceDesc* {
                for (graph::ResourceDesc& r : desc.resources)
                    if (r.name == name) return &r;
                return nullptr;
            };
            for (size_t i = 0; i < chain.size(); ++i) {
                const graph::ResourceDesc* in = find(chain[i]);
                if (!in || in->format != "rgba16_sfloat") continue; // only packed AO keeps its size
                for (const graph::PassDesc* b : blur) {
                    bool reads = false;
                    for (const graph::SlotUse& u : b->uses)
                        reads = reads || (u.access == graph::Access::sampled && u.slot == "ao" &&
                                          u.resource == chain[i]);
                    if (!reads) continue;
                    for (const graph::SlotUse& u : b->uses)
                        if (u.access == graph::Access::color && u.slot == "out" &&
                            std::find(chain.begin(), chain.end(), u.resource) == chain.end())
                            chain.push_back(u.resource);
                }
            }
            if (graph::ResourceDesc* first = chain.empty() ? nullptr : find(chain[0])) {
                float scale = first->width ? 1.0f : first->scale_x;
                if (ImGui::SliderFloat("resolution scale", &scale, 0.25f, 1.0f, "%.2f")) {
                    for (const std::string& name : chain) {
                        if (graph::ResourceDesc* r = find(name)) {
                            r->width = r->height = 0;
                            r->scale_x = r->scale_y = scale;
                        }
                    }
                    rebuild = true;
                }
            }
        }
        rebuild |= param_slider("blur size (taps)", blur, "kernel", 1, 63, true);
        rebuild |= param_slider("blur depth threshold", blur, "depth_threshold", 0.0f, 1.0f, false);
        rebuild |= param_slider("blur normal threshold", blur, "normal_threshold", -1.0f, 1.0f, false);
        rebuild |= param_slider("blur interleave", blur, "interleave", 1, 8, true);
    }
    ImGui::PopItemWidth();
    ImGui::End();
    if (rebuild) live.rebuild();
}

} // namespace shroud::game
