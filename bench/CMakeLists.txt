# Benchmarks of the graph compiler on synthetic graphs (no GPU). Run:
#   shroud_graph_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)
add_executable(shroud_graph_bench GraphBench.cpp)
target_link_libraries(shroud_graph_bench PRIVATE benchmark::benchmark shroud_graph shroud_warnings)
