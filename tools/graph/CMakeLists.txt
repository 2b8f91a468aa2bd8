add_executable(shroud-graph main.cpp)
# shroud_render: the pass types shaders declare (glslang and reflection; no device is created).
target_link_libraries(shroud-graph PRIVATE shroud_graph shroud_render shroud_platform shroud_warnings)
