// db/cluster.sh: a stopped cluster started again keeps its port, so clients that were connected
// can reconnect to the same URL (issue 7.8).
#include <doctest/doctest.h>

#include "pg_cluster.hpp"
#include "temp_dir.hpp"

TEST_CASE("db/cluster.sh stop then start keeps the port of an existing data directory") {
  const actionpool::test::TempDir dir("cluster");
  const std::string first = actionpool::test::start_cluster(dir.path().string());
  actionpool::test::stop_cluster(dir.path().string());
  const std::string again = actionpool::test::start_cluster(dir.path().string());
  actionpool::test::stop_cluster(dir.path().string());
  CHECK(first.rfind("postgresql://postgres@127.0.0.1:", 0) == 0);
  CHECK(again == first);
}
