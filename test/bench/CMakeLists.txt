# Benchmarks print one line per figure as `<name> key=value ...` (SPEC §9); run them with
# `scripts/bench.sh`. They are not part of CTest.
foreach(area engine hal worldmodel perception runtime reaction services gateway)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
