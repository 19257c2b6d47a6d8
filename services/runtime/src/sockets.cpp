#include "sockets.hpp"

namespace actionpool::runtime {

zmq::context_t& context() {
  static zmq::context_t* ctx = new zmq::context_t(1);  // NOLINT: intentionally never destroyed
  return *ctx;
}

void apply_security(zmq::socket_t& socket, SocketRole role, const SocketOptions& options) {
  if (!options.curve) return;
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
                                                                : zmq::socket_type::sub;
  zmq::socket_t s(context(), type);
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
