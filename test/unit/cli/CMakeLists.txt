actionpool_test_folder(cli LIBS actionpool::cli OUT _cli_tests)
# Tests that run the real `actionpool` binary find it here (and build it first).
if(TARGET actionpool)
  foreach(_t ${_cli_tests})
    target_compile_definitions(${_t} PRIVATE ACTIONPOOL_CLI_BINARY="$<TARGET_FILE:actionpool>")
    add_dependencies(${_t} actionpool)
  endforeach()
endif()
