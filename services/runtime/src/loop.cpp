#include "actionpool/runtime/loop.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <map>
#include <mutex>
#include <sys/eventfd.h>
#include <thread>
#include <unistd.h>
#include <unordered_map>
#include <vector>

#include "actionpool/runtime/log.hpp"
#include "sockets.hpp"

namespace actionpool::runtime {

namespace {

int g_signal_pipe[2] = {-1, -1};

extern "C" void on_signal_handler(int sig) {
  const int saved = errno;
  const unsigned char s = static_cast<unsigned char>(sig);
  if (g_signal_pipe[1] >= 0) (void)!::write(g_signal_pipe[1], &s, 1);
  errno = saved;
}

const Log& loop_log() {
  static const Log log("loop");
  return log;
}

}  // namespace

struct Loop::Impl {
  Clock clock;
  mutable std::mutex mu;
  std::map<std::pair<double, TimerId>, Fn> queue;
  std::unordered_map<TimerId, double> when;
  TimerId next_timer = 1;
  std::atomic<bool> stop{false};
  std::atomic<std::thread::id> owner{std::this_thread::get_id()};
  int wake_fd = -1;

  struct Watch {
    WatchId id;
    void* socket;  // a ZeroMQ socket, or nullptr for a file descriptor
    int fd;
    std::function<void()> on_readable;
  };
  std::vector<Watch> watches;
  WatchId next_watch = 1;
  std::vector<zmq_pollitem_t> items;
  std::vector<WatchId> item_ids;
  bool dirty = true;

  explicit Impl(Clock c) : clock(c) {
    wake_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  }
  ~Impl() {
    if (wake_fd >= 0) ::close(wake_fd);
  }

  void wake() {
    const std::uint64_t one = 1;
    (void)!::write(wake_fd, &one, sizeof one);
  }

  void drain_wake() {
    std::uint64_t n = 0;
    while (::read(wake_fd, &n, sizeof n) > 0) {
    }
  }

  WatchId add_watch(void* socket, int fd, std::function<void()> cb) {
    const WatchId id = next_watch++;
    watches.push_back({id, socket, fd, std::move(cb)});
    dirty = true;
    return id;
  }

  void rebuild() {
    items.clear();
    item_ids.clear();
    items.push_back({nullptr, wake_fd, ZMQ_POLLIN, 0});
    item_ids.push_back(0);
    for (const Watch& w : watches) {
      items.push_back({w.socket, w.socket ? 0 : w.fd, ZMQ_POLLIN, 0});
      item_ids.push_back(w.id);
    }
    dirty = false;
  }

  // Runs every timer that is due; returns the poll timeout in ms (-1: none pending).
  long run_due_timers() {
    for (;;) {
      if (stop.load()) return 0;
      Fn fn;
      {
        std::lock_guard lock(mu);
        if (queue.empty()) return -1;
        auto it = queue.begin();
        const double wait = clock.wall_until(it->first.first);
        if (wait > 0) return static_cast<long>(std::min(std::ceil(wait * 1000.0), 60000.0));
        fn = std::move(it->second);
        when.erase(it->first.second);
        queue.erase(it);
      }
      guarded(fn);
    }
  }

  static void guarded(const std::function<void()>& fn) {
    try {
      fn();
    } catch (const std::exception& e) {
      loop_log().error("loop.callback_failed", {{"what", e.what()}});
    } catch (...) {
      loop_log().error("loop.callback_failed", {{"what", "unknown exception"}});
    }
  }

  void dispatch_ready() {
    // Copy the ready ids first: a callback may add or remove watches.
    std::vector<WatchId> ready;
    for (std::size_t i = 1; i < items.size(); ++i)
      if (items[i].revents & ZMQ_POLLIN) ready.push_back(item_ids[i]);
    if (items[0].revents & ZMQ_POLLIN) drain_wake();
    for (WatchId id : ready) {
      if (stop.load()) return;
      auto it = std::find_if(watches.begin(), watches.end(), [&](const Watch& w) { return w.id == id; });
      if (it == watches.end()) continue;
      auto cb = it->on_readable;  // the watch may be removed inside
      guarded(cb);
    }
  }
};

Loop::Loop(Clock clock) : impl_(std::make_unique<Impl>(clock)) {}
Loop::~Loop() = default;

double Loop::now() const { return impl_->clock.now(); }
const Clock& Loop::clock() const { return impl_->clock; }

Loop::TimerId Loop::call_at(double t, Fn fn) {
  TimerId id;
  bool earliest;
  {
    std::lock_guard lock(impl_->mu);
    id = impl_->next_timer++;
    impl_->queue.emplace(std::make_pair(t, id), std::move(fn));
    impl_->when.emplace(id, t);
    earliest = impl_->queue.begin()->first.second == id;
  }
  // The loop's own thread recomputes its timeout after every callback; others must wake it.
  if (earliest && !on_loop_thread()) impl_->wake();
  return id;
}

void Loop::cancel(TimerId id) {
  std::lock_guard lock(impl_->mu);
  auto it = impl_->when.find(id);
  if (it == impl_->when.end()) return;
  impl_->queue.erase({it->second, id});
  impl_->when.erase(it);
}

void Loop::run() {
  impl_->owner.store(std::this_thread::get_id());
  while (!impl_->stop.load()) {
    const long timeout = impl_->run_due_timers();
    if (impl_->stop.load()) break;
    if (impl_->dirty) impl_->rebuild();
    const int n = zmq_poll(impl_->items.data(), static_cast<int>(impl_->items.size()), timeout);
    if (n < 0) {
      if (zmq_errno() == EINTR) continue;
      if (zmq_errno() == ETERM) break;
      loop_log().error("loop.poll_failed", {{"what", zmq_strerror(zmq_errno())}});
      continue;
    }
    if (n > 0) impl_->dispatch_ready();
  }
  impl_->stop.store(false);  // a later run() runs again
}

void Loop::stop() {
  impl_->stop.store(true);
  impl_->wake();
}

bool Loop::stopping() const { return impl_->stop.load(); }

bool Loop::on_loop_thread() const { return impl_->owner.load() == std::this_thread::get_id(); }

Loop::WatchId Loop::watch_fd(int fd, std::function<void()> on_readable) {
  ACTIONPOOL_ASSERT_ON_LOOP(*this);
  return impl_->add_watch(nullptr, fd, std::move(on_readable));
}

void Loop::unwatch(WatchId id) {
  ACTIONPOOL_ASSERT_ON_LOOP(*this);
  auto& w = impl_->watches;
  w.erase(std::remove_if(w.begin(), w.end(), [&](const Impl::Watch& x) { return x.id == id; }), w.end());
  impl_->dirty = true;
}

void Loop::stop_on_signals(std::function<void(int)> on_signal) {
  if (g_signal_pipe[0] < 0) {
    if (::pipe2(g_signal_pipe, O_NONBLOCK | O_CLOEXEC) != 0) {
      loop_log().error("loop.signals_unavailable", {{"what", "pipe2 failed"}});
      return;
    }
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal_handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  watch_fd(g_signal_pipe[0], [this, on_signal = std::move(on_signal)] {
    unsigned char s = 0;
    while (::read(g_signal_pipe[0], &s, 1) == 1) {
      if (on_signal) on_signal(s);
      stop();
    }
  });
}

namespace detail {

void off_loop_thread(const char* file, int line) {
  std::fprintf(stderr, "%s:%d: loop-owned state touched off its loop's thread\n", file, line);
  std::fflush(stderr);
  std::abort();
}

Loop::WatchId LoopAccess::watch_socket(Loop& loop, zmq::socket_t& socket, std::function<void()> on_readable) {
  ACTIONPOOL_ASSERT_ON_LOOP(loop);
  return loop.impl_->add_watch(socket.handle(), -1, std::move(on_readable));
}

}  // namespace detail

}  // namespace actionpool::runtime
