// A GPU test fixture for graphs: a validated context (ValidatedGpuTest), a shader library and a graph
// executor per test, and render(): build a graph, draw one frame into an RGBA8 image bound to an
// import, read it back. Derive a suite from it and create the context in SetUpTestSuite, e.g.
//
//   class MyPassTest : public test_support::GraphRenderTest {
//     protected:
//       static void SetUpTestSuite() { create_context("my_pass_tests"); }
//   };
#pragma once

#include "engine/graph/GraphParser.h"
#include "engine/render/Executor.h"
#include "engine/vk/Context.h"
#include "engine/vk/Resources.h"
#include "tests/support/ValidatedGpuTest.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace shroud::test_support {

class GraphRenderTest : public ValidatedGpuTest {
  protected:
    void make_objects() override {
        shaders_ = std::make_unique<render::ShaderLibrary>(
            context_->device(),
            [](VkObjectType t, uint64_t h, const char* n) { context_->set_name(t, h, n); });
        executor_ = std::make_unique<render::GraphExecutor>(*context_, pass_types(), *shaders_);
    }
    // The pass types graphs may use: a suite that registers its own overrides this.
    virtual const render::PassFactories& pass_types() const { return render::builtin_pass_factories(); }
    void release_objects() override {
        executor_.reset();
        targets_.clear();
        shaders_.reset();
    }

    graph::GraphDesc parse(const std::string& path) {
        graph::GraphDesc desc;
        graph::Diagnostics diags;
        EXPECT_TRUE(graph::parse_graph_file(path, desc, diags)) << diags.format_all(desc.files);
        return desc;
    }

    // Builds `desc` at `extent`, renders one frame into RGBA8 targets bound to the imports `targets`
    // and reads each back (empty images after a failure, which is reported).
    std::vector<std::vector<uint8_t>> render(const graph::GraphDesc& desc, VkExtent2D extent,
                                             const std::vector<std::string>& targets) {
        graph::CompileOptions options;
        options.output_extent = extent;
        options.swapchain_format = VK_FORMAT_R8G8B8A8_UNORM;
        options.swapchain_final_layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
        graph::Diagnostics diags;
        std::string error;
        vkDeviceWaitIdle(context_->device());
        std::vector<std::vector<uint8_t>> out(targets.size());
        if (!executor_->build(desc, options, diags, &error)) {
            ADD_FAILURE() << diags.format_all(desc.files) << error;
            return out;
        }
        vk::ImageDesc id;
        id.format = VK_FORMAT_R8G8B8A8_UNORM;
        id.extent = extent;
        id.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                   VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT;
        id.name = "test target";
        targets_.clear();
        std::vector<uint32_t> indices;
        for (const std::string& t : targets) {
            targets_.push_back(vk::Image::create(*context_, id));
            indices.push_back(executor_->import_index(t));
            EXPECT_NE(indices.back(), graph::kNone) << "no import '" << t << "'";
            if (indices.back() == graph::kNone) return out;
            executor_->set_import(indices.back(), {targets_.back().image(), targets_.back().view()});
        }
        context_->immediate_submit([&](VkCommandBuffer cmd) { executor_->record(cmd, 0); });
        for (size_t i = 0; i < targets.size(); ++i) {
            const graph::PlanResource& r = executor_->plan().resources[indices[i]];
            out[i] =
                vk::read_back_image(*context_, targets_[i].image(), id.format, extent, r.final_state.layout,
                                    r.final_state.stages, r.final_state.access, r.final_state.layout);
        }
        return out;
    }
    std::vector<uint8_t> render(const graph::GraphDesc& desc, VkExtent2D extent, const char* target) {
        return render(desc, extent, std::vector<std::string>{target}).front();
    }

    static std::array<int, 4> pixel(const std::vector<uint8_t>& rgba, VkExtent2D e, uint32_t x, uint32_t y) {
        const uint8_t* p = &rgba[(size_t(y) * e.width + x) * 4];
        return {p[0], p[1], p[2], p[3]};
    }

    static void expect_near(std::array<int, 4> got, std::array<float, 4> want, const char* where) {
        for (int c = 0; c < 4; ++c)
            EXPECT_NEAR(got[c], std::lround(want[c] * 255.0f), 2) << where << " channel " << c;
    }

    std::unique_ptr<render::ShaderLibrary> shaders_;
    std::unique_ptr<render::GraphExecutor> executor_;
    std::vector<vk::Image> targets_;
};

} // namespace shroud::test_support
