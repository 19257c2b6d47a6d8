# The hal and pool services as real processes over ipc:// in a per-test directory (issue 13 §9).
find_package(cppzmq REQUIRED)
actionpool_test_folder(hal_pool LIBS actionpool::runtime cppzmq OUT _hal_pool_tests)
foreach(_t ${_hal_pool_tests})
  target_include_directories(${_t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${_t} PRIVATE ACTIONPOOL_HAL_EXE="$<TARGET_FILE:actionpool-hal>"
                                           ACTIONPOOL_POOL_EXE="$<TARGET_FILE:actionpool-pool>")
  add_dependencies(${_t} actionpool-hal actionpool-pool)
  set_tests_properties(${_t} PROPERTIES TIMEOUT 180 LABELS service)
endforeach()
