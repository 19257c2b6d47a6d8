# The REST gateway over real HTTP (ephemeral port) and real ZeroMQ nodes; test_gateway_stack runs
# it in front of the real hal and pool services (test/support/service_stack.hpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
actionpool_test_folder(gateway LIBS actionpool::gateway actionpool::runtime actionpool::launcher PkgConfig::HTTPLIB
                       OUT _gateway_tests)
foreach(_t ${_gateway_tests})
  target_include_directories(${_t} PRIVATE ${PROJECT_SOURCE_DIR}/test/support)
  target_compile_definitions(${_t} PRIVATE ACTIONPOOL_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(${_t} actionpool-gateway actionpool-hal actionpool-pool)
  set_tests_properties(${_t} PROPERTIES TIMEOUT 180 LABELS service)
endforeach()
