# Scene layer: camera, mesh builders, procedural scenes, the glTF loader (round trips and adversarial
# files, all written by the tests into a temporary folder) and GpuScene on lavapipe under validation.
add_executable(shroud_scene_tests
  GltfTestUtil.cpp
  CameraTest.cpp
  MeshBuildersTest.cpp
  TestScenesTest.cpp
  GltfLoaderTest.cpp
  GltfBadFilesTest.cpp
  GpuSceneTest.cpp
  LodTest.cpp
  BvhTest.cpp)
target_link_libraries(shroud_scene_tests PRIVATE shroud_render shroud_scene shroud_warnings GTest::gtest_main)
gtest_discover_tests(shroud_scene_tests TEST_PREFIX "scene." PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}"
                     DISCOVERY_TIMEOUT 60)
