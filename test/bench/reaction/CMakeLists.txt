# reaction (issue 13 §10): worldmodel write ack -> listener -> pool, between processes.
find_package(cppzmq REQUIRED)
pkg_check_modules(PQXX REQUIRED IMPORTED_TARGET libpqxx)
actionpool_bench(bench_reaction SOURCES bench_reaction.cpp LIBS actionpool::runtime PkgConfig::PQXX)
target_include_directories(bench_reaction PRIVATE ${PROJECT_SOURCE_DIR}/test/support ${PROJECT_SOURCE_DIR}/test/support/runtime
                                                  ${PROJECT_SOURCE_DIR}/test/service/wm_listener)
target_compile_definitions(bench_reaction PRIVATE ACTIONPOOL_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(bench_reaction actionpool-worldmodel actionpool-listener)
