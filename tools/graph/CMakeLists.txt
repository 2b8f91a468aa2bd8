add_executable(shroud-graph main.cpp)
# shroud_render: the pass types shaders declare (glslang and reflection; no device is created).
# shroud_game_passes: the sample game's own pass types, so its graphs check too.
target_link_libraries(shroud-graph PRIVATE shroud_graph shroud_render shroud_game_passes shroud_platform shroud_warnings)
