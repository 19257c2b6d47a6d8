# Perception benchmarks (SPEC §9): `<name> key=value` lines, run by scripts/bench.sh.
find_package(OpenCV 4 QUIET COMPONENTS core imgproc)
if(TARGET actionpool::perception)
  actionpool_bench(bench_perception SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_perception.cpp
    LIBS actionpool::perception ${OpenCV_LIBS})
  target_include_directories(bench_perception PRIVATE ${PROJECT_SOURCE_DIR}/test/unit/perception)
  target_include_directories(bench_perception SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  # The tracker in a furnished room while the robot drives (issue 14): `tracker scenario=...` lines.
  actionpool_bench(bench_tracker SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_tracker.cpp LIBS actionpool::perception)
  target_include_directories(bench_tracker PRIVATE ${PROJECT_SOURCE_DIR}/test/unit/perception)
endif()
