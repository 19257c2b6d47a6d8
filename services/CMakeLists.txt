# services/: one folder per service (a library plus a thin main) and the shared runtime.
foreach(svc runtime engine worldmodel perception pool listener cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${svc}/CMakeLists.txt)
    add_subdirectory(${svc})
  endif()
endforeach()
