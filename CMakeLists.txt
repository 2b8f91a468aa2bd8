cmake_minimum_required(VERSION 3.25)
project(Shroud VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SHROUD_WERROR "Treat warnings as errors" ON)
option(SHROUD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SHROUD_BUILD_TESTS "Build the tests" ON)
option(SHROUD_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(SHROUD_FUZZ "Build the libFuzzer targets (clang; see docs/FUZZING.md)" OFF)

# Every dependency is a Debian 12 package, found with find_package or pkg-config.
find_package(Threads REQUIRED) # glslang's CMake package needs Threads first
find_package(Vulkan REQUIRED)
find_package(glslang REQUIRED)
find_package(glfw3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED) # every program's command line (engine/platform/CommandLine.h)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

add_library(shroud_warnings INTERFACE)
target_compile_options(shroud_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                                 -Wno-missing-field-initializers)
if(SHROUD_WERROR)
  target_compile_options(shroud_warnings INTERFACE -Werror)
endif()
if(SHROUD_SANITIZE)
  # GCC's -Wmaybe-uninitialized misfires on sanitizer-instrumented code (seen in libstdc++'s std::regex
  # and std::function); the release build keeps the warning as an error.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(shroud_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SHROUD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SHROUD_FUZZ needs clang (libFuzzer): configure with the `fuzz` preset")
  endif()
  if(NOT SHROUD_BUILD_TESTS)
    message(FATAL_ERROR "SHROUD_FUZZ builds the targets in tests/fuzz: it needs SHROUD_BUILD_TESTS=ON")
  endif()
  # Coverage for libFuzzer in every library; the fuzz targets link the fuzzer's main (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_subdirectory(engine)
add_subdirectory(shaders)
add_subdirectory(tools)
add_subdirectory(game)

if(SHROUD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SHROUD_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Every program compiles shaders in a shroud-shaderc child (engine/shader/ShaderCompiler.h), so each
# executable is built after it.
function(shroud_depend_on_shaderc dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE" AND NOT t STREQUAL "shroud-shaderc")
      add_dependencies(${t} shroud-shaderc)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d IN LISTS subdirs)
    shroud_depend_on_shaderc(${d})
  endforeach()
endfunction()
shroud_depend_on_shaderc(${CMAKE_CURRENT_SOURCE_DIR})
