#include "actionpool/perception/service.hpp"

#include <cstring>

#include "actionpool/perception/attention_controller.hpp"
#include "actionpool/perception/human_detector.hpp"
#include "actionpool/perception/object_search_agent.hpp"
#include "actionpool/perception/pose_forwarder.hpp"
#include "actionpool/proto/wire/hal.hpp"
#include "actionpool/proto/wire/worldmodel.hpp"
#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/service_args.hpp"
#include "actionpool/runtime/subscription.hpp"

namespace actionpool::perception {

namespace pw = proto::wire::perception;
namespace hw = proto::wire::hal;
namespace wmw = proto::wire::wm;
using proto::wire::Empty;

namespace {

constexpr std::string_view kSource = "perception";

hal::Pose2 pose2(const proto::wire::Pose2D& p) { return {p.x, p.y, p.theta}; }

wmw::Observation to_wire(const ObjectObservation& o) {
  wmw::Observation w;
  w.object = o.object_id;
  w.track = o.track_key;
  w.cls = o.cls;
  w.name = o.name;
  w.source = o.source;
  w.stamp = o.stamp;
  w.x = o.x;
  w.y = o.y;
  w.z = o.z;
  w.yaw = o.yaw;
  w.covariance = o.covariance;
  if (o.has_velocity) w.velocity = std::array<double, 3>{o.vx, o.vy, o.omega};
  w.detected = o.evidence == Evidence::Detected;
  w.existence = std::clamp(o.existence, 0.0, 1.0);
  w.p_detect = o.p_detect;
  w.p_false_alarm = o.p_false_alarm;
  w.track_ended = o.track_ended;
  w.filtered = o.filtered;
  return w;
}

pw::AgentStatus to_wire(const AgentStatus& s) {
  pw::AgentStatus w;
  w.name = s.name;
  w.state = std::string(to_string(s.state));
  for (const auto& [who, n] : s.demands) w.demands[who] = n;
  w.steps = s.steps;
  w.period = s.period;
  if (s.last_error) w.last_error = proto::wire::ErrorInfo::from(*s.last_error);
  w.reason = s.reason;
  return w;
}

// The latest value of one hal sensor stream, as the hal sensor interface the agents read.
class StreamedSensors final : public hal::Localization, public hal::Laser, public hal::Camera, public runtime::Replica {
 public:
  explicit StreamedSensors(const runtime::Log& log) : log_(log) {}
  hal::PoseEstimate pose() const override { return pose_; }
  hal::LaserScan scan() const override { return scan_; }
  hal::Image capture() override { return image_; }

  proto::Status load(const proto::wire::Json&) override { return {}; }  // latest-value streams: no snapshots
  void apply(const runtime::ReceivedEvent& e) override {
    const auto& type = e.event.type;
    if (type == hw::PoseEstimate::kType) {
      auto p = proto::wire::decode<hw::PoseEstimate>(e.event.body, "/body");
      if (!p.ok()) return bad(type, p.error());
      pose_ = {p->stamp, pose2(p->pose), p->covariance, pose2(p->velocity)};
    } else if (type == hw::LaserScan::kType) {
      auto s = proto::wire::decode<hw::LaserScan>(e.event.body, "/body");
      if (!s.ok()) return bad(type, s.error());
      if (e.frames.size() != 1 || e.frames[0].size() != s->count * sizeof(float))
        return bad(type, proto::make_error(proto::ErrorCode::InvalidArgument, "ranges frame does not hold count floats"));
      hal::LaserScan scan{s->stamp, s->angle_min, s->angle_increment, s->range_min, s->range_max, {},
                          pose2(s->sensor_in_robot), pose2(s->robot_pose)};
      scan.ranges.resize(s->count);
      std::memcpy(scan.ranges.data(), e.frames[0].data(), e.frames[0].size());
      scan_ = std::move(scan);
    } else if (type == hw::ImageInfo::kType) {
      auto i = proto::wire::decode<hw::ImageInfo>(e.event.body, "/body");
      if (!i.ok()) return bad(type, i.error());
      if (e.frames.size() != 1 || e.frames[0].size() != static_cast<std::size_t>(i->width * i->height * 3))
        return bad(type, proto::make_error(proto::ErrorCode::InvalidArgument, "image frame is not width x height x 3 bytes"));
      image_ = hal::Image{i->stamp, static_cast<int>(i->width), static_cast<int>(i->height), e.frames[0], i->pan, i->tilt,
                          i->zoom, i->hfov, i->camera_height, pose2(i->robot_pose), pose2(i->ptu_in_robot)};
    }
  }

 private:
  void bad(const std::string& type, const proto::Error& e) const {
    log_.warn("bad_sensor_event", {{"type", type}, {"message", e.message}});
  }
  const runtime::Log& log_;
  hal::PoseEstimate pose_;
  hal::LaserScan scan_;
  hal::Image image_;
};

}  // namespace

// Observations go to the worldmodel service as one wm.observe batch per flush (sensor frame).
// The world model answers with the objects; an agent only learns of failures at its next flush.
class RemoteSink final : public ObservationSink {
 public:
  RemoteSink(runtime::Client* client, runtime::Node& node) : client_(client), node_(node) {}
  ObserveResult observe(const ObjectObservation& obs) override {
    if (!obs.object_id && obs.track_key.empty())
      return proto::make_error(proto::ErrorCode::InvalidArgument, "observation has neither object_id nor track_key",
                               std::string(kSource));
    batch_.observations.push_back(to_wire(obs));
    return obs.object_id.value_or(0);
  }
  proto::Status store_texture(const TextureObservation& tex) override {
    return proto::make_error(proto::ErrorCode::Unavailable,
                             "texture for object " + std::to_string(tex.object_id) + ": pictures are not sent over the wire yet",
                             std::string(kSource));
  }
  proto::Status flush() override {
    if (batch_.observations.empty()) return take_error();
    if (!client_) {
      batch_.observations.clear();
      return proto::make_error(proto::ErrorCode::Unavailable, "the robot config names no worldmodel service",
                               std::string(kSource));
    }
    ++batches_;
    client_->call<wmw::Observe>(std::move(batch_), [this, alive = alive_](proto::Result<wmw::Observe::Reply> r) {
      if (!*alive) return;
      if (!r.ok()) {
        error_ = r.error();
      } else {
        for (const auto& res : r->results)
          if (res.error) {
            error_ = res.error->to_error();
            break;
          }
      }
      if (error_) node_.log().warn("observe_failed", {{"message", error_->message}});
    });
    batch_ = {};
    return take_error();
  }
  ~RemoteSink() override { *alive_ = false; }
  std::uint64_t batches() const { return batches_; }

 private:
  proto::Status take_error() {
    if (!error_) return {};
    proto::Error e = *error_;
    error_.reset();
    return e;
  }
  runtime::Client* client_;
  runtime::Node& node_;
  wmw::Observe batch_;
  std::optional<proto::Error> error_;
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);
  std::uint64_t batches_ = 0;
};

struct PerceptionService::Impl {
  runtime::Node& node;
  runtime::Loop& loop;
  ServiceOptions options;
  std::shared_ptr<bool> alive = std::make_shared<bool>(true);
  StreamedSensors sensors;
  std::unique_ptr<runtime::Client> worldmodel, hal;
  RemoteSink sink;
  PoseForwarder pose_forwarder;
  LaserHumanDetector human_detector;
  ObjectSearchAgent object_search;
  AttentionController attention;
  std::vector<std::unique_ptr<runtime::Subscription>> streams;
  std::map<std::string, std::pair<std::uint64_t, std::string>> seen_errors;  // agent -> (steps, message)
  bool camera_on = false;
  std::optional<hal::EventLoop::TimerId> error_timer;

  static std::unique_ptr<runtime::Client> client(runtime::Loop& loop, const ServiceOptions& o, std::string_view service) {
    auto ep = runtime::service_endpoint(o.robot, service);
    if (!ep.ok()) return nullptr;
    runtime::ClientOptions c;
    c.name = "perception";
    c.endpoint = ep.value();
    c.timeout = o.call_timeout;
    c.retries = o.call_retries;
    return std::make_unique<runtime::Client>(loop, c);
  }

  Impl(runtime::Node& n, ServiceOptions o)
      : node(n),
        loop(n.loop()),
        options(std::move(o)),
        sensors(n.log()),
        worldmodel(client(loop, options, wmw::kNode)),
        hal(client(loop, options, hw::kNode)),
        sink(worldmodel.get(), n),
        pose_forwarder(sensors, sink),
        human_detector(sensors, sink),
        object_search(sensors, sink, {}),
        attention(loop) {}

  ~Impl() {
    *alive = false;
    if (error_timer) loop.cancel(*error_timer);
  }

  proto::Status start() {
    for (PerceptionAgent* a : std::initializer_list<PerceptionAgent*>{&pose_forwarder, &human_detector, &object_search})
      if (auto s = attention.add(*a); !s.ok()) return s;
    auto hal_events = runtime::service_events(options.robot, hw::kNode);
    if (hal_events.ok()) {
      for (std::string_view stream : {hw::kPoseStream, hw::kLaserStream, hw::kCameraStream}) {
        runtime::SubscriptionOptions s;
        s.name = "perception";
        s.events = hal_events.value();
        s.stream = std::string(stream);
        try {
          streams.push_back(std::make_unique<runtime::Subscription>(loop, s, sensors));
        } catch (const std::invalid_argument& e) {
          return proto::make_error(proto::ErrorCode::InvalidArgument, e.what(), std::string(kSource));
        }
      }
    } else {
      node.log().warn("no_hal", {{"message", hal_events.error().message}});
    }
    register_handlers();
    check_errors();
    return {};
  }

  pw::AgentStatus status_of(std::string_view agent) const { return to_wire(*attention.status(agent)); }

  // Publishes started / stopped for agents whose state `change` changed; streams the camera while
  // the object search runs.
  template <class F>
  proto::Status changing(std::string_view agent, F change) {
    const bool was = attention.running(agent);
    proto::Status s = change();
    if (!s.ok()) return s;
    const bool now = attention.running(agent);
    if (was != now) {
      if (now) node.publish(pw::kStream, pw::AgentStarted{{status_of(agent)}});
      else node.publish(pw::kStream, pw::AgentStopped{{status_of(agent)}});
      node.log().info(now ? "agent_started" : "agent_stopped", {{"agent", agent}, {"reason", status_of(agent).reason}});
    }
    update_camera();
    return {};
  }

  void update_camera() {
    const bool want = attention.running(object_search.name());
    if (want == camera_on || !hal) return;
    camera_on = want;
    hw::StreamCamera req;
    req.who = "perception";
    req.on = want;
    hal->call<hw::StreamCamera>(req, [this, alive = alive, want](proto::Result<Empty> r) {
      if (*alive && !r.ok()) node.log().warn("stream_camera_failed", {{"on", want}, {"message", r.error().message}});
    });
  }

  void check_errors() {
    for (const auto& s : attention.status()) {
      if (!s.last_error) continue;
      auto& seen = seen_errors[s.name];
      if (seen.second == s.last_error->message) continue;
      seen = {s.steps, s.last_error->message};
      node.publish(pw::kStream, pw::AgentFailed{{to_wire(s)}});
    }
    error_timer = loop.call_after(options.error_check_period * loop.clock().time_scale(), [this] { check_errors(); });
  }

  void register_handlers() {
    node.handle<pw::Demand>([this](const pw::Demand& q, runtime::RequestContext&) -> proto::Result<Empty> {
      auto s = changing(q.agent, [&] { return attention.demand(q.agent, q.who); });
      if (!s.ok()) return s.error();
      return Empty{};
    });
    node.handle<pw::Release>([this](const pw::Release& q, runtime::RequestContext&) -> proto::Result<Empty> {
      auto s = changing(q.agent, [&] { return attention.release(q.agent, q.who); });
      if (!s.ok()) return s.error();
      return Empty{};
    });
    node.handle<pw::ReleaseAll>([this](const pw::ReleaseAll& q, runtime::RequestContext&) -> proto::Result<pw::ReleaseAll::Reply> {
      std::vector<std::string> running;
      for (const auto& s : attention.status())
        if (s.state == AgentState::Running) running.push_back(s.name);
      const int n = attention.release_all(q.who);
      for (const auto& a : running)
        if (!attention.running(a)) {
          node.publish(pw::kStream, pw::AgentStopped{{status_of(a)}});
          node.log().info("agent_stopped", {{"agent", a}, {"reason", status_of(a).reason}});
        }
      update_camera();
      return pw::ReleaseAll::Reply{n};
    });
    node.handle<pw::Status>([this](const pw::Status&, runtime::RequestContext&) -> proto::Result<pw::Status::Reply> {
      pw::Status::Reply r;
      for (const auto& s : attention.status()) r.agents.push_back(to_wire(s));
      return r;
    });
    node.handle_snapshot<pw::State>(std::string(pw::kStream),
                                    [this](const pw::State&, runtime::RequestContext&) -> proto::Result<pw::PerceptionState> {
                                      pw::PerceptionState st;
                                      for (const auto& s : attention.status()) st.agents.push_back(to_wire(s));
                                      return st;
                                    });
  }
};

proto::Result<std::unique_ptr<PerceptionService>> PerceptionService::create(runtime::Node& node, ServiceOptions options) {
  auto impl = std::make_unique<Impl>(node, std::move(options));
  if (auto s = impl->start(); !s.ok()) return s.error();
  return std::unique_ptr<PerceptionService>(new PerceptionService(std::move(impl)));
}

PerceptionService::PerceptionService(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PerceptionService::~PerceptionService() = default;

std::vector<pw::AgentStatus> PerceptionService::status() const {
  std::vector<pw::AgentStatus> out;
  for (const auto& s : impl_->attention.status()) out.push_back(to_wire(s));
  return out;
}

}  // namespace actionpool::perception
