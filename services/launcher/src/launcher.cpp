#include "actionpool/launcher/launcher.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <thread>

#include "actionpool/proto/wire/pool.hpp"
#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/liveness.hpp"
#include "actionpool/runtime/log.hpp"

namespace actionpool::launcher {

namespace fs = std::filesystem;
using proto::ErrorCode;
using proto::make_error;

std::vector<ServiceSpec> services_of(const proto::RobotConfig& c, const fs::path& bin, std::vector<std::string>* missing) {
  std::vector<ServiceSpec> want;
  auto has = [&](const char* s) { return c.services.count(s) != 0; };
  if (has("hal")) want.push_back({"hal", bin / "actionpool-hal", {}});
  if (has("worldmodel")) want.push_back({"worldmodel", bin / "actionpool-worldmodel", {}});
  if (has("perception")) want.push_back({"perception", bin / "actionpool-perception", {}});
  for (const auto& r : c.resources) want.push_back({pool_node(r.name), bin / "actionpool-pool", {"--resource", r.name}});
  if (has("listener")) want.push_back({"listener", bin / "actionpool-listener", {}});
  if (has("gateway")) want.push_back({"gateway", bin / "actionpool-gateway", {}});
  std::vector<ServiceSpec> out;
  for (auto& s : want) {
    if (::access(s.executable.c_str(), X_OK) == 0) out.push_back(std::move(s));
    else if (missing) missing->push_back(s.node + " (" + s.executable.string() + " is not built)");
  }
  return out;
}

namespace {

std::string describe_exit(int st) {
  if (WIFEXITED(st)) return "exited with status " + std::to_string(WEXITSTATUS(st));
  if (WIFSIGNALED(st)) {
    const int sig = WTERMSIG(st);
    const char* name = sigabbrev_np(sig);
    return "killed by signal " + std::to_string(sig) + (name ? std::string(" (SIG") + name + ")" : std::string());
  }
  return "ended (status " + std::to_string(st) + ")";
}

// Runs a command through the shell; its exit code and stdout.
std::pair<int, std::string> shell(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return {-1, out};
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int st = ::pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

char text_buf[64];
const char* fmt_seconds(double s) {
  std::snprintf(text_buf, sizeof text_buf, "%.2f s", s);
  return text_buf;
}

}  // namespace

struct Launcher::Impl {
  struct Child {
    ServiceSpec spec;
    pid_t pid = 0;
    int out_fd = -1;
    runtime::Loop::WatchId watch = 0;
    bool watching = false;
    std::string buffer;
    bool ready = false;
    bool up = false;
    bool liveness_watched = false;
    double started = 0;  // wall
    int crashes = 0;     // consecutive
    hal::EventLoop::TimerId ready_timer = 0;
    hal::EventLoop::TimerId restart_timer = 0;
  };

  runtime::Loop& loop;
  LaunchOptions opt;
  std::ostream& out;
  runtime::Log log{"launcher"};
  ResolvedRobot robot;
  StackState state;
  std::unique_ptr<runtime::Liveness> liveness;
  std::vector<std::unique_ptr<runtime::Client>> task_clients;
  std::vector<std::unique_ptr<Child>> children;
  hal::EventLoop::TimerId reap_timer = 0;
  bool started = false;
  bool stopping = false;
  bool shut_down = false;
  bool announced_all_up = false;
  bool db_started = false;
  fs::path db_dir;
  double start_wall = 0;

  Impl(runtime::Loop& l, LaunchOptions o, std::ostream& os) : loop(l), opt(std::move(o)), out(os) {}

  hal::EventLoop::TimerId after_wall(double seconds, hal::EventLoop::Fn fn) {
    return loop.call_at(loop.now() + seconds * loop.clock().time_scale(), std::move(fn));
  }
  ServiceState& state_of(const Child& c) {
    for (auto& s : state.services)
      if (s.node == c.spec.node) return s;
    throw std::logic_error("no state for " + c.spec.node);
  }
  Child* child(const std::string& node) {
    for (auto& c : children)
      if (c->spec.node == node) return c.get();
    return nullptr;
  }
  void save() {
    if (auto s = write_state(state); !s.ok()) log.error("state.write_failed", {{"error", s.error().message}});
  }
  void line(const std::string& text) { out << text << std::endl; }

  proto::Status start_database() {
    if (!opt.database) return {};
    if (const char* url = std::getenv("DATABASE_URL"); url && *url) {
      state.database_url = url;
      line("database    " + state.database_url + " (DATABASE_URL)");
      return {};
    }
    db_dir = opt.database_dir.empty() ? opt.source_dir / "var" / "pg" : opt.database_dir;
    const std::string script = quote((opt.source_dir / "db" / "cluster.sh").string());
    const bool was_running = shell("bash " + script + " status " + quote(db_dir.string()) + " 2>/dev/null").first == 0;
    auto [rc, text] = shell("bash " + script + " start " + quote(db_dir.string()) + " 2>&1");
    const auto at = text.rfind("postgresql://");
    if (rc != 0 || at == std::string::npos)
      return make_error(ErrorCode::Unavailable, "the private PostgreSQL did not start (db/cluster.sh start " +
                                                     db_dir.string() + "): " + text +
                                                     " — set DATABASE_URL to use another, or --no-db");
    std::string url = text.substr(at);
    while (!url.empty() && (url.back() == '\n' || url.back() == '\r')) url.pop_back();
    db_started = !was_running;
    state.database_url = url;
    ::setenv("DATABASE_URL", url.c_str(), 1);
    line("database    " + url + " (private cluster in " + db_dir.string() + (db_started ? ")" : ", already running)"));
    log.info("database", {{"url", url}, {"dir", db_dir.string()}, {"started", db_started}});
    return {};
  }

  proto::Status start() {
    if (started) return make_error(ErrorCode::Conflict, "the launcher is already started");
    std::error_code ec;
    fs::create_directories(opt.run_dir, ec);
    if (ec) return make_error(ErrorCode::Unavailable, "cannot create the run directory " + opt.run_dir.string());
    opt.run_dir = fs::absolute(opt.run_dir).lexically_normal();
    if (auto running = read_state(opt.run_dir); running.ok())
      return make_error(ErrorCode::Conflict, "a stack is already up in " + opt.run_dir.string() + " (launcher pid " +
                                                 std::to_string(running.value().launcher_pid) +
                                                 "): stop it first (Ctrl-C there, or `actionpool down`)");
    auto r = resolve_robot_config(opt.robot_file, opt.run_dir, opt.transport);
    if (!r.ok()) return r.error();
    robot = std::move(r.value());
    start_wall = runtime::Clock::wall_now();

    state.launcher_pid = ::getpid();
    state.robot = robot.config.name;
    state.robot_file = robot.original.string();
    state.resolved_file = robot.file.string();
    state.run_dir = opt.run_dir.string();
    state.transport = opt.transport == Transport::tcp ? "tcp" : "ipc";
    state.epoch = loop.clock().epoch();
    state.time_scale = loop.clock().time_scale();
    // Every child reads the same robot clock.
    for (const auto& [k, v] : loop.clock().environment()) ::setenv(k.c_str(), v.c_str(), 1);

    char scale[32];
    std::snprintf(scale, sizeof scale, "%g", state.time_scale);
    line("robot       " + state.robot + " (" + state.robot_file + "), time scale " + scale);
    line("run dir     " + state.run_dir + " (state.json, robot.xml, <service>.log, token)");
    if (auto db = start_database(); !db.ok()) return db;

    std::vector<std::string> missing;
    auto specs = services_of(robot.config, opt.bin_dir, &missing);
    if (!opt.only.empty()) {
      auto unwanted = [&](const std::string& node) { return std::find(opt.only.begin(), opt.only.end(), node) == opt.only.end(); };
      std::erase_if(specs, [&](const ServiceSpec& s) { return unwanted(s.node); });
      std::erase_if(missing, [&](const std::string& m) { return unwanted(m.substr(0, m.find(' '))); });
    }
    for (const auto& m : missing) {
      line("skipped     " + m);
      log.warn("service.missing", {{"what", m}});
    }
    if (specs.empty()) return make_error(ErrorCode::NotFound, "no service executable found in " + opt.bin_dir.string());

    liveness = std::make_unique<runtime::Liveness>(loop);
    liveness->on_change([this](const runtime::PeerStatus& p) { on_liveness(p); });
    for (auto& s : specs) {
      auto c = std::make_unique<Child>();
      c->spec = s;
      const auto& ep = robot.nodes.at(s.node);
      state.services.push_back({s.node, s.executable.string(), 0, ep.requests, ep.events, "starting", 0, ""});
      children.push_back(std::move(c));
    }
    started = true;
    for (auto& c : children) spawn(*c);
    save();
    reap_timer = after_wall(0.05, [this] { reap(); });
    return {};
  }

  void spawn(Child& c) {
    c.restart_timer = 0;
    int pipe_fds[2];
    if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
      log.error("service.spawn_failed", {{"node", c.spec.node}, {"error", "pipe2"}});
      return;
    }
    const fs::path log_file = opt.run_dir / (c.spec.node + ".log");
    const int log_fd = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    std::vector<std::string> args{c.spec.executable.string(), "--robot", robot.file.string()};
    args.insert(args.end(), c.spec.args.begin(), c.spec.args.end());
    // The gateway's bearer token lives in the run dir (0600, made by the gateway on first start),
    // so every mutation over REST needs it and a restarted gateway keeps the same one.
    if (c.spec.node == "gateway") {
      args.push_back("--token-file");
      args.push_back((opt.run_dir / "token").string());
    }
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid == 0) {
      // Only async-signal-safe calls from here to exec.
      ::setpgid(0, 0);  // its own group: a Ctrl-C reaches the launcher, which stops it in order
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(1);
      ::dup2(pipe_fds[1], STDOUT_FILENO);
      if (log_fd >= 0) ::dup2(log_fd, STDERR_FILENO);
      sigset_t none;
      sigemptyset(&none);
      ::sigprocmask(SIG_SETMASK, &none, nullptr);
      ::signal(SIGPIPE, SIG_DFL);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(pipe_fds[1]);
    if (log_fd >= 0) ::close(log_fd);
    if (pid < 0) {
      ::close(pipe_fds[0]);
      log.error("service.spawn_failed", {{"node", c.spec.node}, {"error", std::strerror(errno)}});
      schedule_restart(c, "fork failed");
      return;
    }
    ::setpgid(pid, pid);
    c.pid = pid;
    c.started = runtime::Clock::wall_now();
    c.ready = c.up = false;
    c.buffer.clear();
    c.out_fd = pipe_fds[0];
    ::fcntl(c.out_fd, F_SETFL, O_NONBLOCK);
    c.watch = loop.watch_fd(c.out_fd, [this, &c] { on_output(c); });
    c.watching = true;
    auto& s = state_of(c);
    s.pid = pid;
    s.state = "starting";
    log.info("service.start", {{"node", c.spec.node}, {"pid", pid}, {"executable", c.spec.executable.string()},
                               {"log", log_file.string()}});
    const std::string node = c.spec.node;
    c.ready_timer = after_wall(opt.ready_timeout, [this, &c, pid] {
      c.ready_timer = 0;
      if (c.pid != pid || c.up || stopping) return;
      log.error("service.not_ready", {{"node", c.spec.node}, {"pid", pid}, {"seconds", opt.ready_timeout},
                                      {"ready_line", c.ready}});
      line(c.spec.node + ": " + (c.ready ? "no heartbeat" : "no ready line") + " within " + fmt_seconds(opt.ready_timeout) +
           ", killing it (see " + (opt.run_dir / (c.spec.node + ".log")).string() + ")");
      ::kill(-pid, SIGKILL);
    });
  }

  void close_output(Child& c) {
    if (c.watching) loop.unwatch(c.watch);
    c.watching = false;
    if (c.out_fd >= 0) ::close(c.out_fd);
    c.out_fd = -1;
  }

  void on_output(Child& c) {
    char buf[4096];
    for (;;) {
      const ssize_t n = ::read(c.out_fd, buf, sizeof buf);
      if (n > 0) {
        c.buffer.append(buf, static_cast<std::size_t>(n));
        continue;
      }
      if (n < 0 && (errno == EAGAIN || errno == EINTR)) break;
      close_output(c);  // its end: the reaper sees the exit
      break;
    }
    for (auto nl = c.buffer.find('\n'); nl != std::string::npos; nl = c.buffer.find('\n')) {
      const std::string text = c.buffer.substr(0, nl);
      c.buffer.erase(0, nl + 1);
      if (text.rfind("ready ", 0) == 0 && !c.ready) on_ready(c, text);
      else log.info("service.stdout", {{"node", c.spec.node}, {"line", text}});
    }
  }

  void on_ready(Child& c, const std::string& text) {
    c.ready = true;
    log.info("service.ready", {{"node", c.spec.node}, {"pid", c.pid}, {"line", text}});
    const auto& ep = robot.nodes.at(c.spec.node);
    if (ep.events.empty() || ep.events.rfind("http", 0) == 0) return mark_up(c);
    if (!c.liveness_watched) {
      liveness->watch(ep.events, c.spec.node);
      c.liveness_watched = true;
    }
    if (auto p = liveness->peer(c.spec.node); p && p->alive && p->pid == c.pid) mark_up(c);
  }

  void on_liveness(const runtime::PeerStatus& p) {
    Child* c = child(p.node);
    if (!c || stopping) return;
    if (p.alive && c->ready && !c->up && p.pid == c->pid) return mark_up(*c);
    if (!p.alive && c->up && p.pid == c->pid && !p.stopped) {
      auto& s = state_of(*c);
      s.state = "silent";
      save();
      log.warn("service.silent", {{"node", c->spec.node}, {"pid", c->pid}});
      line(c->spec.node + ": no heartbeat (pid " + std::to_string(c->pid) + " still running)");
    } else if (p.alive && c->up && p.pid == c->pid && state_of(*c).state == "silent") {
      state_of(*c).state = "up";
      save();
      line(c->spec.node + ": heartbeats again");
    }
  }

  void mark_up(Child& c) {
    c.up = true;
    if (c.ready_timer) loop.cancel(c.ready_timer);
    c.ready_timer = 0;
    auto& s = state_of(c);
    s.state = "up";
    save();
    char text[512];
    std::snprintf(text, sizeof text, "%-11s up  pid %-7d %s%s", c.spec.node.c_str(), static_cast<int>(c.pid),
                  s.requests.c_str(), s.restarts ? (" (restart " + std::to_string(s.restarts) + ")").c_str() : "");
    line(text);
    log.info("service.up", {{"node", c.spec.node}, {"pid", c.pid}, {"restarts", s.restarts},
                            {"seconds", runtime::Clock::wall_now() - c.started}});
    if (!announced_all_up && std::all_of(children.begin(), children.end(), [](const auto& x) { return x->up; })) {
      announced_all_up = true;
      line("all " + std::to_string(children.size()) + " services up in " +
           fmt_seconds(runtime::Clock::wall_now() - start_wall) + "; Ctrl-C stops them");
      log.info("stack.up", {{"services", children.size()}});
      start_tasks();
    }
  }

  // The --task Tasks, each sent once to its pool; then the hints.
  void start_tasks() {
    auto pending = std::make_shared<std::size_t>(opt.tasks.size());
    auto finish = [this, pending] {
      if (*pending > 0 && --*pending > 0) return;
      for (const auto& h : opt.hints) line(h);
    };
    if (opt.tasks.empty()) return finish();
    for (const auto& spec : opt.tasks) {
      const auto at = spec.find('@');
      const std::string name = spec.substr(0, at), pool = at == std::string::npos ? "base" : spec.substr(at + 1);
      auto ep = robot.nodes.find(pool_node(pool));
      if (ep == robot.nodes.end()) {
        line("task        " + name + ": the robot has no pool '" + pool + "'");
        finish();
        continue;
      }
      runtime::ClientOptions co;
      co.name = "launcher";
      co.endpoint = ep->second.requests;
      co.timeout = 5;
      co.retries = 2;
      auto& client = task_clients.emplace_back(std::make_unique<runtime::Client>(loop, co));
      proto::wire::pool::AddTask req;
      req.name = name;
      client->call(req, [this, name, pool, finish](proto::Result<proto::wire::TaskRef> r) {
        if (r.ok()) {
          line("task        started Task " + std::to_string(r.value().task) + " (" + name + ") in pool " + pool);
          log.info("task.started", {{"task", r.value().task}, {"name", name}, {"pool", pool}});
        } else {
          line("task        " + name + " in pool " + pool + " refused: " + r.error().message);
          log.error("task.refused", {{"name", name}, {"pool", pool}, {"error", r.error().message}});
        }
        finish();
      });
    }
  }

  void reap() {
    reap_timer = 0;
    if (stopping) return;
    for (auto& c : children) {
      if (c->pid <= 0) continue;
      int st = 0;
      if (::waitpid(c->pid, &st, WNOHANG) == c->pid) on_exit(*c, st);
    }
    reap_timer = after_wall(0.05, [this] { reap(); });
  }

  void on_exit(Child& c, int st) {
    const pid_t pid = c.pid;
    ::kill(-pid, SIGKILL);  // anything it left in its group
    if (c.out_fd >= 0) on_output(c);
    close_output(c);
    if (c.ready_timer) loop.cancel(c.ready_timer);
    c.ready_timer = 0;
    c.pid = 0;
    c.up = c.ready = false;
    const std::string why = describe_exit(st);
    auto& s = state_of(c);
    s.pid = 0;
    s.last_exit = why;
    const double ran = runtime::Clock::wall_now() - c.started;
    log.warn("service.exited", {{"node", c.spec.node}, {"pid", pid}, {"why", why}, {"ran_s", ran}});
    if (ran >= opt.stable_after) c.crashes = 0;
    schedule_restart(c, why + " after " + fmt_seconds(ran));
  }

  void schedule_restart(Child& c, const std::string& why) {
    ++c.crashes;
    const double delay = std::min(opt.backoff_max, opt.backoff_initial * std::pow(2.0, c.crashes - 1));
    auto& s = state_of(c);
    ++s.restarts;
    s.state = "restarting";
    save();
    line(c.spec.node + ": " + why + "; restart " + std::to_string(s.restarts) + " in " + fmt_seconds(delay));
    log.warn("service.restart_scheduled", {{"node", c.spec.node}, {"why", why}, {"delay_s", delay},
                                           {"restart", s.restarts}, {"consecutive", c.crashes}});
    c.restart_timer = after_wall(delay, [this, &c] {
      if (!stopping) spawn(c);
    });
  }

  void shutdown() {
    if (shut_down || !started) return;
    shut_down = true;
    stopping = true;
    const double t0 = runtime::Clock::wall_now();
    if (reap_timer) loop.cancel(reap_timer);
    for (auto& c : children) {
      if (c->restart_timer) loop.cancel(c->restart_timer);
      if (c->ready_timer) loop.cancel(c->ready_timer);
      if (c->pid > 0) ::kill(-c->pid, SIGTERM);
    }
    // Last started first would be kinder to dependencies, but every service must survive its
    // peers going away (timeouts, never hangs), so all at once keeps the bound.
    const double deadline = t0 + opt.stop_timeout;
    int killed = 0;
    for (;;) {
      bool left = false;
      for (auto& c : children) {
        if (c->pid <= 0) continue;
        int st = 0;
        if (::waitpid(c->pid, &st, WNOHANG) == c->pid) {
          log.info("service.stopped", {{"node", c->spec.node}, {"pid", c->pid}, {"why", describe_exit(st)}});
          ::kill(-c->pid, SIGKILL);
          state_of(*c).state = "stopped";
          c->pid = 0;
        } else {
          left = true;
        }
      }
      if (!left) break;
      if (runtime::Clock::wall_now() >= deadline) {
        for (auto& c : children) {
          if (c->pid <= 0) continue;
          log.warn("service.killed", {{"node", c->spec.node}, {"pid", c->pid}, {"after_s", opt.stop_timeout}});
          line(c->spec.node + ": did not stop within " + fmt_seconds(opt.stop_timeout) + ", killed");
          ::kill(-c->pid, SIGKILL);
          int st = 0;
          ::waitpid(c->pid, &st, 0);
          state_of(*c).state = "stopped";
          c->pid = 0;
          ++killed;
        }
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    for (auto& c : children) close_output(*c);
    task_clients.clear();
    liveness.reset();
    std::error_code ec;
    fs::remove(state_file(opt.run_dir), ec);
    const double took = runtime::Clock::wall_now() - t0;
    log.info("stack.stopped", {{"seconds", took}, {"killed", killed}});
    line("stopped " + std::to_string(children.size()) + " services in " + fmt_seconds(took) +
         (killed ? " (" + std::to_string(killed) + " killed)" : std::string()));
    if (db_started) {
      // Its fast shutdown is asked for now; the launcher does not wait for the server to finish
      // (pg_ctl's wait alone can take seconds on a loaded machine).
      const std::string script = quote((opt.source_dir / "db" / "cluster.sh").string());
      (void)shell("setsid bash " + script + " stop " + quote(db_dir.string()) + " >/dev/null 2>&1 &");
      line("database    stopping (" + db_dir.string() + ")");
      log.info("database.stopping", {{"dir", db_dir.string()}});
    }
  }
};

Launcher::Launcher(runtime::Loop& loop, LaunchOptions options, std::ostream& out)
    : impl_(std::make_unique<Impl>(loop, std::move(options), out)) {}
Launcher::~Launcher() { impl_->shutdown(); }
proto::Status Launcher::start() { return impl_->start(); }
void Launcher::shutdown() { impl_->shutdown(); }
const StackState& Launcher::state() const { return impl_->state; }
bool Launcher::all_up() const {
  return std::all_of(impl_->children.begin(), impl_->children.end(), [](const auto& c) { return c->up; });
}

int run_up(const LaunchOptions& options, std::ostream& out, std::ostream& err) {
  auto cfg = proto::load_robot_config(options.robot_file);
  if (!cfg) {
    err << cfg.diagnostics.str();
    return 1;
  }
  const double scale = options.time_scale.value_or(cfg.value->time_scale);
  runtime::Loop loop(runtime::Clock(runtime::Clock::wall_now(), scale));
  Launcher launcher(loop, options, out);
  loop.stop_on_signals([&](int sig) { out << "stopping (signal " << sig << ")" << std::endl; });
  if (auto s = launcher.start(); !s.ok()) {
    err << "actionpool up: " << s.error().message << "\n";
    launcher.shutdown();
    return s.error().code == ErrorCode::Conflict ? 1 : 1;
  }
  loop.run();
  launcher.shutdown();
  return 0;
}

}  // namespace actionpool::launcher
