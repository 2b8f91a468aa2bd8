# The AO benchmark's tests: reference and metrics on the CPU (no GPU), and the hard cases on lavapipe
# with validation on (zero messages asserted). References are cached in the build folder.
add_executable(shroud_aobench_tests ReferenceTest.cpp HardCasesTest.cpp SweepTest.cpp ShippedGraphsTest.cpp)
target_link_libraries(shroud_aobench_tests PRIVATE shroud_aobench shroud_reference GTest::gtest_main shroud_warnings)
target_compile_definitions(shroud_aobench_tests PRIVATE SHROUD_AOBENCH_CACHE="${CMAKE_CURRENT_BINARY_DIR}/reference-cache")
gtest_discover_tests(shroud_aobench_tests PROPERTIES ENVIRONMENT "${SHROUD_TEST_ENV}" DISCOVERY_TIMEOUT 60)
