add_subdirectory(shaderc)
add_subdirectory(graph)
add_subdirectory(figures)
