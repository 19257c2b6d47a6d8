#include "actionpool/worldmodel/change_feed.hpp"

#include "pg.hpp"

namespace actionpool::worldmodel {

using namespace detail;

namespace {
// Only wakes the reader; the payload is not trusted for content (the table is).
class Wakeup final : public pqxx::notification_receiver {
 public:
  Wakeup(pqxx::connection_base& c, bool& flag) : pqxx::notification_receiver(c, kChangeChannel), flag_(flag) {}
  void operator()(const std::string&, int) override { flag_ = true; }

 private:
  bool& flag_;
};
}  // namespace

struct ChangeFeed::Impl {
  std::unique_ptr<pqxx::connection> conn;
  bool woken = false;
  std::unique_ptr<Wakeup> receiver;
  std::int64_t last = 0;

  Result<std::vector<Change>> read() {
    try {
      pqxx::work w(*conn);
      auto r = changes_after(w, last, 10000);
      w.commit();
      if (r.ok() && !r->empty()) last = r->back().seq;
      return r;
    } catch (const std::exception& e) {
      return db_error(e, "reading world-model changes");
    }
  }
};

ChangeFeed::ChangeFeed(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ChangeFeed::ChangeFeed(ChangeFeed&&) noexcept = default;
ChangeFeed& ChangeFeed::operator=(ChangeFeed&&) noexcept = default;
ChangeFeed::~ChangeFeed() = default;

Result<ChangeFeed> ChangeFeed::open(const std::string& url, std::int64_t after_seq) {
  auto c = connect(url, true);
  if (!c.ok()) return c.error();
  auto impl = std::make_unique<Impl>();
  impl->conn = std::move(c.value());
  impl->last = after_seq;
  try {
    impl->receiver = std::make_unique<Wakeup>(*impl->conn, impl->woken);  // LISTEN before the first read
  } catch (const std::exception& e) {
    return db_error(e, "listening for world-model changes");
  }
  return ChangeFeed(std::move(impl));
}

Result<std::vector<Change>> ChangeFeed::next(std::chrono::milliseconds timeout) {
  auto r = impl_->read();
  if (!r.ok() || !r->empty()) return r;
  auto deadline = std::chrono::steady_clock::now() + timeout;
  try {
    impl_->woken = false;
    impl_->conn->get_notifs();
    while (!impl_->woken) {
      auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      impl_->conn->await_notification(static_cast<long>(left.count() / 1000000), static_cast<long>(left.count() % 1000000));
    }
  } catch (const std::exception& e) {
    return db_error(e, "waiting for world-model changes");
  }
  return impl_->read();
}

std::int64_t ChangeFeed::last_seq() const { return impl_->last; }

}  // namespace actionpool::worldmodel
