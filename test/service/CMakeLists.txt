# Service tests: real processes and real sockets over loopback on ephemeral ports (issue 13 §9).
foreach(area runtime hal_pool)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
