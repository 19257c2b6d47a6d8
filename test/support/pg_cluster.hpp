#pragma once
// A real PostgreSQL for tests: the private cluster of db/cluster.sh in a directory of the build
// tree (ACTIONPOOL_TEST_PG_DIR), started once (CTest fixture, or the first test that needs it:
// cluster.sh serialises concurrent starts), and one fresh database per test, dropped afterwards,
// so tests are independent and may run in parallel (ctest -j).
#include <pqxx/pqxx>

#include <atomic>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace actionpool::test {

#ifndef ACTIONPOOL_SOURCE_DIR
#error "define ACTIONPOOL_SOURCE_DIR (the checkout, for db/cluster.sh)"
#endif

// Runs a shell command; its stdout, or throws with its output when it fails.
inline std::string run_command(const std::string& cmd) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(::popen((cmd + " 2>&1").c_str(), "r"), ::pclose);
  if (!p) throw std::runtime_error("cannot run: " + cmd);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p.get())) out += buf;
  int rc = ::pclose(p.release());
  if (rc != 0) throw std::runtime_error(cmd + " failed (" + std::to_string(rc) + "): " + out);
  return out;
}

// Starts (or finds running) the cluster in dir; its URL without a database name, e.g.
// postgresql://postgres@127.0.0.1:5432/
inline std::string start_cluster(const std::string& dir) {
  std::string out = run_command("bash '" ACTIONPOOL_SOURCE_DIR "/db/cluster.sh' start '" + dir + "'");
  auto start = out.rfind("postgresql://");
  if (start == std::string::npos) throw std::runtime_error("db/cluster.sh printed no URL: " + out);
  std::string url = out.substr(start);
  while (!url.empty() && (url.back() == '\n' || url.back() == '\r')) url.pop_back();
  return url.substr(0, url.rfind('/') + 1);
}

inline void stop_cluster(const std::string& dir) {
  run_command("bash '" ACTIONPOOL_SOURCE_DIR "/db/cluster.sh' stop '" + dir + "'");
}

// A cluster of its own in a fresh temporary directory, stopped and removed at the end (benchmarks).
class PrivateCluster {
 public:
  PrivateCluster() {
    char tmpl[] = "/tmp/actionpool-pg-XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("mkdtemp failed");
    dir_ = tmpl;
    base_ = start_cluster(dir_);
  }
  ~PrivateCluster() {
    try {
      stop_cluster(dir_);
      run_command("rm -rf '" + dir_ + "'");
    } catch (...) {
    }
  }
  PrivateCluster(const PrivateCluster&) = delete;
  PrivateCluster& operator=(const PrivateCluster&) = delete;
  std::string url(const std::string& database = "actionpool") const { return base_ + database; }

 private:
  std::string dir_, base_;
};

#ifdef ACTIONPOOL_TEST_PG_DIR
// The shared test cluster (CTest fixture worldmodel_pg, or started by the first test).
inline std::string cluster_base_url() {
  static const std::string base = start_cluster(ACTIONPOOL_TEST_PG_DIR);
  return base;
}

// A database of its own for one test; dropped (with its connections) when it goes.
class PgTestDatabase {
 public:
  explicit PgTestDatabase(const std::string& tag = "t") {
    static std::atomic<int> counter{0};
    name_ = "test_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
    admin("DROP DATABASE IF EXISTS " + name_ + " WITH (FORCE)");
    admin("CREATE DATABASE " + name_);
    url_ = cluster_base_url() + name_;
  }
  ~PgTestDatabase() {
    try {
      admin("DROP DATABASE IF EXISTS " + name_ + " WITH (FORCE)");
    } catch (...) {  // a leftover database in a test cluster harms nobody
    }
  }
  PgTestDatabase(const PgTestDatabase&) = delete;
  PgTestDatabase& operator=(const PgTestDatabase&) = delete;

  const std::string& url() const { return url_; }
  const std::string& name() const { return name_; }

  // One SQL value (first column of the first row) as text, for checks beside the library.
  std::string scalar(const std::string& sql) const {
    pqxx::connection c(url_);
    pqxx::nontransaction n(c);
    auto r = n.exec(sql);
    if (r.empty() || r[0][0].is_null()) return "";
    return r[0][0].c_str();
  }
  // The first column of every row, one per line (e.g. an EXPLAIN).
  std::string lines(const std::string& sql) const {
    pqxx::connection c(url_);
    pqxx::nontransaction n(c);
    std::string out;
    for (const auto& row : n.exec(sql)) out += std::string(row[0].c_str()) + "\n";
    return out;
  }
  void exec(const std::string& sql) const {
    pqxx::connection c(url_);
    pqxx::nontransaction n(c);
    n.exec(sql);
  }

 private:
  static void admin(const std::string& sql) {
    pqxx::connection c(cluster_base_url() + "postgres");
    pqxx::nontransaction n(c);
    n.exec(sql);
  }
  std::string name_, url_;
};
#endif  // ACTIONPOOL_TEST_PG_DIR

}  // namespace actionpool::test
