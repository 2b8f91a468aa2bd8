add_executable(shroud-rts main.cpp Options.cpp)
target_include_directories(shroud-rts PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(shroud-rts PRIVATE shroud_render shroud_warnings)
