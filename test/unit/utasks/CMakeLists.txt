# One doctest executable per test_*.cpp file in this folder (utasks_test_<topic>).
# actionpool::sim: the HAL uTask tests render with the simulated camera and run on SimRobot.
set(_libs)
foreach(_lib actionpool::utasks actionpool::sim)
  if(TARGET ${_lib})
    list(APPEND _libs ${_lib})
  endif()
endforeach()
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(_src ${_tests})
  get_filename_component(_name ${_src} NAME_WE)
  actionpool_test(utasks_${_name} SOURCES ${_src} LIBS ${_libs})
endforeach()
