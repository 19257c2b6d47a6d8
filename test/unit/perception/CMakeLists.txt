# One doctest executable per test_*.cpp file in this folder (perception_test_<topic>).
# The tests draw their own synthetic images (OpenCV) and, where the simulator is built, drive the
# agents from its sensors (test_sim_*.cpp need actionpool::sim and are skipped without it).
find_package(OpenCV 4 QUIET COMPONENTS core imgproc)
set(_libs)
foreach(_lib actionpool::perception actionpool::sim)
  if(TARGET ${_lib})
    list(APPEND _libs ${_lib})
  endif()
endforeach()
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(_src ${_tests})
  get_filename_component(_name ${_src} NAME_WE)
  if(_name MATCHES "^test_sim_" AND NOT TARGET actionpool::sim)
    continue()
  endif()
  actionpool_test(perception_${_name} SOURCES ${_src} LIBS ${_libs} ${OpenCV_LIBS})
  target_include_directories(perception_${_name} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endforeach()
