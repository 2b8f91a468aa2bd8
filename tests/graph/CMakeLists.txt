# Headless tests of the graph compiler (engine/graph): no GPU, no Vulkan calls.
#   golden plans      assets/graphs/*.toml and data/ok_*.toml compiled and compared to golden/*.plan
#                     (SHROUD_UPDATE_GOLDEN=1 rewrites golden/ instead of comparing)
#   adversarial       data/bad_*.toml, each with `# expect: LINE:COL: message` comments
#   semantics, stress barriers, load/store ops, culling, order, sizes; a 10,000-pass graph
#   phases            each phase of the compiler (engine/graph/compiler/) on its own
#   views             the slot a graph file declares for its debug views (view_slot), of any name
add_executable(shroud_graph_tests
  TestRegistry.cpp
  GraphText.cpp
  GoldenTest.cpp
  BadGraphTest.cpp
  SemanticsTest.cpp
  StressTest.cpp
  ShaderPassTypesTest.cpp
  PassHandlesTest.cpp
  CompilerPhasesTest.cpp
  ViewsTest.cpp)
# shroud_render for the pass types shaders declare (render/ShaderPassTypes: glslang, no device);
# shroud_game_passes for the game's own types, which assets/graphs/ use.
target_link_libraries(shroud_graph_tests PRIVATE shroud_graph shroud_render shroud_game_passes shroud_warnings
                                                 GTest::gtest_main)
target_compile_definitions(shroud_graph_tests PRIVATE
  SHROUD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SHROUD_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  SHROUD_GRAPHS_DIR="${PROJECT_SOURCE_DIR}/assets/graphs")
gtest_discover_tests(shroud_graph_tests TEST_PREFIX "graph." PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}")
