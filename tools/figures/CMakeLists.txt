add_executable(shroud-figures main.cpp)
target_link_libraries(shroud-figures PRIVATE shroud_render shroud_warnings)
