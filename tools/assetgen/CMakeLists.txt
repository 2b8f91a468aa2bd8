# shroud-assetgen: the deterministic generator of assets/models (see docs/ASSETS.md). Regenerate with
#   cmake --build <build> --target shroud-assetgen && <build>/tools/assetgen/shroud-assetgen assets/models
# No contraction of a*b+c into fused multiply-adds, so the bytes do not depend on the target CPU.
find_package(glm REQUIRED)
add_executable(shroud-assetgen main.cpp GltfWriter.cpp Mesh.cpp Models.cpp Terrain.cpp)
target_include_directories(shroud-assetgen PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(shroud-assetgen PRIVATE glm::glm shroud_platform shroud_warnings)
target_compile_options(shroud-assetgen PRIVATE -ffp-contract=off)
