#pragma once
// What can be set on the runtime's ZeroMQ sockets. The runtime applies it in one place
// (src/sockets.cpp: linger 0, high-water marks, the frame size cap, reconnect intervals, and the
// security hook where CURVE keys go), so no socket is configured differently by accident.
#include <cstddef>
#include <optional>
#include <string>

namespace actionpool::runtime {

// CURVE keys, Z85-encoded (zmq_curve_keypair). A server socket (ROUTER, PUB) uses its own pair;
// a client socket (DEALER, SUB) its own pair and the server's public key. A CURVE server accepts
// any client that knows its public key unless the process runs a CurveAuthenticator
// (curve_auth.hpp), which admits only the robot's listed client keys.
struct CurveKeys {
  std::string public_key;
  std::string secret_key;
  std::string server_key;  // clients: the server's public key
};

struct SocketOptions {
  int send_hwm = 100000;   // messages queued per peer before PUB/ROUTER drop (sequence gaps show it)
  int recv_hwm = 100000;
  // Frames above this are refused by libzmq itself (the peer is disconnected); smaller messages
  // above the wire limit (proto::wire::kMaxMessageBytes) get a too_large reply instead.
  std::size_t max_frame_bytes = std::size_t{64} << 20;
  int reconnect_ms = 100;
  int reconnect_max_ms = 1000;
  std::optional<CurveKeys> curve;
};

}  // namespace actionpool::runtime
