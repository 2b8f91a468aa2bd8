add_subdirectory(shaderc)
add_subdirectory(graph)
