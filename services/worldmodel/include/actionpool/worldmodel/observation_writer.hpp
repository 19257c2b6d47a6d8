#pragma once
// Batches observations from perception agents into few transactions: a thread with its own
// connection commits every max_delay or every max_batch observations, whichever comes first.
// submit() never blocks on the database.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "actionpool/worldmodel/error.hpp"
#include "actionpool/worldmodel/observation.hpp"
#include "actionpool/worldmodel/world_model.hpp"

namespace actionpool::worldmodel {

class ObservationWriter {
 public:
  struct Options {
    std::chrono::milliseconds max_delay{20};
    std::size_t max_batch = 1000;
    std::size_t max_queue = 100000;  // submit() refuses beyond this (the agent is too fast)
    bool durable = false;            // see WorldModel::observe(batch, durable)
    WorldModel::Options model;
    // Called on the writer thread for each refused observation.
    std::function<void(const Observation&, const Error&)> on_reject;
  };

  struct Stats {
    std::uint64_t submitted = 0, applied = 0, rejected = 0, batches = 0;
    std::uint64_t out_of_order = 0;  // of the rejected: older than the object's last evidence
    std::optional<Error> last_error;
  };

  static Result<std::unique_ptr<ObservationWriter>> start(const std::string& url, Options options);
  ~ObservationWriter();  // commits what is queued, then stops

  Status submit(Observation observation);
  // Waits until everything submitted before the call is committed; the first database error
  // since the last flush, if any.
  Status flush();
  Stats stats() const;

  ObservationWriter(const ObservationWriter&) = delete;
  ObservationWriter& operator=(const ObservationWriter&) = delete;

 private:
  struct Impl;
  explicit ObservationWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace actionpool::worldmodel
