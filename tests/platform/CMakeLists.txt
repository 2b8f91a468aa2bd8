# The platform layer (running programs, files, the command line) and the tools that run programs.
add_executable(shroud_platform_tests ProcessTest.cpp FileTest.cpp CommandLineTest.cpp)
target_link_libraries(shroud_platform_tests PRIVATE shroud_platform GTest::gtest_main shroud_warnings)
target_include_directories(shroud_platform_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(shroud_platform_tests PRIVATE SHROUD_GRAPH_PATH="$<TARGET_FILE:shroud-graph>"
                                                         SHROUD_GRAPHS_DIR="${PROJECT_SOURCE_DIR}/assets/graphs")
add_dependencies(shroud_platform_tests shroud-graph)
gtest_discover_tests(shroud_platform_tests TEST_PREFIX "platform." DISCOVERY_TIMEOUT 60)
