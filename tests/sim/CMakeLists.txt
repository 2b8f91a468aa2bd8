# The RTS simulation (game/sim) and its assets, with no GPU: terrain queries on the committed
# terrain.glb, unit movement and its invariants (no overlap at rest, on the terrain, determinism),
# crowds through ramps (120 and 1000 units), selection, the RTS camera and its view of the map, loading of every model, and the generator reproducing assets/models byte for byte.
add_executable(shroud_sim_tests
  TerrainTest.cpp
  WorldTest.cpp
  CameraTest.cpp
  AssetsTest.cpp)
target_link_libraries(shroud_sim_tests PRIVATE shroud_sim shroud_scene shroud_warnings GTest::gtest_main)
target_compile_definitions(shroud_sim_tests PRIVATE
  SHROUD_SANITIZED=$<BOOL:${SHROUD_SANITIZE}>
  SHROUD_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  SHROUD_ASSETGEN_PATH="$<TARGET_FILE:shroud-assetgen>")
add_dependencies(shroud_sim_tests shroud-assetgen)
gtest_discover_tests(shroud_sim_tests TEST_PREFIX "sim." PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}"
                     DISCOVERY_TIMEOUT 60)
