# The launcher and the stack helper (test/support/service_stack.hpp) over real processes: the
# stand-in service (actionpool_standin, test/CMakeLists.txt) plays each service.
actionpool_test_folder(launcher LIBS actionpool::launcher actionpool::runtime OUT _launcher_tests)
foreach(_t ${_launcher_tests})
  target_include_directories(${_t} PRIVATE ${PROJECT_SOURCE_DIR}/test/support/runtime ${PROJECT_SOURCE_DIR}/test/support/launcher)
  target_compile_definitions(${_t} PRIVATE ACTIONPOOL_STANDIN="$<TARGET_FILE:actionpool_standin>")
  target_compile_definitions(${_t} PRIVATE ACTIONPOOL_CLI_BINARY="$<TARGET_FILE:actionpool>")
  add_dependencies(${_t} actionpool_standin actionpool)
  set_tests_properties(${_t} PROPERTIES TIMEOUT 300 LABELS service)
endforeach()
