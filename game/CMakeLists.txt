# shroud-rts: the game. The simulation (game/sim, library shroud_sim) is built in when it is present;
# without it --scene rts falls back to the showcase scene.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
  set(SHROUD_HAVE_SIM 1)
else()
  set(SHROUD_HAVE_SIM 0)
endif()

# The game's own pass types (game/passes/GamePasses.h), a library so shroud-graph checks graphs with them.
add_library(shroud_game_passes STATIC passes/GamePasses.cpp passes/GradePass.cpp)
target_include_directories(shroud_game_passes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shroud_game_passes PUBLIC shroud_render PRIVATE shroud_warnings)

add_executable(shroud-rts main.cpp Options.cpp Game.cpp Input.cpp LiveGraph.cpp Headless.cpp Perf.cpp Soak.cpp Window.cpp OverlayPanel.cpp)
target_include_directories(shroud-rts PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(shroud-rts PRIVATE shroud_game_passes shroud_render shroud_ui shroud_warnings)
target_compile_definitions(shroud-rts PRIVATE SHROUD_HAVE_SIM=${SHROUD_HAVE_SIM})
add_dependencies(shroud-rts shroud-shaderc)
if(SHROUD_HAVE_SIM)
  target_link_libraries(shroud-rts PRIVATE shroud_sim)
endif()
