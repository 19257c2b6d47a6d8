# Engine benchmarks (SPEC §9): run with scripts/bench.sh or build/bench/bench_engine_selection.
actionpool_bench(bench_engine_selection SOURCES bench_selection.cpp LIBS actionpool::engine)
