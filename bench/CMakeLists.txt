# Benchmarks of the graph compiler on synthetic graphs (no GPU). Run:
#   shroud_graph_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)
add_executable(shroud_graph_bench GraphBench.cpp)
target_link_libraries(shroud_graph_bench PRIVATE benchmark::benchmark shroud_graph shroud_warnings)

# The CPU side of a frame of the sample scene (needs the simulation for the RTS world).
if(TARGET shroud_sim)
  add_executable(shroud_frame_bench FrameBench.cpp)
  target_include_directories(shroud_frame_bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(shroud_frame_bench PRIVATE benchmark::benchmark shroud_render shroud_sim shroud_warnings)
endif()
