add_executable(shroud-graph main.cpp)
target_link_libraries(shroud-graph PRIVATE shroud_graph shroud_platform shroud_warnings)
