# Three layers, each a static library; see docs/ARCHITECTURE.md.
#   shroud_graph  - graph description, parser and compiler. Pure CPU: no Vulkan calls (uses Vulkan enums only).
#   shroud_vk     - Vulkan context, debug names, timestamps, images, shader compilation and reflection.
#   shroud_render - graph executor and the built-in pass types.

file(GLOB SHROUD_GRAPH_SOURCES CONFIGURE_DEPENDS graph/*.cpp)
add_library(shroud_graph STATIC ${SHROUD_GRAPH_SOURCES})
target_include_directories(shroud_graph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shroud_graph PUBLIC Vulkan::Headers PRIVATE PkgConfig::TOMLPP shroud_warnings)

file(GLOB SHROUD_VK_SOURCES CONFIGURE_DEPENDS vk/*.cpp shader/*.cpp)
add_library(shroud_vk STATIC ${SHROUD_VK_SOURCES})
target_include_directories(shroud_vk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shroud_vk PUBLIC Vulkan::Vulkan glfw
                      PRIVATE glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
                              shroud_warnings)

file(GLOB SHROUD_RENDER_SOURCES CONFIGURE_DEPENDS render/*.cpp passes/*.cpp)
add_library(shroud_render STATIC ${SHROUD_RENDER_SOURCES})
target_include_directories(shroud_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shroud_render PUBLIC shroud_graph shroud_vk PRIVATE shroud_warnings)
target_compile_definitions(shroud_render PUBLIC SHROUD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
