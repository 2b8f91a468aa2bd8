add_executable(shroud_gpu_tests GraphGpuTest.cpp SsaoGpuTest.cpp GoldenImageTest.cpp ShaderPassTest.cpp CppPassTest.cpp FrameTimelineTest.cpp
                                DepthRangeTest.cpp ScenePassTest.cpp)
target_link_libraries(shroud_gpu_tests PRIVATE shroud_render shroud_game_passes GTest::gtest_main shroud_warnings)
target_compile_definitions(shroud_gpu_tests PRIVATE SHROUD_GPU_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                    SHROUD_GRAPHS_DIR="${PROJECT_SOURCE_DIR}/assets/graphs")
gtest_discover_tests(shroud_gpu_tests PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}" DISCOVERY_TIMEOUT 60)

# Its own binary: it replaces the global operator new, and runs without the validation layer (which
# allocates for every command it tracks).
add_executable(shroud_frame_allocation_tests FrameAllocationTest.cpp)
target_link_libraries(shroud_frame_allocation_tests PRIVATE shroud_render GTest::gtest_main shroud_warnings)
target_compile_definitions(shroud_frame_allocation_tests PRIVATE SHROUD_GRAPHS_DIR="${PROJECT_SOURCE_DIR}/assets/graphs")
gtest_discover_tests(shroud_frame_allocation_tests PROPERTIES ENVIRONMENT "SHROUD_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                     DISCOVERY_TIMEOUT 60)

# Its own binary: the device memory budget is read when the context is created.
add_executable(shroud_memory_budget_tests MemoryBudgetTest.cpp)
target_link_libraries(shroud_memory_budget_tests PRIVATE shroud_render GTest::gtest_main shroud_warnings)
target_compile_definitions(shroud_memory_budget_tests PRIVATE SHROUD_GRAPHS_DIR="${PROJECT_SOURCE_DIR}/assets/graphs")
gtest_discover_tests(shroud_memory_budget_tests PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}" DISCOVERY_TIMEOUT 60)

# The sample RTS scene's frames (game/sim builds it): AO never blackens a pixel.
if(TARGET shroud_sim)
  add_executable(shroud_ao_frame_tests AoFrameTest.cpp)
  target_link_libraries(shroud_ao_frame_tests PRIVATE shroud_render shroud_game_passes shroud_sim GTest::gtest_main
                                                      shroud_warnings)
  gtest_discover_tests(shroud_ao_frame_tests PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}" DISCOVERY_TIMEOUT 60)
  # Its own binary: the best-practices checks are chosen when the context is created.
  add_executable(shroud_best_practices_tests BestPracticesTest.cpp)
  target_link_libraries(shroud_best_practices_tests PRIVATE shroud_render shroud_game_passes shroud_sim
                                                            GTest::gtest_main shroud_warnings)
  gtest_discover_tests(shroud_best_practices_tests PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}" DISCOVERY_TIMEOUT 60)
endif()
