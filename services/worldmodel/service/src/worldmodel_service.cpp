#include "actionpool/worldmodel/service.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#include "actionpool/perception/worldmodel_sink.hpp"
#include "actionpool/worldmodel/change_feed.hpp"
#include "actionpool/worldmodel/world_model.hpp"
#include "actionpool/worldmodel/x3d.hpp"
#include "records.hpp"

namespace actionpool::worldmodel {

namespace wm = proto::wire::wm;
using service::from_record;
using service::to_record;

namespace {

constexpr std::string_view kSource = "worldmodel service";

proto::Error named(proto::Error e) {
  if (e.source.empty()) e.source = std::string(kSource);
  return e;
}

PictureSide side_of(const std::string& side) { return side == "back" ? PictureSide::Back : PictureSide::Front; }

bool matches(const Object& o, const wm::List& q) {
  if (q.cls && o.cls != *q.cls) return false;
  if (q.name && o.name != *q.name) return false;
  if (q.parent && o.node != *q.parent) return false;
  return o.id != kWorldId;
}

}  // namespace

struct WorldModelService::Impl : std::enable_shared_from_this<Impl> {
  runtime::Node& node;
  ServiceOptions options;
  WorldModel model;
  perception::WorldModelSink batch_sink;    // wm.observe, durable = false
  perception::WorldModelSink durable_sink;  // wm.observe, durable = true
  std::uint64_t published = 0;
  const Object* just_written = nullptr;  // during publish_changes after a write: no second read of it
  std::atomic<bool> stop{false};
  std::atomic<bool> wake_posted{false};
  std::thread feed_thread;

  Impl(runtime::Node& n, ServiceOptions o, WorldModel m)
      : node(n),
        options(std::move(o)),
        model(std::move(m)),
        batch_sink(model, {.durable = false, .jpeg_quality = 90}),
        durable_sink(model, {.durable = true, .jpeg_quality = 90}) {}

  ~Impl() {
    stop = true;
    if (feed_thread.joinable()) feed_thread.join();
  }

  // ---- change events ------------------------------------------------------------------------
  void publish_change(const Change& c) {
    if (c.seq != static_cast<std::int64_t>(node.sequence(wm::kStream)) + 1)
      node.set_sequence(wm::kStream, static_cast<std::uint64_t>(c.seq - 1));  // pruned: subscribers see the gap
    wm::ObjectChange body{c.object, c.version, std::nullopt};
    if (c.kind != ChangeKind::Deleted) {
      if (just_written && just_written->id == c.object && just_written->version == c.version) body.object = to_record(*just_written);
      else if (auto o = model.get(c.object); o.ok()) body.object = to_record(o.value());
    }
    switch (c.kind) {
      case ChangeKind::Created: node.publish(wm::kStream, wm::Created{body}); break;
      case ChangeKind::Updated: node.publish(wm::kStream, wm::Updated{body}); break;
      case ChangeKind::Deleted: node.publish(wm::kStream, wm::Deleted{body}); break;
    }
    published = static_cast<std::uint64_t>(c.seq);
  }

  void publish_changes() {
    ACTIONPOOL_ASSERT_ON_LOOP(node.loop());
    for (;;) {
      auto changes = model.changes_since(static_cast<std::int64_t>(published), 1000);
      if (!changes.ok()) {
        if (changes.error().code == proto::ErrorCode::Conflict) {
          // Fell behind the kept change records: continue from now; subscribers re-snapshot.
          if (auto seq = model.sequence(); seq.ok()) {
            node.log().warn("changes_pruned", {{"from", published}, {"to", seq.value()}});
            published = static_cast<std::uint64_t>(seq.value());
            node.set_sequence(wm::kStream, published);
            node.heartbeat();
          }
        } else {
          node.log().error("change_read_failed", {{"message", changes.error().message}});
        }
        return;
      }
      for (const auto& c : changes.value()) publish_change(c);
      if (changes.value().size() < 1000) return;
    }
  }

  void wake() {
    if (wake_posted.exchange(true)) return;
    std::weak_ptr<Impl> weak = weak_from_this();
    node.loop().post([weak] {
      if (auto self = weak.lock()) {
        self->wake_posted = false;
        self->publish_changes();
      }
    });
  }

  void follow_feed(std::int64_t after) {
    while (!stop) {
      auto feed = ChangeFeed::open(options.database_url, after);
      if (!feed.ok()) {
        node.log().warn("change_feed_unavailable", {{"message", feed.error().message}});
        for (int i = 0; i < 10 && !stop; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
        continue;
      }
      while (!stop) {
        auto next = feed->next(std::chrono::milliseconds(100));
        if (!next.ok()) {
          node.log().warn("change_feed_failed", {{"message", next.error().message}});
          after = feed->last_seq();
          break;
        }
        if (!next.value().empty()) wake();
      }
    }
  }

  // ---- handlers -----------------------------------------------------------------------------
  template <class T>
  proto::Result<T> wrote(proto::Result<T> r, const Object* written = nullptr) {
    just_written = written;
    publish_changes();  // the write's events leave before its acknowledgement
    just_written = nullptr;
    return r;
  }

  void register_handlers() {
    node.handle<wm::Get>([this](const wm::Get& q, runtime::RequestContext&) -> proto::Result<wm::ObjectRecord> {
      auto o = model.get(q.id);
      if (!o.ok()) return named(o.error());
      return to_record(o.value());
    });

    node.handle<wm::List>([this](const wm::List& q, runtime::RequestContext&) -> proto::Result<wm::Objects> {
      proto::Result<std::vector<Object>> found = std::vector<Object>{};
      if (q.name) found = model.by_name(*q.name);
      else if (q.cls) found = model.by_class(*q.cls);
      else if (q.parent) found = model.children(*q.parent);
      else if (auto snap = model.snapshot(); snap.ok()) found = std::move(snap.value().objects);
      else found = snap.error();
      if (!found.ok()) return named(found.error());
      wm::Objects out;
      for (const auto& o : found.value())
        if (matches(o, q)) out.objects.push_back(to_record(o));
      return out;
    });

    node.handle<wm::Near>([this](const wm::Near& q, runtime::RequestContext&) -> proto::Result<wm::Objects> {
      auto found = model.near({q.point.x, q.point.y, q.point.z}, q.radius, q.cls.value_or(""));
      if (!found.ok()) return named(found.error());
      wm::Objects out;
      for (const auto& o : found.value()) out.objects.push_back(to_record(o));
      return out;
    });

    node.handle<wm::Create>([this](const wm::Create& q, runtime::RequestContext&) -> proto::Result<wm::ObjectRecord> {
      auto o = model.create(from_record(q.object));
      if (!o.ok()) return named(o.error());
      return wrote<wm::ObjectRecord>(to_record(o.value()), &o.value());
    });

    node.handle<wm::Update>([this](const wm::Update& q, runtime::RequestContext&) -> proto::Result<wm::ObjectRecord> {
      if (q.version) {
        // The service is the world model's one writer over the wire, and this runs on its loop:
        // nothing of ours writes between this check and the update below.
        auto current = model.get(q.object.id);
        if (!current.ok()) return named(current.error());
        if (current->version != *q.version)
          return proto::make_error(proto::ErrorCode::Conflict,
                                   "object " + std::to_string(q.object.id) + " is at version " +
                                       std::to_string(current->version) + ", not " + std::to_string(*q.version),
                                   std::string(kSource));
      }
      auto o = model.update(q.object.id, [&](Object& stored) { service::assign(stored, q.object); });
      if (!o.ok()) return wrote<wm::ObjectRecord>(named(o.error()));
      return wrote<wm::ObjectRecord>(to_record(o.value()), &o.value());
    });

    node.handle<wm::Delete>([this](const wm::Delete& q, runtime::RequestContext&) -> proto::Result<proto::wire::Empty> {
      auto s = model.remove(q.id, q.subtree ? RemoveMode::Subtree : RemoveMode::Refuse);
      if (!s.ok()) return named(s.error());
      return wrote<proto::wire::Empty>(proto::wire::Empty{});
    });

    node.handle<wm::Reparent>([this](const wm::Reparent& q, runtime::RequestContext&) -> proto::Result<wm::ObjectRecord> {
      auto o = model.reparent(q.id, q.parent, q.keep_world_pose);
      if (!o.ok()) return named(o.error());
      return wrote<wm::ObjectRecord>(to_record(o.value()), &o.value());
    });

    node.handle<wm::SetPicture>([this](const wm::SetPicture& q, runtime::RequestContext& ctx)
                                    -> proto::Result<proto::wire::Empty> {
      auto s = model.set_picture(q.id, side_of(q.side), ctx.frames.at(0));
      if (!s.ok()) return named(s.error());
      return wrote<proto::wire::Empty>(proto::wire::Empty{});
    });

    node.handle<wm::GetPicture>([this](const wm::GetPicture& q, runtime::RequestContext& ctx)
                                    -> proto::Result<wm::PictureInfo> {
      auto p = model.picture(q.id, side_of(q.side));
      if (!p.ok()) return named(p.error());
      wm::PictureInfo info{p->format == PictureFormat::Png ? "png" : "jpeg", p->bytes.size()};
      ctx.reply_frames.push_back(std::move(p.value().bytes));
      return info;
    });

    node.handle<wm::X3d>([this](const wm::X3d& q, runtime::RequestContext& ctx) -> proto::Result<wm::X3dInfo> {
      auto snap = model.snapshot(q.textures);
      if (!snap.ok()) return named(snap.error());
      X3dOptions opts;
      opts.textures = q.textures ? X3dOptions::Textures::DataUri : X3dOptions::Textures::None;
      X3dDocument doc = to_x3d(snap.value(), opts);
      wm::X3dInfo info{static_cast<std::uint64_t>(snap->seq), doc.xml.size()};
      ctx.reply_frames.emplace_back(doc.xml.begin(), doc.xml.end());
      return info;
    });

    node.handle<wm::Observe>([this](const wm::Observe& q, runtime::RequestContext&) -> proto::Result<wm::Observe::Reply> {
      perception::WorldModelSink& sink = q.durable ? durable_sink : batch_sink;
      wm::Observe::Reply reply;
      for (const auto& w : q.observations) {
        auto r = sink.observe(service::to_observation(w));
        if (r.ok()) reply.results.push_back({r.value(), std::nullopt});
        else reply.results.push_back({std::nullopt, proto::wire::ErrorInfo::from(named(r.error()))});
      }
      auto flushed = sink.flush();
      publish_changes();
      if (!flushed.ok()) return named(flushed.error());
      return reply;
    });

    node.handle<wm::State>([this](const wm::State&, runtime::RequestContext&) -> proto::Result<wm::WorldState> {
      auto snap = model.snapshot(false);
      if (!snap.ok()) return named(snap.error());
      wm::WorldState state;
      // The library's change sequence, not the node's: events up to it are in the snapshot.
      state.position = {std::string(wm::kStream), static_cast<std::uint64_t>(snap->seq), node.incarnation()};
      state.objects.reserve(snap->objects.size());
      for (const auto& o : snap->objects) state.objects.push_back(to_record(o));
      return state;
    });
  }
};

proto::Result<std::unique_ptr<WorldModelService>> WorldModelService::create(runtime::Node& node, ServiceOptions options) {
  WorldModel::Options wm_options;
  runtime::Loop* loop = &node.loop();
  wm_options.clock = [loop] { return loop->now(); };
  wm_options.migrate = options.migrate;
  auto model = WorldModel::open(options.database_url, wm_options);
  if (!model.ok()) return named(model.error());
  auto seq = model->sequence();
  if (!seq.ok()) return named(seq.error());
  auto impl = std::make_shared<Impl>(node, std::move(options), std::move(model.value()));
  impl->published = static_cast<std::uint64_t>(seq.value());
  node.set_sequence(wm::kStream, impl->published);
  impl->register_handlers();
  if (impl->options.change_feed) {
    const std::int64_t after = seq.value();
    Impl* raw = impl.get();
    impl->feed_thread = std::thread([raw, after] { raw->follow_feed(after); });
  }
  node.log().info("worldmodel_started", {{"seq", impl->published}});
  return std::unique_ptr<WorldModelService>(new WorldModelService(std::move(impl)));
}

WorldModelService::WorldModelService(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
WorldModelService::~WorldModelService() = default;

void WorldModelService::publish_changes() { impl_->publish_changes(); }
std::uint64_t WorldModelService::published() const { return impl_->published; }

}  // namespace actionpool::worldmodel
