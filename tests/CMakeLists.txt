find_package(GTest REQUIRED)
include(GoogleTest)

# Shared by every test binary: the validation switch. One variable only: gtest_discover_tests
# splits a list here into separate properties, so a second entry never reached the tests (paths to
# the source tree are compile definitions instead).
set(SHROUD_TEST_ENV "SHROUD_VALIDATION=1")

add_subdirectory(graph)
add_subdirectory(vk)
add_subdirectory(shader)
add_subdirectory(gpu)
add_subdirectory(scene)
add_subdirectory(aobench)
add_subdirectory(sim)
add_subdirectory(app)
add_subdirectory(platform)
add_subdirectory(fuzz)
