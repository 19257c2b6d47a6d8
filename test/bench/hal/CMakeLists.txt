# HAL benchmarks (SPEC §9): base Resource estimate_batch over the office, simulator real-time factor.
if(TARGET actionpool::sim)
  actionpool_bench(bench_hal_estimate SOURCES bench_estimate.cpp LIBS actionpool::sim)
  actionpool_bench(bench_hal_sim SOURCES bench_sim.cpp LIBS actionpool::sim)
endif()
