#pragma once
// Waits for world-model changes on its own connection (LISTEN/NOTIFY) and returns them in
// sequence order; no polling delay, no lost change (the changes table is the source of truth,
// the notification only wakes the reader).
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "actionpool/worldmodel/change.hpp"
#include "actionpool/worldmodel/error.hpp"

namespace actionpool::worldmodel {

class ChangeFeed {
 public:
  // Starts after change `after_seq` (e.g. a snapshot's seq).
  static Result<ChangeFeed> open(const std::string& url, std::int64_t after_seq);

  ChangeFeed(ChangeFeed&&) noexcept;
  ChangeFeed& operator=(ChangeFeed&&) noexcept;
  ~ChangeFeed();

  // The changes after the last one returned; waits up to `timeout` when there are none yet.
  Result<std::vector<Change>> next(std::chrono::milliseconds timeout);
  std::int64_t last_seq() const;

 private:
  struct Impl;
  explicit ChangeFeed(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace actionpool::worldmodel
