# shroud-aobench: the AO speed-against-error benchmark (docs/AOBENCH.md). The harness and the sweep
# are a library so tests/aobench can drive the same code.
add_library(shroud_aobench STATIC AoHarness.cpp Sweep.cpp)
target_include_directories(shroud_aobench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shroud_aobench PUBLIC shroud_render shroud_reference PRIVATE shroud_warnings)

add_executable(shroud-aobench main.cpp)
target_link_libraries(shroud-aobench PRIVATE shroud_aobench shroud_warnings)
