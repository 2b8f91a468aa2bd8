# GPU tests of engine/vk: run on lavapipe with the Khronos validation layer (SHROUD_VALIDATION=1 from
# SHROUD_TEST_ENV) and fail on any validation message.
add_executable(shroud_vk_tests
  VkTestCommon.cpp
  ContextTest.cpp
  ResourcesTest.cpp
  GpuTimerTest.cpp
  PngTest.cpp
  WindowTest.cpp)
target_link_libraries(shroud_vk_tests PRIVATE shroud_vk shroud_warnings GTest::gtest_main)
gtest_discover_tests(shroud_vk_tests TEST_PREFIX "vk." TEST_FILTER "-Window.*"
                     PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}")
# The window tests, each where it means something, so that neither is ever skipped: one with a
# display (the caller's, or Xvfb's through with-display.sh), one with none.
add_test(NAME vk.Window.SwapchainPresentsClearedFrames
         COMMAND sh ${PROJECT_SOURCE_DIR}/tests/support/with-display.sh $<TARGET_FILE:shroud_vk_tests>
                 --gtest_filter=Window.SwapchainPresentsClearedFrames)
add_test(NAME vk.Window.FailsCleanlyWithoutDisplay
         COMMAND env -u DISPLAY -u WAYLAND_DISPLAY $<TARGET_FILE:shroud_vk_tests>
                 --gtest_filter=Window.FailsCleanlyWithoutDisplay)
set_tests_properties(vk.Window.SwapchainPresentsClearedFrames vk.Window.FailsCleanlyWithoutDisplay
                     PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
