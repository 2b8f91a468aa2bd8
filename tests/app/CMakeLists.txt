# shroud-rts as a user runs it: the headless scripted session, a window under Xvfb, hot reload with
# broken files, bad glTF files. Each test starts the program as a child process. And the command line
# of every program (OptionsTest.cpp; shroud-rts's options also parsed in-process, from game/), and the
# window's controls fed made-up events (ControlsTest.cpp, game/Input.cpp).
add_executable(shroud_app_tests AppTest.cpp ControlsTest.cpp HotReloadTest.cpp OptionsTest.cpp Spawn.cpp
                                ${PROJECT_SOURCE_DIR}/game/Options.cpp ${PROJECT_SOURCE_DIR}/game/Input.cpp)
target_include_directories(shroud_app_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(shroud_app_tests PRIVATE shroud_render GTest::gtest_main shroud_warnings)
target_compile_definitions(shroud_app_tests PRIVATE SHROUD_RTS_PATH="$<TARGET_FILE:shroud-rts>"
                                                    SHROUD_SHADERC_PATH="$<TARGET_FILE:shroud-shaderc>"
                                                    SHROUD_AOBENCH_PATH="$<TARGET_FILE:shroud-aobench>"
                                                    SHROUD_GRAPH_PATH="$<TARGET_FILE:shroud-graph>"
                                                    SHROUD_FIGURES_PATH="$<TARGET_FILE:shroud-figures>"
                                                    SHROUD_ASSETGEN_PATH="$<TARGET_FILE:shroud-assetgen>")
add_dependencies(shroud_app_tests shroud-rts shroud-shaderc shroud-aobench shroud-graph shroud-figures
                 shroud-assetgen)
# The sessions advance by frames; the time-out only catches a hang, on a loaded machine too.
gtest_discover_tests(shroud_app_tests PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}" DISCOVERY_TIMEOUT 60 TIMEOUT 600)

# Hot reload in-process, by the frame's pixels (LiveGraph on lavapipe, validation on).
add_executable(shroud_live_graph_tests LiveGraphTest.cpp ${PROJECT_SOURCE_DIR}/game/LiveGraph.cpp)
target_include_directories(shroud_live_graph_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(shroud_live_graph_tests PRIVATE shroud_game_passes shroud_render shroud_platform GTest::gtest_main shroud_warnings)
target_compile_definitions(shroud_live_graph_tests PRIVATE SHROUD_SHADERC_PATH="$<TARGET_FILE:shroud-shaderc>")
add_dependencies(shroud_live_graph_tests shroud-shaderc)
gtest_discover_tests(shroud_live_graph_tests PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}" DISCOVERY_TIMEOUT 60 TIMEOUT 600)
