#pragma once
// The worldmodel / listener / perception services as real processes for tests: a robot config in
// a per-test temporary directory with ipc:// endpoints (no ports to race for), each service
// started with --robot and waited for until it prints `ready <node> <requests> <events>`
// (a service that does not is a std::runtime_error: a failed test, or a failed benchmark).
// (S3's test/support/service_stack.hpp takes this over once it lands.)
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include "actionpool/proto/wire/codec.hpp"
#include "child_process.hpp"

namespace actionpool::test {

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "ap-svc-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

struct Endpoints {
  std::string requests, events;
};

// The robot config of a test stack: pools base (alias PS) and ptu, and the services, all on
// ipc://<dir>/<node>.req|.pub; the shipped task library.
class TestRobot {
 public:
  TestRobot() {
    const std::string tasks = std::string(ACTIONPOOL_SOURCE_DIR) + "/tasks";
    std::ostringstream x;
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<Robot name=\"test\" time_scale=\"1.0\">\n"
      << "  <Library actions=\"" << tasks << "/actions\" els=\"" << tasks << "/els\" tasks=\"" << tasks
      << "/tasks\" worktasks=\"" << tasks << "/worktasks\"/>\n"
      << "  <Resource name=\"base\" aliases=\"PS\" endpoint=\"" << at("pool.base").requests << "\" events=\""
      << at("pool.base").events << "\"/>\n"
      << "  <Resource name=\"ptu\" parent=\"base\" endpoint=\"" << at("pool.ptu").requests << "\" events=\""
      << at("pool.ptu").events << "\"/>\n";
    for (const char* s : {"worldmodel", "listener", "perception", "hal"})
      x << "  <Service name=\"" << s << "\" endpoint=\"" << at(s).requests << "\" events=\"" << at(s).events << "\"/>\n";
    x << "  <Driver name=\"sim\"/>\n</Robot>\n";
    file_ = dir_.path() / "robot.xml";
    std::ofstream(file_) << x.str();
  }
  Endpoints at(const std::string& node) const {
    const std::string base = "ipc://" + (dir_.path() / node).string();
    return {base + ".req", base + ".pub"};
  }
  const std::filesystem::path& file() const { return file_; }
  const std::filesystem::path& dir() const { return dir_.path(); }

 private:
  TempDir dir_;
  std::filesystem::path file_;
};

// One service process of the stack, ready.
class Service {
 public:
  Service(const std::string& binary, const TestRobot& robot, std::vector<std::pair<std::string, std::string>> env = {},
          std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"--robot", robot.file().string()};
    args.insert(args.end(), extra.begin(), extra.end());
    env.emplace_back("ACTIONPOOL_LOG_LEVEL", "warn");
    process_ = std::make_unique<ChildProcess>(std::string(ACTIONPOOL_BIN_DIR) + "/" + binary, args, env);
    auto line = process_->read_line(30);
    if (!line) throw std::runtime_error(binary + " did not print its ready line within 30 s");
    std::istringstream in(*line);
    std::string word;
    in >> word >> node_ >> endpoints_.requests >> endpoints_.events;
    if (word != "ready") throw std::runtime_error(binary + " printed '" + *line + "' instead of its ready line");
  }
  const std::string& node() const { return node_; }
  const Endpoints& endpoints() const { return endpoints_; }
  ChildProcess& process() { return *process_; }

 private:
  std::unique_ptr<ChildProcess> process_;
  std::string node_;
  Endpoints endpoints_;
};

}  // namespace actionpool::test
