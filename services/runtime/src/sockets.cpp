#include "sockets.hpp"

#include <atomic>
#include <random>
#include <unistd.h>

#include "actionpool/runtime/log.hpp"

namespace actionpool::runtime {

namespace {

// Terminating the context at exit flushes what closed sockets still hold within their linger
// (a node's last heartbeat). With a socket still open it would wait forever: then it is left.
struct ContextHolder {
  zmq::context_t* ctx = new zmq::context_t(1);
  std::atomic<int> open{0};
  ~ContextHolder() {
    if (open.load() == 0) delete ctx;
  }
};

ContextHolder& holder() {
  static ContextHolder h;
  return h;
}

}  // namespace

zmq::context_t& context() { return *holder().ctx; }

void close_socket(zmq::socket_t& socket) {
  if (socket.handle() == nullptr) return;
  socket.close();
  --holder().open;
}

void apply_security(zmq::socket_t& socket, SocketRole role, const SocketOptions& options) {
  if (!options.curve || role == SocketRole::ZapHandler) return;
  const CurveKeys& k = *options.curve;
  if (role == SocketRole::Router || role == SocketRole::Publisher) {
    socket.set(zmq::sockopt::curve_server, 1);
    socket.set(zmq::sockopt::curve_secretkey, k.secret_key);
  } else {
    socket.set(zmq::sockopt::curve_serverkey, k.server_key);
    socket.set(zmq::sockopt::curve_publickey, k.public_key);
    socket.set(zmq::sockopt::curve_secretkey, k.secret_key);
  }
}

zmq::socket_t make_socket(SocketRole role, const SocketOptions& options) {
  const zmq::socket_type type = role == SocketRole::Router      ? zmq::socket_type::router
                                : role == SocketRole::Publisher ? zmq::socket_type::pub
                                : role == SocketRole::Dealer    ? zmq::socket_type::dealer
                                : role == SocketRole::ZapHandler ? zmq::socket_type::rep
                                                                : zmq::socket_type::sub;
  zmq::socket_t s(context(), type);
  ++holder().open;
  s.set(zmq::sockopt::linger, 0);  // closing never waits for a dead peer
  s.set(zmq::sockopt::sndhwm, options.send_hwm);
  s.set(zmq::sockopt::rcvhwm, options.recv_hwm);
  s.set(zmq::sockopt::maxmsgsize, static_cast<int64_t>(options.max_frame_bytes));
  s.set(zmq::sockopt::reconnect_ivl, options.reconnect_ms);
  s.set(zmq::sockopt::reconnect_ivl_max, options.reconnect_max_ms);
  s.set(zmq::sockopt::tcp_keepalive, 1);
  // A reply to a client that went away fails visibly (EHOSTUNREACH) instead of vanishing.
  if (role == SocketRole::Router) s.set(zmq::sockopt::router_mandatory, 1);
  apply_security(s, role, options);
  return s;
}

proto::Result<std::string> bind_socket(zmq::socket_t& socket, const std::string& endpoint) {
  try {
    socket.bind(endpoint);
  } catch (const zmq::error_t& e) {
    return proto::make_error(proto::ErrorCode::Unavailable, "cannot bind " + endpoint + ": " + e.what(), "runtime");
  }
  return socket.get(zmq::sockopt::last_endpoint);
}

bool receive(zmq::socket_t& socket, std::vector<zmq::message_t>& parts, const Log& log) {
  parts.clear();
  try {
    return zmq::recv_multipart(socket, std::back_inserter(parts), zmq::recv_flags::dontwait).has_value();
  } catch (const zmq::error_t& e) {
    log.error("socket.receive_failed", {{"what", e.what()}});
    return false;
  }
}

std::string random_hex(int digits) {
  static thread_local std::mt19937_64 rng{std::random_device{}() ^ (static_cast<std::uint64_t>(::getpid()) << 32)};
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (int i = 0; i < digits; ++i) out.push_back(kHex[rng() & 15]);
  return out;
}

std::size_t total_size(const std::vector<zmq::message_t>& parts, std::size_t from) {
  std::size_t n = 0;
  for (std::size_t i = from; i < parts.size(); ++i) n += parts[i].size();
  return n;
}

Frame to_frame(const zmq::message_t& m) {
  const auto* p = static_cast<const std::uint8_t*>(m.data());
  return Frame(p, p + m.size());
}

void add_frames(zmq::multipart_t& out, Frames frames) {
  for (Frame& f : frames) out.addmem(f.data(), f.size());
}

}  // namespace actionpool::runtime
