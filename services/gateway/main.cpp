// actionpool-gateway --robot FILE [--listen HOST:PORT] [--token-file FILE] [--web DIR]
//                    [--cors ORIGIN] [--max-body BYTES] [--rate N]
// The REST gateway of one robot (SPEC §5). Where it listens: --listen, else the robot config's
// <Service name="gateway" endpoint="http://HOST:PORT"/>, else 127.0.0.1:8080 (port 0 there is a
// placeholder: 8080). With --token-file, every mutation needs that bearer token; a missing file
// is created with a fresh token (mode 0600).
#include <sys/stat.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>

#include "actionpool/gateway/gateway.hpp"

using namespace actionpool;

namespace {
int usage(const std::string& why) {
  std::cerr << "actionpool-gateway: " << why
            << "\nusage: actionpool-gateway --robot FILE [--listen HOST:PORT] [--token-file FILE] [--web DIR] "
               "[--cors ORIGIN] [--max-body BYTES] [--rate N]\n";
  return 2;
}

bool split_host_port(std::string text, std::string& host, int& port) {
  if (text.rfind("http://", 0) == 0) text = text.substr(7);
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) return false;
  host = text.substr(0, colon);
  try {
    std::size_t used = 0;
    port = std::stoi(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1 || port < 0 || port > 65535) return false;
  } catch (...) {
    return false;
  }
  return !host.empty();
}

sigset_t block_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // every thread started after this inherits it
  return set;
}
}  // namespace

int main(int argc, char** argv) {
  const sigset_t signals = block_signals();
  std::string robot_file, listen, token_file, web, cors;
  gateway::GatewayOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    std::string v;
    if (a == "--robot" && next(robot_file)) continue;
    if (a == "--listen" && next(listen)) continue;
    if (a == "--token-file" && next(token_file)) continue;
    if (a == "--web" && next(web)) continue;
    if (a == "--cors" && next(cors)) continue;
    if (a == "--max-body" && next(v)) {
      try { options.max_body_bytes = std::stoul(v); } catch (...) { return usage("--max-body needs a byte count"); }
      continue;
    }
    if (a == "--rate" && next(v)) {
      try { options.rate_per_s = std::stod(v); options.rate_burst = 2 * options.rate_per_s; } catch (...) { return usage("--rate needs a number"); }
      if (!(options.rate_per_s > 0)) return usage("--rate must be positive");
      continue;
    }
    return usage("unknown or incomplete argument '" + a + "'");
  }
  if (robot_file.empty()) return usage("--robot FILE is required");
  auto robot = proto::load_robot_config(robot_file);
  if (!robot) {
    std::cerr << robot.diagnostics.str();
    return 2;
  }
  options.robot = *robot.value;
  options.cors_origin = cors;
  if (!web.empty()) options.web_dir = web;
  std::string host = "127.0.0.1";
  int port = 8080;
  if (!listen.empty()) {
    if (!split_host_port(listen, host, port)) return usage("--listen needs HOST:PORT, got '" + listen + "'");
  } else if (auto it = options.robot.services.find("gateway"); it != options.robot.services.end()) {
    if (!split_host_port(it->second, host, port)) return usage("the robot config's gateway endpoint is not http://HOST:PORT");
    if (port == 0) port = 8080;
  }
  options.host = host;
  options.port = port;
  if (!token_file.empty()) {
    std::ifstream in(token_file);
    std::string token;
    if (in && std::getline(in, token) && !token.empty()) {
      options.token = token;
    } else {
      token = gateway::generate_token();
      const mode_t old = ::umask(077);
      std::ofstream out(token_file, std::ios::trunc);
      out << token << '\n';
      ::umask(old);
      ::chmod(token_file.c_str(), 0600);
      if (!out) {
        std::cerr << "actionpool-gateway: cannot write the token to " << token_file << '\n';
        return 1;
      }
      options.token = token;
      std::cerr << "actionpool-gateway: a new bearer token is in " << token_file << " (mode 0600)\n";
    }
  }
  auto gw = gateway::Gateway::start(std::move(options));
  if (!gw.ok()) {
    std::cerr << "actionpool-gateway: " << gw.error().message << '\n';
    return 1;
  }
  std::cout << "ready gateway " << gw.value()->url() << std::endl;
  std::thread waiter([&signals, &gw] {
    int sig = 0;
    sigwait(&signals, &sig);
    gw.value()->stop();
  });
  gw.value()->wait();
  ::kill(::getpid(), SIGTERM);  // wakes the waiter if the server ended on its own
  waiter.join();
  return 0;
}
