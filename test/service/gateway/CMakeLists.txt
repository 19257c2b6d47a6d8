# The REST gateway over real HTTP (ephemeral port) and real ZeroMQ nodes.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
actionpool_test_folder(gateway LIBS actionpool::gateway actionpool::runtime PkgConfig::HTTPLIB OUT _gateway_tests)
foreach(_t ${_gateway_tests})
  set_tests_properties(${_t} PROPERTIES TIMEOUT 180 LABELS service)
endforeach()
