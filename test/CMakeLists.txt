find_package(doctest REQUIRED)

# One doctest main shared by every test executable.
add_library(actionpool_doctest_main STATIC support/doctest_main.cpp)
target_link_libraries(actionpool_doctest_main PUBLIC doctest::doctest)
target_include_directories(actionpool_doctest_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

# actionpool_test(NAME SOURCES ... LIBS ... [LABELS ...])
# A doctest executable registered with CTest. Tests run with the checkout as working directory
# so they can find tasks/ and db/; ACTIONPOOL_SOURCE_DIR is also defined for them.
function(actionpool_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE actionpool_doctest_main actionpool::warnings ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE ACTIONPOOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

# actionpool_bench(NAME SOURCES ... LIBS ...): a benchmark executable, not run by CTest.
function(actionpool_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE actionpool::warnings ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE ACTIONPOOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()

if(ACTIONPOOL_BUILD_TESTS)
  add_subdirectory(unit)
endif()
if(ACTIONPOOL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ACTIONPOOL_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
