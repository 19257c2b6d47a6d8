# One doctest executable per test_*.cpp file in this folder (worldmodel_test_<topic>).
# The tests run against a real PostgreSQL: the private cluster of db/cluster.sh in the build tree,
# started by the fixture test below and stopped after the last test that needs it (ctest -j safe;
# each test makes its own database, see test/support/pg_cluster.hpp).
set(_pg_dir ${ACTIONPOOL_TEST_PG_DIR})
add_test(NAME worldmodel_pg_start COMMAND bash ${PROJECT_SOURCE_DIR}/db/cluster.sh start ${_pg_dir})
add_test(NAME worldmodel_pg_stop COMMAND bash ${PROJECT_SOURCE_DIR}/db/cluster.sh stop ${_pg_dir})
set_tests_properties(worldmodel_pg_start PROPERTIES FIXTURES_SETUP worldmodel_pg)
set_tests_properties(worldmodel_pg_stop PROPERTIES FIXTURES_CLEANUP worldmodel_pg)

actionpool_test_folder(worldmodel LIBS actionpool::worldmodel pugixml::pugixml Eigen3::Eigen PG)
