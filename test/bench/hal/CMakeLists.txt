# HAL benchmarks (SPEC §9): base Resource estimate_batch over the office, simulator real-time factor,
# the driving audit of issue 11 (contacts, timeouts, estimate calibration, path optimality).
if(TARGET actionpool::sim)
  actionpool_bench(bench_hal_estimate SOURCES bench_estimate.cpp LIBS actionpool::sim)
  actionpool_bench(bench_hal_sim SOURCES bench_sim.cpp LIBS actionpool::sim)
  actionpool_bench(bench_hal_drive SOURCES bench_hal_drive.cpp LIBS actionpool::sim)
  target_include_directories(bench_hal_drive PRIVATE ${PROJECT_SOURCE_DIR}/test/support)
endif()
