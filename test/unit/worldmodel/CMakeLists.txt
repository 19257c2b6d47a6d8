# One doctest executable per test_*.cpp file in this folder (worldmodel_test_<topic>).
# The tests run against a real PostgreSQL: the private cluster of db/cluster.sh in the build tree,
# started by the fixture test below and stopped after the last test that needs it (ctest -j safe;
# each test makes its own database, see test/support/pg_cluster.hpp).
set(_libs)
foreach(_lib actionpool::worldmodel)
  if(TARGET ${_lib})
    list(APPEND _libs ${_lib})
  endif()
endforeach()
if(NOT TARGET PkgConfig::PQXX)
  pkg_check_modules(PQXX REQUIRED IMPORTED_TARGET libpqxx)
endif()
set(_pg_dir ${PROJECT_BINARY_DIR}/var/pg-test)

add_test(NAME worldmodel_pg_start COMMAND bash ${PROJECT_SOURCE_DIR}/db/cluster.sh start ${_pg_dir})
add_test(NAME worldmodel_pg_stop COMMAND bash ${PROJECT_SOURCE_DIR}/db/cluster.sh stop ${_pg_dir})
set_tests_properties(worldmodel_pg_start PROPERTIES FIXTURES_SETUP worldmodel_pg)
set_tests_properties(worldmodel_pg_stop PROPERTIES FIXTURES_CLEANUP worldmodel_pg)

file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(_src ${_tests})
  get_filename_component(_name ${_src} NAME_WE)
  actionpool_test(worldmodel_${_name} SOURCES ${_src} LIBS ${_libs} PkgConfig::PQXX pugixml::pugixml Eigen3::Eigen)
  target_compile_definitions(worldmodel_${_name} PRIVATE ACTIONPOOL_TEST_PG_DIR="${_pg_dir}")
  set_tests_properties(worldmodel_${_name} PROPERTIES FIXTURES_REQUIRED worldmodel_pg)
endforeach()
