// GpuScene on lavapipe with validation (SHROUD_VALIDATION=1 from the test environment): uploads,
// culling, batching and the instance buffer layout; no validation message may appear.
#include "engine/render/GpuScene.h"
#include "engine/scene/Lod.h"
#include "engine/scene/MeshBuilders.h"
#include "engine/scene/TestScenes.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace shroud::render {
namespace {

class GpuSceneTest : public ::testing::Test {
  protected:
    void SetUp() override {
        messages_before_ = vk::Context::process_message_count();
        vk::ContextDesc desc;
        desc.app_name = "shroud scene tests";
        desc.validation = true;
        std::string error;
        context_ = vk::Context::create(desc, &error);
        ASSERT_NE(context_, nullptr) << error;
    }
    void TearDown() override {
        if (context_) {
            for (const std::string& m : context_->validation_messages()) {
                ADD_FAILURE() << m;
            }
            EXPECT_EQ(context_->validation_message_count(), 0u);
        }
        context_.reset();
        EXPECT_EQ(vk::Context::process_message_count(), messages_before_) << "messages while destroying";
    }
    std::unique_ptr<vk::Context> context_;
    uint64_t messages_before_ = 0;
};

// Ten unit boxes on the X axis at x = +-2, +-4, ..., +-10, and two spheres at x = +-3.
scene::SceneData row_scene() {
    scene::SceneData s;
    const scene::MeshData box = scene::build_box();
    const scene::MeshData sphere = scene::build_uv_sphere(0.5f, 16, 8);
    const uint32_t box_mesh = s.add_mesh("box", box.vertices, box.indices);
    const uint32_t sphere_mesh = s.add_mesh("sphere", sphere.vertices, sphere.indices);
    for (int i = 1; i <= 5; ++i) {
        for (float side : {1.0f, -1.0f}) {
            scene::Instance inst;
            inst.mesh = box_mesh;
            inst.model = glm::translate(glm::mat4(1.0f), {side * 2.0f * static_cast<float>(i), 0.0f, 0.0f});
            inst.base_color = glm::vec4(static_cast<float>(i) / 10.0f, side, 0.0f, 1.0f);
            s.instances.push_back(inst);
        }
    }
    for (float side : {1.0f, -1.0f}) {
        scene::Instance inst;
        inst.mesh = sphere_mesh;
        inst.model = glm::translate(glm::mat4(1.0f), {side * 3.0f, 0.0f, 0.0f});
        s.instances.push_back(inst);
    }
    // A camera at the origin looking down +X sees exactly the instances with x > 0.
    s.camera.position = {0.0f, 0.0f, 0.0f};
    s.camera.target = {1.0f, 0.0f, 0.0f};
    s.camera.near = 0.1f;
    s.camera.far = 100.0f;
    return s;
}

TEST_F(GpuSceneTest, CullsHalfAndBatchesByMesh) {
    const scene::SceneData data = row_scene();
    std::string error;
    auto gpu = GpuScene::create(*context_, data, 2, &error);
    ASSERT_NE(gpu, nullptr) << error;
    EXPECT_EQ(gpu->frames_in_flight(), 2u);
    EXPECT_NE(gpu->vertex_buffer(), VK_NULL_HANDLE);
    EXPECT_NE(gpu->index_buffer(), VK_NULL_HANDLE);
    for (uint32_t f = 0; f < 2; ++f) {
        EXPECT_NE(gpu->instance_buffer(f), VK_NULL_HANDLE);
        EXPECT_EQ(gpu->instance_buffer_size(f), data.instances.size() * sizeof(shared::InstanceData));
        EXPECT_EQ(gpu->drawn_instances(f), data.instances.size()); // create() fills every slot unculled
        EXPECT_EQ(gpu->culled_instances(f), 0u);
    }
    EXPECT_NE(gpu->instance_buffer(0), gpu->instance_buffer(1));

    const glm::mat4 view_proj = data.camera.projection(16.0f / 9.0f) * data.camera.view();
    gpu->update(1, data.instances, view_proj);
    EXPECT_EQ(gpu->drawn_instances(1), 6u);
    EXPECT_EQ(gpu->culled_instances(1), 6u);
    EXPECT_EQ(gpu->drawn_instances(1) + gpu->culled_instances(1), data.instances.size());
    EXPECT_EQ(gpu->batch_count(1), 2u);
    EXPECT_EQ(gpu->drawn_instances(0), data.instances.size()); // other slot untouched

    // The slot's buffer holds the visible boxes (in input order), then the visible sphere.
    shared::InstanceData written[6];
    std::memcpy(written, gpu->mapped_instances(1), sizeof(written));
    for (int i = 0; i < 5; ++i) {
        EXPECT_FLOAT_EQ(written[i].model[3].x, 2.0f * static_cast<float>(i + 1));
        EXPECT_EQ(written[i].base_color, glm::vec4(static_cast<float>(i + 1) / 10.0f, 1.0f, 0.0f, 1.0f));
        EXPECT_EQ(written[i].normal, glm::mat4(1.0f));
    }
    EXPECT_FLOAT_EQ(written[5].model[3].x, 3.0f);

    // Transforms change per frame: move everything behind the camera.
    std::vector<scene::Instance> moved = data.instances;
    for (scene::Instance& inst : moved) {
        inst.model[3].x = -std::abs(inst.model[3].x);
    }
    gpu->update(1, moved, view_proj);
    EXPECT_EQ(gpu->drawn_instances(1), 0u);
    EXPECT_EQ(gpu->culled_instances(1), moved.size());
    EXPECT_EQ(gpu->batch_count(1), 0u);

    // Growing past the capacity replaces the buffer and says so.
    const uint64_t generation = gpu->instance_buffer_generation(0);
    std::vector<scene::Instance> many;
    for (int k = 0; k < 3; ++k) {
        many.insert(many.end(), data.instances.begin(), data.instances.end());
    }
    gpu->update(0, many, view_proj);
    EXPECT_GT(gpu->instance_buffer_generation(0), generation);
    EXPECT_GE(gpu->instance_capacity(0), many.size());
    EXPECT_EQ(gpu->drawn_instances(0), 18u);
    EXPECT_EQ(gpu->culled_instances(0), 18u);
    // No growth when it fits.
    const uint64_t grown = gpu->instance_buffer_generation(0);
    gpu->update(0, data.instances, view_proj);
    EXPECT_EQ(gpu->instance_buffer_generation(0), grown);
}

// Mirrored instances (negative determinant) are batched apart from the others of their mesh, so
// draw() can give them a clockwise front face.
TEST_F(GpuSceneTest, MirroredInstancesGetTheirOwnBatch) {
    scene::SceneData data = row_scene();
    data.instances[0].model = glm::scale(data.instances[0].model, {-1.0f, 1.0f, 1.0f}); // box at x = 2
    data.instances[2].model = glm::scale(data.instances[2].model, {1.0f, -2.0f, 1.0f}); // box at x = 4
    std::string error;
    auto gpu = GpuScene::create(*context_, data, 1, &error);
    ASSERT_NE(gpu, nullptr) << error;
    const glm::mat4 view_proj = data.camera.projection(16.0f / 9.0f) * data.camera.view();
    gpu->update(0, data.instances, view_proj);
    EXPECT_EQ(gpu->drawn_instances(0), 6u);
    EXPECT_EQ(gpu->batch_count(0), 3u); // boxes, mirrored boxes, spheres
    // Layout: the plain visible boxes (x = 6, 8, 10), then the mirrored ones (x = 2, 4), then the sphere.
    shared::InstanceData written[6];
    std::memcpy(written, gpu->mapped_instances(0), sizeof(written));
    const float xs[6] = {6.0f, 8.0f, 10.0f, 2.0f, 4.0f, 3.0f};
    for (int i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(written[i].model[3].x, xs[i]) << i;
}

// Levels of detail: each instance is drawn at the coarsest level whose error projects below the bound
// (the instances are camera-relative: the eye at the origin); near and far copies of one mesh go into
// separate batches, and a bound of 0 draws every instance whole.
TEST_F(GpuSceneTest, FarInstancesDrawCoarserLevels) {
    scene::SceneData data;
    const scene::MeshData sphere = scene::build_uv_sphere(1.0f, 48, 24);
    data.add_mesh("sphere", sphere.vertices, sphere.indices);
    scene::build_lods(data);
    ASSERT_GE(data.meshes[0].lods.size(), 2u);
    for (float x : {3.0f, 400.0f}) data.instances.push_back({0, glm::translate(glm::mat4(1.0f), {x, 0.0f, 0.0f}), {}});
    data.camera.position = {0.0f, 0.0f, 0.0f};
    data.camera.target = {1.0f, 0.0f, 0.0f};
    data.camera.far = 1000.0f;
    std::string error;
    auto gpu = GpuScene::create(*context_, data, 1, &error);
    ASSERT_NE(gpu, nullptr) << error;
    const glm::mat4 proj = data.camera.projection(1.0f);
    const glm::mat4 view_proj = proj * data.camera.view();
    const LodSelection lod{0.5f * 720.0f * std::abs(proj[1][1]), 1.0f};
    gpu->update(0, data.instances, view_proj, lod);
    ASSERT_EQ(gpu->batch_count(0), 2u);
    EXPECT_EQ(gpu->batch_lod(0, 0), 0u) << "3 units away the sphere is drawn whole";
    EXPECT_GT(gpu->batch_lod(0, 1), 0u) << "400 units away a coarser level is enough";
    const scene::MeshLod& far = data.meshes[0].lods[gpu->batch_lod(0, 1) - 1];
    EXPECT_EQ(gpu->drawn_triangles(0), data.meshes[0].index_count / 3 + far.index_count / 3);
    gpu->update(0, data.instances, view_proj, {});
    EXPECT_EQ(gpu->batch_count(0), 1u);
    EXPECT_EQ(gpu->drawn_triangles(0), 2u * data.meshes[0].index_count / 3);
}

// An instance whose matrix collapses its mesh to a point or a line covers no pixel and is culled; a
// flattened (planar) one still draws.
TEST_F(GpuSceneTest, CollapsedInstancesAreCulled) {
    scene::SceneData data = row_scene();
    data.instances[0].model = glm::scale(data.instances[0].model, glm::vec3(0.0f));            // a point
    data.instances[2].model = glm::scale(data.instances[2].model, {0.0f, 0.0f, 1.0f});         // a line
    data.instances[4].model = glm::scale(data.instances[4].model, {1.0f, 0.0f, 1.0f});         // a plane
    std::string error;
    auto gpu = GpuScene::create(*context_, data, 1, &error);
    ASSERT_NE(gpu, nullptr) << error;
    const glm::mat4 view_proj = data.camera.projection(16.0f / 9.0f) * data.camera.view();
    gpu->update(0, data.instances, view_proj);
    EXPECT_EQ(gpu->drawn_instances(0), 4u); // 6 visible, less the point and the line
    EXPECT_EQ(gpu->culled_instances(0), 8u);
}

// The ray buffers (GpuScene::rays(), for the rtao pass): every instance is traced, culled or not, and
// the hierarchy follows each update(); a scene grown past the buffers traces what they hold and says
// how many it left out, until the next rays() call (a graph build) grows them.
TEST_F(GpuSceneTest, RayBuffersHoldEveryInstanceAndGrowWithTheScene) {
    const scene::SceneData data = row_scene();
    std::string error;
    auto gpu = GpuScene::create(*context_, data, 2, &error);
    ASSERT_NE(gpu, nullptr) << error;
    const GpuScene::RayBuffers* rays = gpu->rays(&error);
    ASSERT_NE(rays, nullptr) << error;
    EXPECT_EQ(rays->capacity, data.instances.size());
    ASSERT_EQ(rays->instances.size(), 2u);
    const glm::mat4 view_proj = data.camera.projection(16.0f / 9.0f) * data.camera.view();
    EXPECT_EQ(gpu->update(1, data.instances, view_proj), 0u);
    EXPECT_EQ(gpu->culled_instances(1), 6u);
    // All 12 instances are in the slot's hierarchy, the culled ones too: 2 n - 1 nodes, one per leaf.
    const auto* nodes = static_cast<const scene::BvhNode*>(rays->instance_nodes[1].mapped());
    uint32_t leaves = 0;
    for (uint32_t i = 0; i < 2 * data.instances.size() - 1; ++i) leaves += nodes[i].count;
    EXPECT_EQ(leaves, data.instances.size());
    // Three more instances than the buffers hold: the first 12 are traced, 3 are left out.
    std::vector<scene::Instance> grown = data.instances;
    for (int i = 0; i < 3; ++i) grown.push_back(data.instances[0]);
    EXPECT_EQ(gpu->update(0, grown, view_proj), 3u);
    // The next call grows them (the instance buffers grew with the scene), and nothing is left out.
    rays = gpu->rays(&error);
    ASSERT_NE(rays, nullptr) << error;
    EXPECT_GE(rays->capacity, grown.size());
    EXPECT_EQ(gpu->update(0, grown, view_proj), 0u);
    EXPECT_EQ(gpu->update(1, grown, view_proj), 0u);
}

TEST_F(GpuSceneTest, ShowcaseUploadsAndCulls) {
    // The upload and its barrier go through validation; drawing needs a pipeline, which the render
    // pass GPU tests cover.
    const scene::SceneData data = scene::showcase_scene();
    std::string error;
    auto gpu = GpuScene::create(*context_, data, 3, &error);
    ASSERT_NE(gpu, nullptr) << error;
    const glm::mat4 view_proj = data.camera.projection(1.0f) * data.camera.view();
    for (uint32_t f = 0; f < 3; ++f) {
        gpu->update(f, data.instances, view_proj);
        EXPECT_EQ(gpu->drawn_instances(f) + gpu->culled_instances(f), data.instances.size());
        EXPECT_GT(gpu->drawn_instances(f), 0u);
    }
    EXPECT_EQ(gpu->data().instances.size(), data.instances.size());
}

TEST_F(GpuSceneTest, RejectsInconsistentData) {
    std::string error;
    scene::SceneData data = row_scene();
    EXPECT_EQ(GpuScene::create(*context_, data, 0, &error), nullptr);
    EXPECT_NE(error.find("frames_in_flight"), std::string::npos) << error;
    data.instances[3].mesh = 9;
    EXPECT_EQ(GpuScene::create(*context_, data, 2, &error), nullptr);
    EXPECT_NE(error.find("instance 3 names mesh 9"), std::string::npos) << error;
    data = row_scene();
    data.indices[5] = 100000;
    EXPECT_EQ(GpuScene::create(*context_, data, 2, &error), nullptr);
    EXPECT_NE(error.find("outside the vertex pool"), std::string::npos) << error;
    data = row_scene();
    data.meshes[1].index_count += 3;
    EXPECT_EQ(GpuScene::create(*context_, data, 2, &error), nullptr);
    EXPECT_NE(error.find("outside the index pool"), std::string::npos) << error;
    // An empty scene is fine.
    auto empty = GpuScene::create(*context_, scene::SceneData{}, 1, &error);
    ASSERT_NE(empty, nullptr) << error;
    empty->update(0, {}, glm::mat4(1.0f));
    EXPECT_EQ(empty->drawn_instances(0), 0u);
}

TEST(NormalMatrix, InverseTransposeOrIdentity) {
    const glm::mat4 scale = glm::scale(glm::mat4(1.0f), {2.0f, 4.0f, 0.5f});
    const glm::mat4 n = normal_matrix(scale);
    EXPECT_FLOAT_EQ(n[0][0], 0.5f);
    EXPECT_FLOAT_EQ(n[1][1], 0.25f);
    EXPECT_FLOAT_EQ(n[2][2], 2.0f);
    EXPECT_FLOAT_EQ(n[3][3], 1.0f);
    EXPECT_EQ(normal_matrix(glm::scale(glm::mat4(1.0f), {1.0f, 0.0f, 1.0f})), glm::mat4(1.0f));
    glm::mat4 bad(1.0f);
    bad[0][0] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(normal_matrix(bad), glm::mat4(1.0f));
    const glm::mat4 rot = glm::rotate(glm::mat4(1.0f), 0.7f, glm::vec3(0, 1, 0));
    const glm::mat4 nr = normal_matrix(glm::translate(rot, {5, 6, 7}));
    for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) {
            EXPECT_NEAR(nr[c][r], rot[c][r], 1e-6f);
        }
    }
}

} // namespace
} // namespace shroud::render
