# Benchmarks of the services over real sockets (issue 13 §10).
actionpool_bench(bench_selection_service SOURCES bench_selection_service.cpp LIBS actionpool::pool_service)
target_include_directories(bench_selection_service PRIVATE ${PROJECT_SOURCE_DIR}/test/support)
target_compile_definitions(bench_selection_service PRIVATE ACTIONPOOL_HAL_EXE="$<TARGET_FILE:actionpool-hal>")
add_dependencies(bench_selection_service actionpool-hal)
