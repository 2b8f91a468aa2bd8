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
gtest_discover_tests(shroud_vk_tests TEST_PREFIX "vk." PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}")
