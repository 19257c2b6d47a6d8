#include "actionpool/worldmodel/observation_writer.hpp"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

namespace actionpool::worldmodel {

struct ObservationWriter::Impl {
  Options opt;
  std::optional<WorldModel> model;  // used on the writer thread only

  std::mutex m;
  std::condition_variable wake, done;
  std::deque<Observation> queue;
  std::uint64_t submitted = 0, processed = 0;
  std::uint64_t flush_target = 0;  // a flush() waits for processed >= this
  bool stopping = false;
  std::optional<Error> pending_error;  // the first failure since the last flush
  Stats stats;
  std::thread thread;

  void run();
  void write(std::vector<Observation>& batch);
};

void ObservationWriter::Impl::write(std::vector<Observation>& batch) {
  auto r = model->observe(std::span<const Observation>(batch), opt.durable);
  if (!r.ok() && r.error().code == ErrorCode::Unavailable) r = model->observe(std::span<const Observation>(batch), opt.durable);  // once more: the connection may have been re-established
  {
    std::lock_guard lk(m);
    ++stats.batches;
    if (!r.ok()) {
      stats.rejected += batch.size();
      stats.last_error = r.error();
      if (!pending_error) pending_error = r.error();
    } else {
      stats.applied += r->applied;
      stats.rejected += r->rejected.size();
      stats.out_of_order += r->out_of_order;
      if (!r->rejected.empty()) stats.last_error = r->rejected.back().second;
    }
  }
  // Every observation that is not applied reaches on_reject, also when the whole batch failed
  // (the database is down): a counter alone hides 17,337 lost observations. The callback runs on
  // the writer thread without our lock, so submit() goes on meanwhile.
  if (!opt.on_reject) return;
  if (!r.ok()) {
    for (const Observation& o : batch) opt.on_reject(o, r.error());
  } else {
    for (const auto& [i, e] : r->rejected) opt.on_reject(batch[i], e);
  }
}

void ObservationWriter::Impl::run() {
  std::unique_lock lk(m);
  for (;;) {
    wake.wait(lk, [&] { return stopping || !queue.empty(); });
    if (queue.empty()) break;  // stopping and drained
    // Collect for up to max_delay after the first observation arrived, unless the batch is full,
    // a flush waits or we are stopping.
    auto deadline = std::chrono::steady_clock::now() + opt.max_delay;
    wake.wait_until(lk, deadline, [&] {
      return stopping || queue.size() >= opt.max_batch || flush_target > processed;
    });
    std::vector<Observation> batch;
    std::size_t n = std::min(queue.size(), opt.max_batch);
    batch.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      batch.push_back(std::move(queue.front()));
      queue.pop_front();
    }
    lk.unlock();
    write(batch);
    lk.lock();
    processed += n;
    done.notify_all();
  }
}

ObservationWriter::ObservationWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Result<std::unique_ptr<ObservationWriter>> ObservationWriter::start(const std::string& url, Options options) {
  if (options.max_batch == 0) return make_error(ErrorCode::InvalidArgument, "observation writer: max_batch must be >= 1");
  auto model = WorldModel::open(url, options.model);
  if (!model.ok()) return model.error();
  auto impl = std::make_unique<Impl>();
  impl->opt = std::move(options);
  impl->model.emplace(std::move(model.value()));
  Impl* p = impl.get();
  impl->thread = std::thread([p] { p->run(); });
  return std::unique_ptr<ObservationWriter>(new ObservationWriter(std::move(impl)));
}

ObservationWriter::~ObservationWriter() {
  {
    std::lock_guard lk(impl_->m);
    impl_->stopping = true;
  }
  impl_->wake.notify_all();
  if (impl_->thread.joinable()) impl_->thread.join();
}

Status ObservationWriter::submit(Observation observation) {
  std::lock_guard lk(impl_->m);
  if (impl_->stopping) return make_error(ErrorCode::Conflict, "observation writer is stopping");
  if (impl_->queue.size() >= impl_->opt.max_queue)
    return make_error(ErrorCode::Conflict, "observation writer queue is full (" + std::to_string(impl_->opt.max_queue) +
                                               " observations); the database cannot keep up");
  impl_->queue.push_back(std::move(observation));
  ++impl_->submitted;
  ++impl_->stats.submitted;
  if (impl_->queue.size() == 1 || impl_->queue.size() >= impl_->opt.max_batch) impl_->wake.notify_one();
  return {};
}

Status ObservationWriter::flush() {
  std::unique_lock lk(impl_->m);
  std::uint64_t target = impl_->submitted;
  impl_->flush_target = std::max(impl_->flush_target, target);
  impl_->wake.notify_one();
  impl_->done.wait(lk, [&] { return impl_->processed >= target; });
  if (auto first = std::exchange(impl_->pending_error, std::nullopt)) return *first;
  return {};
}

ObservationWriter::Stats ObservationWriter::stats() const {
  std::lock_guard lk(impl_->m);
  return impl_->stats;
}

}  // namespace actionpool::worldmodel
