# World-model benchmarks (SPEC §9): batched observation writes per second, near-point query
# latency at 10,000 objects. Each starts its own private PostgreSQL (db/cluster.sh, temp dir).
if(TARGET actionpool::worldmodel)
  if(NOT TARGET PkgConfig::PQXX)
    pkg_check_modules(PQXX REQUIRED IMPORTED_TARGET libpqxx)
  endif()
  actionpool_bench(worldmodel_bench SOURCES bench_worldmodel.cpp LIBS actionpool::worldmodel PkgConfig::PQXX)
  target_include_directories(worldmodel_bench PRIVATE ${PROJECT_SOURCE_DIR}/test/support)
endif()
