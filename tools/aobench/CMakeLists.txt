# shroud-aobench: the AO speed-against-error benchmark (docs/AOBENCH.md). The harness and the sweep
# are a library so tests/aobench can drive the same code.
add_library(shroud_aobench STATIC AoHarness.cpp Path.cpp ScreenFloor.cpp Suite.cpp Sweep.cpp)
target_include_directories(shroud_aobench PUBLIC ${PROJECT_SOURCE_DIR})
# The suite builds the sample RTS scene (shroud_sim) and the unit cluster from the game's models.
target_link_libraries(shroud_aobench PUBLIC shroud_render shroud_reference PRIVATE shroud_sim shroud_warnings)

add_executable(shroud-aobench main.cpp)
target_link_libraries(shroud-aobench PRIVATE shroud_aobench shroud_warnings)
