# The worldmodel, listener and perception services as real processes over ipc:// in a per-test
# directory, on the private PostgreSQL (test/support/pg_cluster.hpp).
find_package(cppzmq REQUIRED)
actionpool_test_folder(service PG LIBS actionpool::runtime actionpool::worldmodel cppzmq Eigen3::Eigen OUT _svc_tests)
foreach(_t ${_svc_tests})
  # synthetic_world.hpp: the perception tests' ray-cast laser scenes (walking humans)
  target_include_directories(${_t} PRIVATE ${PROJECT_SOURCE_DIR}/test/support/runtime ${CMAKE_CURRENT_SOURCE_DIR}
                                           ${PROJECT_SOURCE_DIR}/test/unit/perception)
  target_compile_definitions(${_t} PRIVATE ACTIONPOOL_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(${_t} actionpool-worldmodel actionpool-listener actionpool-perception)
  set_tests_properties(${_t} PROPERTIES TIMEOUT 120 LABELS service)
endforeach()
