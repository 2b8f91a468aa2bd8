# shroud-shaderc: compiles GLSL with the engine's compiler; the `shaders` target runs it on every shader.
add_executable(shroud-shaderc main.cpp)
target_link_libraries(shroud-shaderc PRIVATE shroud_vk shroud_platform shroud_warnings)
