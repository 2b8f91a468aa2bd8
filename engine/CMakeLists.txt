# Four layers, each a static library; see docs/ARCHITECTURE.md.
#   shroud_graph  - graph description, parser and compiler. Pure CPU: no Vulkan calls (uses Vulkan enums only).
#   shroud_vk     - Vulkan context, debug names, timestamps, images, shader compilation and reflection.
#   shroud_scene  - CPU scene (meshes, instances, camera), glTF loader, procedural test scenes. No Vulkan.
#   shroud_render - graph executor and the built-in pass types.

# shroud_platform - the operating system's services the engine and tools use: running a program with
# an argument vector (never a shell), writing a file atomically, the command line (CLI11). No Vulkan.
add_library(shroud_platform STATIC platform/Process.cpp platform/File.cpp platform/Signals.cpp
                                   platform/CommandLine.cpp)
target_include_directories(shroud_platform PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shroud_platform PUBLIC CLI11::CLI11 PRIVATE shroud_warnings)

file(GLOB SHROUD_GRAPH_SOURCES CONFIGURE_DEPENDS graph/*.cpp graph/compiler/*.cpp graph/parser/*.cpp)
add_library(shroud_graph STATIC ${SHROUD_GRAPH_SOURCES})
target_include_directories(shroud_graph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shroud_graph PUBLIC Vulkan::Headers PRIVATE PkgConfig::TOMLPP shroud_platform shroud_warnings)

file(GLOB SHROUD_VK_SOURCES CONFIGURE_DEPENDS vk/*.cpp shader/*.cpp)
add_library(shroud_vk STATIC ${SHROUD_VK_SOURCES})
target_include_directories(shroud_vk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# glslang is built without RTTI, so UBSan's vptr check cannot link against it (it needs the typeinfo of
# glslang's polymorphic classes). Exempt the one file that calls glslang.
if(SHROUD_SANITIZE)
  set_source_files_properties(shader/ShaderCompiler.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
# Where the compiler child is when it is not beside the running program (tests run from the build tree).
set_property(SOURCE shader/ShaderCompiler.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             SHROUD_SHADERC_BUILD_PATH="${CMAKE_BINARY_DIR}/tools/shaderc/shroud-shaderc")
target_link_libraries(shroud_vk PUBLIC Vulkan::Vulkan glfw
                      PRIVATE glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
                              shroud_platform shroud_warnings)

# glm is configured once for the whole engine: radians, Vulkan clip depth 0..1.
# tinygltf: Debian ships it compiled (libtinygltf.so, with its own JSON and stb_image); we link that and
# only install our own file-system and image callbacks (GltfFiles.cpp).
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(meshoptimizer REQUIRED) # levels of detail (scene/Lod.cpp)
file(GLOB SHROUD_SCENE_SOURCES CONFIGURE_DEPENDS scene/*.cpp)
add_library(shroud_scene STATIC ${SHROUD_SCENE_SOURCES})
target_include_directories(shroud_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shroud_scene PUBLIC glm::glm PRIVATE TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer shroud_platform shroud_warnings)
target_compile_definitions(shroud_scene PUBLIC GLM_FORCE_RADIANS GLM_FORCE_DEPTH_ZERO_TO_ONE)

file(GLOB SHROUD_RENDER_SOURCES CONFIGURE_DEPENDS render/*.cpp passes/*.cpp)
add_library(shroud_render STATIC ${SHROUD_RENDER_SOURCES})
target_include_directories(shroud_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(shroud_render PUBLIC shroud_graph shroud_vk shroud_scene shroud_platform PRIVATE shroud_warnings)
target_compile_definitions(shroud_render PUBLIC SHROUD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# shroud_ui - the Dear ImGui overlay (Debian libimgui-dev: a static library with the GLFW and Vulkan
# backends). The `imgui` pass itself (ui/ImGuiPass.cpp) is part of shroud_render and does not use
# ImGui: it draws through the OverlayHook that shroud_ui's Overlay installs.
target_sources(shroud_render PRIVATE ui/ImGuiPass.cpp)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
add_library(shroud_ui STATIC ui/Overlay.cpp)
target_include_directories(shroud_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shroud_ui PUBLIC shroud_render PkgConfig::IMGUI glfw PRIVATE shroud_warnings)

# shroud_reference - ray-traced reference AO (Embree 3, CPU) and the error metrics of the AO
# benchmark (docs/AOBENCH.md). No Vulkan.
find_package(embree 3 REQUIRED)
file(GLOB SHROUD_REFERENCE_SOURCES CONFIGURE_DEPENDS reference/*.cpp)
add_library(shroud_reference STATIC ${SHROUD_REFERENCE_SOURCES})
target_include_directories(shroud_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shroud_reference PUBLIC shroud_scene PRIVATE embree Threads::Threads shroud_platform shroud_warnings)
# The reference cache is keyed by what the tracer computes: the SHA-256 of its sources (the tracer,
# its header and the sampling it draws from, concatenated), taken at configure time (which an edit of
# any of them triggers again), so an edited tracer never reads images the old one traced.
set(SHROUD_TRACER_FILES reference/ReferenceAo.cpp reference/ReferenceAo.h scene/Random.h)
set(SHROUD_TRACER_TEXT "")
foreach(f ${SHROUD_TRACER_FILES})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${f} text)
  string(APPEND SHROUD_TRACER_TEXT "${text}")
endforeach()
string(SHA256 SHROUD_TRACER_SHA256 "${SHROUD_TRACER_TEXT}")
target_compile_definitions(shroud_reference PRIVATE SHROUD_TRACER_SHA256="${SHROUD_TRACER_SHA256}")
