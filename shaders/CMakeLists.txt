# Compiles every shader with shroud-shaderc at build time, so a broken shader fails the build.
# The engine compiles shaders again at run time (with its SPIR-V cache, for hot reload); the .spv
# files here are the build-time check and a reference output.
file(GLOB_RECURSE SHROUD_SHADER_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.vert ${CMAKE_CURRENT_SOURCE_DIR}/*.frag ${CMAKE_CURRENT_SOURCE_DIR}/*.comp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.geom ${CMAKE_CURRENT_SOURCE_DIR}/*.tesc ${CMAKE_CURRENT_SOURCE_DIR}/*.tese)
# Headers (shaders/shared/*.h are shared with C++). Any edit reruns every shader: simple and safe.
file(GLOB_RECURSE SHROUD_SHADER_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h
     ${CMAKE_CURRENT_SOURCE_DIR}/*.glsl)

set(SHROUD_SPIRV_OUTPUTS)
foreach(shader IN LISTS SHROUD_SHADER_SOURCES)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${shader})
  set(spv ${CMAKE_CURRENT_BINARY_DIR}/spirv/${rel}.spv)
  get_filename_component(spv_dir ${spv} DIRECTORY)
  add_custom_command(
    OUTPUT ${spv}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${spv_dir}
    COMMAND $<TARGET_FILE:shroud-shaderc> -I ${CMAKE_CURRENT_SOURCE_DIR} -o ${spv} ${shader}
    DEPENDS ${shader} ${SHROUD_SHADER_HEADERS} shroud-shaderc
    COMMENT "Compiling shader ${rel}"
    VERBATIM)
  list(APPEND SHROUD_SPIRV_OUTPUTS ${spv})
endforeach()

add_custom_target(shaders ALL DEPENDS ${SHROUD_SPIRV_OUTPUTS} SOURCES ${SHROUD_SHADER_SOURCES} ${SHROUD_SHADER_HEADERS})
