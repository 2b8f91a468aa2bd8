# Shader compiler, SPIR-V cache, reflection and pipeline creation. The GPU tests run on a vk::Context
# (lavapipe in CI; VulkanDevice.h) and fail on any validation message when SHROUD_VALIDATION=1.
file(GLOB SHROUD_SHADER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(shroud_shader_tests ${SHROUD_SHADER_TEST_SOURCES})
target_link_libraries(shroud_shader_tests PRIVATE shroud_vk GTest::gtest_main shroud_warnings)
target_compile_definitions(shroud_shader_tests PRIVATE SHROUD_SHADER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                       SHROUD_SHADERS_DIR="${PROJECT_SOURCE_DIR}/shaders")
gtest_discover_tests(shroud_shader_tests PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}")

# The command-line compiler: a good shader passes, a broken one fails with a located message.
add_test(NAME shaderc.compiles COMMAND shroud-shaderc -I ${PROJECT_SOURCE_DIR}/shaders
                                       ${PROJECT_SOURCE_DIR}/shaders/fullscreen.vert)
add_test(NAME shaderc.fails_on_error COMMAND shroud-shaderc ${CMAKE_CURRENT_SOURCE_DIR}/data/error_in_include.frag)
set_tests_properties(shaderc.fails_on_error PROPERTIES WILL_FAIL TRUE)
add_test(NAME shaderc.reports_location COMMAND shroud-shaderc ${CMAKE_CURRENT_SOURCE_DIR}/data/error_in_include.frag)
set_tests_properties(shaderc.reports_location PROPERTIES PASS_REGULAR_EXPRESSION "lib/broken\\.h:4: error: ")
