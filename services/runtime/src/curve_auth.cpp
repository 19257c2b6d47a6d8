#include "actionpool/runtime/curve_auth.hpp"

#include <mutex>
#include <set>
#include <thread>

#include "sockets.hpp"

namespace actionpool::runtime {

namespace {
constexpr const char* kZapEndpoint = "inproc://zeromq.zap.01";

std::string z85(const std::string& binary) {
  char out[41] = {};
  zmq_z85_encode(out, reinterpret_cast<const std::uint8_t*>(binary.data()), binary.size());
  return out;
}
}  // namespace

proto::Result<std::string> decode_curve_key(const std::string& key) {
  if (key.size() != 40)
    return proto::make_error(proto::ErrorCode::InvalidArgument,
                             "a CURVE key is 40 Z85 characters, got " + std::to_string(key.size()), "curve");
  std::string bin(32, '\0');
  if (zmq_z85_decode(reinterpret_cast<std::uint8_t*>(bin.data()), key.c_str()) == nullptr)
    return proto::make_error(proto::ErrorCode::InvalidArgument, "'" + key + "' is not a Z85-encoded CURVE key", "curve");
  return bin;
}

struct CurveAuthenticator::Impl {
  Log log;
  zmq::socket_t socket;
  std::thread thread;
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::set<std::string> keys;  // 32-byte binary public keys
  CurveAuthenticator* owner = nullptr;

  explicit Impl(Log l) : log(std::move(l)) {}

  // One ZAP request: version, request id, domain, address, routing id, mechanism, credentials.
  void answer(std::vector<zmq::message_t>& req) {
    auto text = [&](std::size_t i) { return i < req.size() ? req[i].to_string() : std::string(); };
    std::string status = "400", why = "refused";
    std::string user;
    if (req.size() < 6 || text(0) != "1.0") {
      status = "500";
      why = "malformed ZAP request";
    } else if (text(5) != "CURVE") {
      // NULL and PLAIN sockets are not ours to police: a socket without CURVE has no key to check.
      status = "200";
      why = "OK";
    } else {
      const std::string key = req.size() > 6 ? req[6].to_string() : std::string();
      bool known;
      {
        std::lock_guard<std::mutex> lock(mutex);
        known = keys.count(key) > 0;
      }
      if (known) {
        status = "200";
        why = "OK";
        user = z85(key);
        ++owner->admitted_;
      } else {
        ++owner->refused_;
        log.warn("curve.refused", {{"address", text(3)}, {"client_key", key.size() == 32 ? z85(key) : std::string("?")},
                                   {"why", "the client's public key is not in the robot's list"}});
      }
    }
    zmq::multipart_t reply;
    reply.addstr("1.0");
    reply.addstr(text(1));
    reply.addstr(status);
    reply.addstr(why);
    reply.addstr(user);
    reply.addstr("");
    try {
      reply.send(socket);
    } catch (const zmq::error_t& e) {
      log.error("curve.reply_failed", {{"what", e.what()}});
    }
  }

  void run() {
    std::vector<zmq::message_t> parts;
    while (!stop.load()) {
      zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
      try {
        if (zmq::poll(&item, 1, std::chrono::milliseconds(100)) <= 0) continue;
      } catch (const zmq::error_t&) {
        continue;  // EINTR
      }
      while (receive(socket, parts, log)) answer(parts);
    }
  }
};

CurveAuthenticator::CurveAuthenticator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) { impl_->owner = this; }

proto::Result<std::unique_ptr<CurveAuthenticator>> CurveAuthenticator::start(const std::vector<std::string>& allowed,
                                                                             Log log) {
  auto impl = std::make_unique<Impl>(std::move(log));
  for (const auto& k : allowed) {
    auto bin = decode_curve_key(k);
    if (!bin.ok()) return bin.error();
    impl->keys.insert(bin.value());
  }
  impl->socket = make_socket(SocketRole::ZapHandler, SocketOptions{});
  try {
    impl->socket.bind(kZapEndpoint);
  } catch (const zmq::error_t& e) {
    close_socket(impl->socket);
    return proto::make_error(proto::ErrorCode::Conflict,
                             std::string("this process has a ZAP handler already (") + e.what() + ")", "curve");
  }
  std::unique_ptr<CurveAuthenticator> a(new CurveAuthenticator(std::move(impl)));
  Impl* raw = a->impl_.get();
  raw->thread = std::thread([raw] { raw->run(); });
  return a;
}

proto::Status CurveAuthenticator::allow(const std::vector<std::string>& allowed) {
  std::set<std::string> keys;
  for (const auto& k : allowed) {
    auto bin = decode_curve_key(k);
    if (!bin.ok()) return bin.error();
    keys.insert(bin.value());
  }
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->keys = std::move(keys);
  return {};
}

CurveAuthenticator::~CurveAuthenticator() {
  impl_->stop = true;
  if (impl_->thread.joinable()) impl_->thread.join();
  close_socket(impl_->socket);
}

}  // namespace actionpool::runtime
