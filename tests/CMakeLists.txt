find_package(GTest REQUIRED)
include(GoogleTest)

# Shared by every test binary: the validation switch and paths to the source tree.
set(SHROUD_TEST_ENV "SHROUD_VALIDATION=1" "SHROUD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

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
