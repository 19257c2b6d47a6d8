# One folder per area; each registers its own doctest executables with actionpool_test().
foreach(area proto hal engine sim rtl utasks worldmodel perception pool listener cli diagram)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
