# The service runtime over real ZeroMQ sockets, with the peer in another process where it matters.
find_package(cppzmq REQUIRED)
add_executable(runtime_test_peer runtime_test_peer.cpp)
target_link_libraries(runtime_test_peer PRIVATE actionpool::runtime actionpool::warnings)
target_include_directories(runtime_test_peer PRIVATE ${PROJECT_SOURCE_DIR}/test/support/runtime)

actionpool_test_folder(runtime LIBS actionpool::runtime cppzmq OUT _runtime_tests)
foreach(_t ${_runtime_tests})
  target_include_directories(${_t} PRIVATE ${PROJECT_SOURCE_DIR}/test/support/runtime)
  target_compile_definitions(${_t} PRIVATE RUNTIME_TEST_PEER="$<TARGET_FILE:runtime_test_peer>")
  add_dependencies(${_t} runtime_test_peer)
  set_tests_properties(${_t} PROPERTIES TIMEOUT 120 LABELS service)
endforeach()
