# Runtime benchmarks (SPEC §9, issue 13 §10): the event bus and the request round trip, each to a
# node in another process (runtime_test_peer) over loopback TCP.
actionpool_bench(bench_runtime SOURCES bench_runtime.cpp LIBS actionpool::runtime)
target_include_directories(bench_runtime PRIVATE ${PROJECT_SOURCE_DIR}/test/support ${PROJECT_SOURCE_DIR}/test/support/runtime)
target_compile_definitions(bench_runtime PRIVATE RUNTIME_TEST_PEER="$<TARGET_FILE:runtime_test_peer>")
add_dependencies(bench_runtime runtime_test_peer)
