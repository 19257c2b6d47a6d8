#pragma once
// Admitting only the robot's own keys (SPEC §4 security). With CURVE keys configured, every
// server socket (ROUTER, PUB) encrypts; without an authenticator it still accepts any client that
// knows the server's public key. A CurveAuthenticator is the process's ZAP handler (ZeroMQ RFC 27,
// `inproc://zeromq.zap.01`): every CURVE handshake on every socket of the process is checked
// against its list of client public keys, and a client with another key is refused (the
// handshake fails, the client sees a timeout) and logged with its address and key. Public keys
// are not secrets; secret keys are never logged.
//
// One per process (the ZAP endpoint is per context). It answers on a thread of its own, so a
// busy service loop never stalls a handshake; the list can be changed while it runs.
#include <atomic>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "actionpool/proto/result.hpp"
#include "actionpool/runtime/log.hpp"

namespace actionpool::runtime {

class CurveAuthenticator {
 public:
  // `allowed`: Z85-encoded client public keys (40 characters each). A malformed key is an
  // invalid_argument error naming it; a second authenticator in the process is a conflict.
  static proto::Result<std::unique_ptr<CurveAuthenticator>> start(const std::vector<std::string>& allowed, Log log);
  ~CurveAuthenticator();
  CurveAuthenticator(const CurveAuthenticator&) = delete;
  CurveAuthenticator& operator=(const CurveAuthenticator&) = delete;

  // Replaces the list (a reloaded robot config); handshakes already admitted stay.
  proto::Status allow(const std::vector<std::string>& allowed);

  std::size_t admitted() const { return admitted_.load(); }
  std::size_t refused() const { return refused_.load(); }

  struct Impl;

 private:
  explicit CurveAuthenticator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  std::atomic<std::size_t> admitted_{0}, refused_{0};
  friend struct Impl;
};

// Decodes a Z85 CURVE key (40 characters) to its 32 bytes, or an invalid_argument error.
proto::Result<std::string> decode_curve_key(const std::string& z85);

}  // namespace actionpool::runtime
