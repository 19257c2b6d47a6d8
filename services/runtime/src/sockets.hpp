#pragma once
// Private: the process's ZeroMQ context, socket creation with the options applied in one place,
// and the loop's socket watch list.
#include <functional>
#include <string>
#include <vector>

#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "actionpool/proto/result.hpp"
#include "actionpool/runtime/frames.hpp"
#include "actionpool/runtime/log.hpp"
#include "actionpool/runtime/loop.hpp"
#include "actionpool/runtime/socket_options.hpp"

namespace actionpool::runtime {

namespace detail {

// The loop's poll set holds ZeroMQ sockets as well as file descriptors.
struct LoopAccess {
  static Loop::WatchId watch_socket(Loop& loop, zmq::socket_t& socket, std::function<void()> on_readable);
};

}  // namespace detail

// One context per process, so inproc:// endpoints connect across every node of the process
// (the all-in-one mode). Never destroyed: a context's destructor would wait for sockets.
zmq::context_t& context();
// Closes a socket made by make_socket (every one must be closed this way; see sockets.cpp).
void close_socket(zmq::socket_t& socket);

enum class SocketRole { Router, Publisher, Dealer, Subscriber, ZapHandler };

// A socket of that role with every option set (linger 0, HWMs, frame cap, reconnect intervals,
// security). The one place sockets are configured.
zmq::socket_t make_socket(SocketRole role, const SocketOptions& options);
// Where CURVE keys are applied (the ZAP handler that checks client keys: curve_auth.hpp).
void apply_security(zmq::socket_t& socket, SocketRole role, const SocketOptions& options);

// Binds and returns the bound endpoint (ZMQ_LAST_ENDPOINT), or an `unavailable` error.
proto::Result<std::string> bind_socket(zmq::socket_t& socket, const std::string& endpoint);

// The next whole message (all its frames) without waiting: false when there is none (or the
// socket failed, which is logged).
bool receive(zmq::socket_t& socket, std::vector<zmq::message_t>& parts, const Log& log);

// Random lowercase hex of `digits` characters (incarnations, request id prefixes).
std::string random_hex(int digits);

std::size_t total_size(const std::vector<zmq::message_t>& parts, std::size_t from = 0);
Frame to_frame(const zmq::message_t& m);
void add_frames(zmq::multipart_t& out, Frames frames);

}  // namespace actionpool::runtime
