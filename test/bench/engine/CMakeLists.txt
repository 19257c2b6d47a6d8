# Engine benchmarks (SPEC §9): run with scripts/bench.sh or build/bench/bench_engine_selection.
actionpool_bench(bench_engine_selection SOURCES bench_selection.cpp LIBS actionpool::engine actionpool::demo)
actionpool_bench(bench_engine_interpreter SOURCES bench_interpreter.cpp LIBS actionpool::engine actionpool::utasks)
target_include_directories(bench_engine_interpreter PRIVATE ${PROJECT_SOURCE_DIR}/test/support)
