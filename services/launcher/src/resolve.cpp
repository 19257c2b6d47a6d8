#include "actionpool/launcher/resolve.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <pugixml.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

namespace actionpool::launcher {

namespace fs = std::filesystem;
using proto::ErrorCode;
using proto::make_error;

std::string pool_node(std::string_view resource) { return "pool." + std::string(resource); }

bool is_placeholder(std::string_view ep) {
  const bool tcp = ep.starts_with("tcp://") || ep.starts_with("http://");
  return tcp && ep.ends_with(":0");
}

namespace {

// Ports the kernel hands out on 127.0.0.1, all held open until every one is chosen so that they
// are distinct (the race with another process between close and the service's bind is the
// reason ipc:// is the default).
class FreePorts {
 public:
  ~FreePorts() {
    for (int fd : fds_) ::close(fd);
  }
  proto::Result<int> next() {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return make_error(ErrorCode::Unavailable, "cannot open a socket to find a free port");
    fds_.push_back(fd);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = 0;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0)
      return make_error(ErrorCode::Unavailable, "cannot bind 127.0.0.1:0 to find a free port");
    return static_cast<int>(ntohs(a.sin_port));
  }

 private:
  std::vector<int> fds_;
};

std::string host_of(std::string_view ep) {  // "tcp://127.0.0.1:0" -> "127.0.0.1"
  const auto scheme = ep.find("://");
  const auto colon = ep.rfind(':');
  return std::string(ep.substr(scheme + 3, colon - scheme - 3));
}

}  // namespace

std::map<std::string, Endpoints> node_endpoints(const proto::RobotConfig& c) {
  std::map<std::string, Endpoints> out;
  for (const auto& r : c.resources) out[pool_node(r.name)] = {r.endpoint, r.events};
  for (const auto& [name, ep] : c.services) {
    auto ev = c.service_events.find(name);
    out[name] = {ep, ev == c.service_events.end() ? std::string() : ev->second};
  }
  return out;
}

proto::Result<ResolvedRobot> resolve_robot_config(const fs::path& robot_file, const fs::path& rundir,
                                                  Transport transport) {
  auto loaded = proto::load_robot_config(robot_file);
  if (!loaded) return make_error(ErrorCode::InvalidArgument, loaded.diagnostics.str(), robot_file.string());
  std::error_code ec;
  fs::create_directories(rundir, ec);
  if (ec) return make_error(ErrorCode::Unavailable, "cannot create the run directory " + rundir.string() + ": " + ec.message());
  const fs::path dir = fs::absolute(rundir).lexically_normal();

  pugi::xml_document doc;
  if (!doc.load_file(robot_file.c_str(), pugi::parse_default | pugi::parse_comments | pugi::parse_declaration))
    return make_error(ErrorCode::InvalidArgument, "cannot read " + robot_file.string());
  auto root = doc.document_element();
  // Relative paths in the copy mean what they meant in the original.
  const fs::path folder = loaded.value->folder.empty() ? fs::absolute(robot_file).parent_path()
                                                       : fs::absolute(loaded.value->folder);
  if (root.attribute("folder")) root.attribute("folder").set_value(folder.lexically_normal().c_str());
  else root.append_attribute("folder").set_value(folder.lexically_normal().c_str());

  FreePorts ports;
  for (auto n : root.children()) {
    const std::string_view tag = n.name();
    if (tag != "Resource" && tag != "Service") continue;
    const std::string name = n.attribute("name").value();
    const std::string node = tag == "Resource" ? pool_node(name) : name;
    for (const char* attr : {"endpoint", "events"}) {
      auto a = n.attribute(attr);
      if (!a || !is_placeholder(a.value())) continue;
      const std::string ep = a.value();
      std::string resolved;
      if (transport == Transport::ipc && ep.starts_with("tcp://")) {
        const fs::path sock = dir / (node + (std::string_view(attr) == "endpoint" ? ".req" : ".pub"));
        if (sock.string().size() >= sizeof(sockaddr_un::sun_path))
          return make_error(ErrorCode::InvalidArgument,
                            "the ipc socket path " + sock.string() + " is longer than " +
                                std::to_string(sizeof(sockaddr_un::sun_path) - 1) +
                                " characters: use a shorter run directory or tcp (actionpool up --tcp)");
        resolved = "ipc://" + sock.string();
      } else {
        auto port = ports.next();
        if (!port.ok()) return port.error();
        resolved = ep.substr(0, ep.find("://") + 3) + host_of(ep) + ":" + std::to_string(port.value());
      }
      a.set_value(resolved.c_str());
    }
  }

  const fs::path file = dir / "robot.xml";
  const fs::path tmp = dir / "robot.xml.tmp";
  if (!doc.save_file(tmp.c_str(), "  ")) return make_error(ErrorCode::Unavailable, "cannot write " + tmp.string());
  fs::rename(tmp, file, ec);
  if (ec) return make_error(ErrorCode::Unavailable, "cannot write " + file.string() + ": " + ec.message());

  auto resolved = proto::load_robot_config(file);
  if (!resolved)
    return make_error(ErrorCode::Internal, "the resolved copy does not load: " + resolved.diagnostics.str(), file.string());
  ResolvedRobot out;
  out.original = fs::absolute(robot_file).lexically_normal();
  out.file = file;
  out.config = std::move(*resolved.value);
  out.nodes = node_endpoints(out.config);
  return out;
}

}  // namespace actionpool::launcher
