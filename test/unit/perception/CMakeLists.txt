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
  if(_name STREQUAL "test_worldmodel_sink")
    continue()
  endif()
  actionpool_test(perception_${_name} SOURCES ${_src} LIBS ${_libs} ${OpenCV_LIBS})
  target_include_directories(perception_${_name} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endforeach()

# The world-model adapter against a real PostgreSQL: the world-model tests' private cluster
# (their worldmodel_pg fixture starts and stops it; each test makes its own database).
if(TARGET actionpool::perception_worldmodel AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_worldmodel_sink.cpp)
  find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs)
  if(NOT TARGET PkgConfig::PQXX)
    pkg_check_modules(PQXX REQUIRED IMPORTED_TARGET libpqxx)
  endif()
  actionpool_test(perception_test_worldmodel_sink SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_worldmodel_sink.cpp
    LIBS actionpool::perception_worldmodel PkgConfig::PQXX ${OpenCV_LIBS})
  target_include_directories(perception_test_worldmodel_sink SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_include_directories(perception_test_worldmodel_sink PRIVATE ${PROJECT_SOURCE_DIR}/test/support)
  target_compile_definitions(perception_test_worldmodel_sink PRIVATE ACTIONPOOL_TEST_PG_DIR="${PROJECT_BINARY_DIR}/var/pg-test")
  set_tests_properties(perception_test_worldmodel_sink PROPERTIES FIXTURES_REQUIRED worldmodel_pg)
endif()
