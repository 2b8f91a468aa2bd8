# Fuzz targets (docs/FUZZING.md). With SHROUD_FUZZ (the `fuzz` preset: clang, libFuzzer, ASan and
# UBSan) each is a libFuzzer binary, shroud_fuzz_<name>, run by tools/fuzz.sh. In every other build
# each is a replay binary, shroud_fuzz_replay_<name>, and a test that runs it over the inputs the
# fuzzer started from (assets/, shaders/, tests/) and every crash it found (regressions/<name>/).
set(SHROUD_FUZZ_TARGETS graph gltf shader_include spirv_cache)
set(SHROUD_FUZZ_SOURCES_graph GraphFuzz.cpp)
set(SHROUD_FUZZ_LIBS_graph shroud_graph)
set(SHROUD_FUZZ_SOURCES_gltf GltfFuzz.cpp)
set(SHROUD_FUZZ_LIBS_gltf shroud_scene)
set(SHROUD_FUZZ_SOURCES_shader_include ShaderIncludeFuzz.cpp)
set(SHROUD_FUZZ_LIBS_shader_include shroud_vk)
set(SHROUD_FUZZ_SOURCES_spirv_cache SpirvCacheFuzz.cpp)
set(SHROUD_FUZZ_LIBS_spirv_cache shroud_vk)

# What each replay test runs over, besides regressions/<name>/.
set(SHROUD_FUZZ_REPLAY_graph ${PROJECT_SOURCE_DIR}/assets/graphs ${PROJECT_SOURCE_DIR}/tests/graph/data)
set(SHROUD_FUZZ_REPLAY_gltf ${PROJECT_SOURCE_DIR}/assets/models)
set(SHROUD_FUZZ_REPLAY_shader_include ${PROJECT_SOURCE_DIR}/shaders)
set(SHROUD_FUZZ_REPLAY_spirv_cache ${CMAKE_CURRENT_SOURCE_DIR}/regressions/spirv_cache)

foreach(name ${SHROUD_FUZZ_TARGETS})
  if(SHROUD_FUZZ)
    set(target shroud_fuzz_${name})
    add_executable(${target} ${SHROUD_FUZZ_SOURCES_${name}} FuzzFiles.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target shroud_fuzz_replay_${name})
    add_executable(${target} ${SHROUD_FUZZ_SOURCES_${name}} FuzzFiles.cpp FuzzReplay.cpp)
    set(inputs ${SHROUD_FUZZ_REPLAY_${name}})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    list(REMOVE_DUPLICATES inputs)
    add_test(NAME Fuzz.replay_${name} COMMAND ${target} ${inputs})
    set_tests_properties(Fuzz.replay_${name} PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}" TIMEOUT 600)
  endif()
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${SHROUD_FUZZ_LIBS_${name}} shroud_warnings)
endforeach()
