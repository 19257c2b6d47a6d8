// The catalog of wire message types, with one hand-written example body each (the schema test
// validates them against the generated schemas and round-trips them through the C++ types).
#include "actionpool/proto/wire/catalog.hpp"

#include <algorithm>

#include "actionpool/proto/wire/common.hpp"
#include "actionpool/proto/wire/hal.hpp"
#include "actionpool/proto/wire/listener.hpp"
#include "actionpool/proto/wire/perception.hpp"
#include "actionpool/proto/wire/pool.hpp"
#include "actionpool/proto/wire/worldmodel.hpp"

namespace actionpool::proto::wire {

namespace {

template <class T>
TypeInfo info(std::string name, Kind kind, std::string schema, std::string summary, std::string example) {
  TypeInfo t;
  t.name = std::move(name);
  t.kind = kind;
  t.schema = std::move(schema);
  t.summary = std::move(summary);
  t.example = std::move(example);
  t.frames = frames_of<T>();
  t.body_schema = [] { return schema_of<T>(); };
  t.roundtrip = [](const Json& j) -> Result<Json> {
    auto v = decode<T>(j, "/body");
    if (!v.ok()) return v.error();
    return encode(*v);
  };
  return t;
}

class Builder {
 public:
  template <RequestMessage T>
  void request(std::string summary, std::string example, std::string reply_example) {
    const std::string name(T::kType);
    TypeInfo req = info<T>(name, Kind::Request, name, std::move(summary), std::move(example));
    req.reply = name + ".reply";
    TypeInfo rep = info<typename T::Reply>(req.reply, Kind::Reply, req.reply, "reply to " + name, std::move(reply_example));
    list_.push_back(std::move(req));
    list_.push_back(std::move(rep));
  }
  template <EventMessage T>
  void event(std::string summary, std::string example) {
    const std::string name(T::kType);
    list_.push_back(info<T>(name, Kind::Event, name, std::move(summary), std::move(example)));
  }
  template <class Body>
  void event_as(std::string name, std::string schema, std::string summary, std::string example) {
    list_.push_back(info<Body>(std::move(name), Kind::Event, std::move(schema), std::move(summary), std::move(example)));
  }
  std::vector<TypeInfo> take() { return std::move(list_); }

 private:
  std::vector<TypeInfo> list_;
};

constexpr const char* kObjectExample = R"({"id":12,"name":"mug","class":"object","node":0,
  "place":{"x":1.5,"y":2.0,"z":0.8,"a":0,"b":0,"g":1.57},
  "place_var":{"x":0.01,"y":0.01,"z":0.01,"a":99.9,"b":99.9,"g":0.2,"xy":0,"xz":0,"yz":0},
  "shape":"cylinder","size":0.1,"size_var":0.01,"shape_ratio":1.2,"shape_ratio_var":0.1,"weight":0.3,"weight_var":0.01,
  "colour":0.6,"colour_var":0.05,"speed":{"x":0,"y":0,"z":0,"g":0},"time":1730000000.5,"associations":["kitchen"],
  "existence":0.95,"version":3,
  "world":{"pose":{"x":1.5,"y":2.0,"z":0.8,"a":0,"b":0,"g":1.57},"position_cov":[0.01,0,0,0,0.01,0,0,0,0.01],
           "var_a":99.9,"var_b":99.9,"var_g":0.2},
  "pic_front":false,"pic_back":false})";

constexpr const char* kTaskInfoExample = R"({"id":3,"name":"textureWall","status":"active","priority":0.6,"focused":true,
  "set":1,"cycles":0,"actions":[7,8],"els":[1],"placeholder":false})";

constexpr const char* kActionInfoExample = R"({"id":7,"task":3,"name":"TakeImage","status":"running","priority":0.6,
  "terms":{"action":7,"task":3,"p":0.6,"t_p":4.0,"v_p":0.5,"t_r":0,"v_r":0,"t_w":0,"v_w":0,"t_ave":5.0,"t":4.7,
           "lambda":1.01,"score":1.01,"running":true,"reachable":true},
  "failures":0,"remote_pool":"","remote":"none"})";

constexpr const char* kElInfoExample = R"({"key":{"pool":"base","task":3,"el":1},"action":7,
  "spec":{"kind":"human_too_close","threshold":1.0,"object":1,"type":"below","rate_hz":10,"description":"human near",
          "responses":[{"command":"addAction","filename":"TrackHuman.xml","pool":"ptu","priority":0.9}]},
  "value":2.4,"armed":true,"evaluations":120,"triggers":0,"demands":["laser_humans"]})";

constexpr const char* kAgentExample = R"({"name":"laser_humans","state":"running","demands":{"EL base/3/1":1},
  "steps":420,"period":0.1,"reason":"running: demanded by EL base/3/1"})";

constexpr const char* kPosition = R"("position":{"stream":"%s","seq":41,"incarnation":"5f3a9c0d2e7b4a11"})";

std::string with_position(std::string_view stream, std::string rest) {
  std::string p = kPosition;
  p.replace(p.find("%s"), 2, stream);
  return "{" + p + "," + rest + "}";
}

std::vector<TypeInfo> build() {
  Builder b;
  const std::string object = kObjectExample;
  const std::string task_info = kTaskInfoExample;
  const std::string action_info = kActionInfoExample;
  const std::string el_info = kElInfoExample;
  const std::string agent = kAgentExample;

  // ---- every node ----
  b.request<Ping>("is the node there: who it is, what it serves, its stream positions", "{}",
                  R"({"node":"pool.base","incarnation":"5f3a9c0d2e7b4a11","pid":4242,"time":125.5,"uptime":30.2,
                      "time_scale":1.0,"requests":"tcp://127.0.0.1:41001","events":"tcp://127.0.0.1:41002",
                      "serves":["node.ping","pool.add_task"],"streams":{"pool.base":41}})");
  b.event<Heartbeat>("liveness, every interval, on topic hb.<node>; stopping on a clean shutdown",
                     R"({"node":"pool.base","incarnation":"5f3a9c0d2e7b4a11","pid":4242,"interval":1.0,"stopping":false,
                         "streams":{"pool.base":41}})");

  // ---- pool ----
  using namespace pool;
  b.request<AddTask>("start a Task from the library (name) or posted XML, with priority, parameters and targets",
                     R"({"name":"textureWall","priority":0.6,"params":{"wall":103,"overlap":0.2,"label":"north"},
                         "targets":[{"id":103,"name":"wall"}]})",
                     R"({"task":3})");
  b.request<AddAction>("add a single Action (in a placeholder Task, or to an existing Task)",
                       R"({"name":"CheckStove.xml","priority":0.2,"params":{}})", R"({"action":9,"task":4})");
  b.request<RemoveTask>("remove a Task: abort its running Action, remove its Actions and ELs", R"({"task":3})", "{}");
  b.request<PauseTask>("pause a Task: its running Action is aborted, its Actions are skipped", R"({"task":3})", "{}");
  b.request<ResumeTask>("resume a paused Task (clears a recoverable error)", R"({"task":3})", "{}");
  b.request<SetPriority>("change a Task's priority", R"({"task":3,"priority":0.9})", "{}");
  b.request<RemoveAction>("remove one Action", R"({"action":7})", "{}");
  b.request<RestartAction>("undo an Action and put it back unchanged", R"({"action":7})", "{}");
  b.request<Pause>("pause the pool: the running aPlan is paused, not aborted", "{}", "{}");
  b.request<Resume>("resume the pool", "{}", "{}");
  b.request<SetPolicy>("switch the selection policy", R"({"policy":"roulette"})", "{}");
  b.request<ListTasks>("the pool's Tasks", "{}", R"({"tasks":[)" + task_info + "]}");
  b.request<GetTask>("one Task", R"({"task":3})", task_info);
  b.request<ListActions>("the pool's Actions with their latest λ terms", "{}", R"({"actions":[)" + action_info + "]}");
  b.request<GetAction>("one Action", R"({"action":7})", action_info);
  b.request<State>("snapshot of the pool (Clone pattern) as of its stream position", "{}",
                   with_position("pool.base", R"("name":"base","paused":false,"policy":"greedy","t_ave":5.0,"running":7,
                       "tasks":[)" + task_info + R"(],"actions":[)" + action_info + R"(],
                       "errors":[{"time":12.0,"task":3,"action":8,"error":{"code":"failed","message":"camera timeout",
                                  "source":"uTask PTU_uTaskTakeImage, node 4","severity":"fatal"}}],
                       "stats":[{"action":"TakeImage.xml","mean":3.8,"var":0.4,"count":5}])"));
  b.request<ApplyResponse>("one command of a triggered EL's response",
                           R"({"response":{"command":"addAction","filename":"TrackHuman.xml","pool":"ptu","priority":0.9},
                               "el":{"task":3,"action":7,"el":1}})",
                           "{}");
  b.request<ElError>("an error an EL reports: recoverable pauses its Task, fatal fails it",
                     R"({"el":{"task":3,"action":7,"el":1},"error":{"code":"failed","message":"no laser data",
                         "source":"EL human_too_close","severity":"recoverable"}})",
                     "{}");
  b.request<RemoteAdd>("run this remote Action here (from its originating pool)",
                       R"({"from_pool":"base","kind":"mutual","origin_task":3,"origin_action":8,
                           "action_xml":"<Action name=\"LookAtWall\" objectID=\"103\"><Plan/></Action>","priority":0.6,
                           "params":{"zoom":2.0}})",
                       R"({"action":21,"task":11})");
  b.request<RemoteRemove>("remove a remote Action sent earlier", R"({"action":21})", "{}");
  b.request<RemoteNotice>("a remote Action's progress, back to its origin",
                          R"({"kind":"completed","from_pool":"ptu","origin_action":8,"remote_action":21})", "{}");
  static constexpr std::array<const char*, 25> kEventExamples{
      R"({"kind":"task_added","time":1.0,"pool":"base","task":3,"action":0,"name":"textureWall","detail":""})",
      R"({"kind":"task_completed","time":90.0,"pool":"base","task":3,"name":"textureWall"})",
      R"({"kind":"task_failed","time":50.0,"pool":"base","task":3,"name":"textureWall",
          "error":{"code":"failed","message":"retry limit reached","source":"pool base","severity":"fatal"}})",
      R"({"kind":"task_removed","time":51.0,"pool":"base","task":3,"name":"textureWall"})",
      R"({"kind":"task_paused","time":20.0,"pool":"base","task":3,"name":"textureWall"})",
      R"({"kind":"task_resumed","time":25.0,"pool":"base","task":3,"name":"textureWall"})",
      R"({"kind":"task_restarted","time":100.0,"pool":"base","task":5,"name":"patrol","detail":"cycle 2"})",
      R"({"kind":"priority_changed","time":30.0,"pool":"base","task":3,"name":"textureWall","detail":"0.9"})",
      R"({"kind":"added","time":1.0,"pool":"base","task":3,"action":7,"name":"GotoShot"})",
      R"({"kind":"selected","time":1.0,"pool":"base","task":3,"action":7,"name":"GotoShot",
          "candidates":[{"action":7,"task":3,"p":0.6,"t_p":4.0,"v_p":0.5,"t_r":2.0,"v_r":0.2,"t_w":0,"v_w":0,"t_ave":5.0,
                         "t":6.84,"lambda":0.85,"score":0.85,"running":false,"reachable":true},
                        {"action":9,"task":4,"p":0.2,"t_p":10.0,"v_p":1.0,"t_r":8.0,"v_r":1.0,"t_w":0,"v_w":0,"t_ave":5.0,
                         "t":19.4,"lambda":0.22,"score":0.22}],"chosen":7})",
      R"({"kind":"reserving","time":1.0,"pool":"base","task":3,"action":7,"name":"GotoShot"})",
      R"({"kind":"reserved","time":3.1,"pool":"base","task":3,"action":7,"name":"GotoShot"})",
      R"({"kind":"started","time":3.1,"pool":"base","task":3,"action":7,"name":"GotoShot"})",
      R"({"kind":"interrupted","time":4.0,"pool":"base","task":3,"action":7,"name":"GotoShot","detail":"plan"})",
      R"({"kind":"completed","time":8.0,"pool":"base","task":3,"action":7,"name":"GotoShot"})",
      R"({"kind":"failed","time":8.0,"pool":"base","task":3,"action":7,"name":"GotoShot",
          "error":{"code":"failed","message":"blocked","source":"uTask PS_uTaskGoto, node 2","severity":"fatal"}})",
      R"({"kind":"removed","time":9.0,"pool":"base","task":3,"action":7,"name":"GotoShot","detail":"task removed"})",
      R"({"kind":"remote_sent","time":3.2,"pool":"base","task":3,"action":8,"name":"LookAtWall","detail":"ptu"})",
      R"({"kind":"remote_done","time":7.2,"pool":"base","task":3,"action":8,"name":"LookAtWall","detail":"completed"})",
      R"({"kind":"paused","time":10.0,"pool":"base"})",
      R"({"kind":"resumed","time":12.0,"pool":"base"})",
      R"({"kind":"policy_changed","time":12.0,"pool":"base","detail":"roulette"})",
      R"({"kind":"el_started","time":3.1,"pool":"base","task":3,"action":7,"name":"human_too_close","detail":"1"})",
      R"({"kind":"el_stopped","time":8.0,"pool":"base","task":3,"action":7,"name":"human_too_close","detail":"1"})",
      R"({"kind":"error","time":8.0,"pool":"base","task":3,"action":7,"name":"GotoShot","detail":"recoverable",
          "error":{"code":"failed","message":"missing parameter wall","source":"uTask PS_uTaskGoto","severity":"recoverable"}})",
  };
  for (std::size_t i = 0; i < kEventKinds.size(); ++i)
    b.event_as<PoolEventBody>(event_type(kEventKinds[i]), "pool.event",
                              "pool event '" + std::string(kEventKinds[i]) + "' on topic pool.<resource>." +
                                  std::string(kEventKinds[i]),
                              kEventExamples[i]);

  // ---- listener ----
  const std::string spec = R"({"kind":"human_too_close","threshold":1.0,"object":1,"type":"below","rate_hz":10,
      "description":"human near","responses":[{"command":"addAction","filename":"TrackHuman.xml","pool":"ptu"}]})";
  b.request<listener::StartEl>("a pool's ELstart: start an EL for its Action",
                               R"({"key":{"pool":"base","task":3,"el":1},"action":7,"spec":)" + spec +
                                   R"(,"filename":"human_too_close.xml"})",
                               "{}");
  b.request<listener::StopEl>("a pool's ELfinal or Task removal: stop an EL", R"({"key":{"pool":"base","task":3,"el":1}})", "{}");
  b.request<listener::AddEl>("a user adds an EL (task 0: independent)",
                             R"({"pool":"base","task":0,"filename":"ELtest.xml"})", R"({"pool":"base","task":0,"el":1})");
  b.request<listener::RemoveEl>("a user removes an EL", R"({"key":{"pool":"base","task":0,"el":1}})", "{}");
  b.request<listener::SetThreshold>("change an EL's threshold",
                                    R"({"key":{"pool":"base","task":3,"el":1},"threshold":0.8})", "{}");
  b.request<listener::ListEls>("every EL with its current value", "{}", R"({"els":[)" + el_info + "]}");
  b.request<listener::State>("snapshot of the listener (Clone pattern)", "{}",
                             with_position("el", R"("els":[)" + el_info + "]"));
  b.event<listener::Started>("an EL started", R"({"el":)" + el_info + R"(,"reason":"ELstart of Action 7"})");
  b.event<listener::Stopped>("an EL stopped", R"({"el":)" + el_info + R"(,"reason":"ELfinal of Action 7"})");
  b.event<listener::Failed>("an EL reported an error", R"({"el":)" + el_info + R"(,"reason":"no laser data"})");
  b.event<listener::ElValue>("one evaluation of an EL",
                             R"({"key":{"pool":"base","task":3,"el":1},"time":12.5,"value":2.4,"threshold":1.0})");
  b.event<listener::Triggered>("an EL's value crossed its threshold",
                               R"({"key":{"pool":"base","task":3,"el":1},"time":14.0,"value":0.9,"threshold":1.0,
                                   "responses":[{"command":"addAction","filename":"TrackHuman.xml","pool":"ptu"}]})");

  // ---- world model ----
  b.request<wm::Get>("one object by id", R"({"id":12})", object);
  b.request<wm::List>("objects by class, name and/or parent", R"({"class":"human"})", R"({"objects":[)" + object + "]}");
  b.request<wm::Near>("objects within a radius of a world point, nearest first",
                      R"({"point":{"x":1.0,"y":2.0,"z":0},"radius":1.5,"class":"object"})", R"({"objects":[)" + object + "]}");
  b.request<wm::Create>("create an object (id 0: the next free one)",
                        R"({"object":{"name":"mug","class":"object","node":0,"place":{"x":1.5,"y":2.0,"z":0.8},
                            "shape":"cylinder","size":0.1}})",
                        object);
  b.request<wm::Update>("replace an object (an operator edit), optionally only at a version",
                        R"({"object":)" + object + R"(,"version":3})", object);
  b.request<wm::Delete>("delete an object (subtree: with everything below it)", R"({"id":12,"subtree":false})", "{}");
  b.request<wm::Reparent>("move an object under another parent", R"({"id":12,"parent":1,"keep_world_pose":true})", object);
  b.request<wm::Observe>("a batch of perception observations, fused in one transaction",
                         R"({"observations":[{"track":"laser_humans/7","class":"human","source":"laser_humans","stamp":12.5,
                              "x":2.0,"y":1.0,"z":0,"yaw":0,"covariance":[0.01,0,0,0,0,0.01,0,0,0,0,0.01,0,0,0,0,0.1],
                              "velocity":[0.3,0,0],"detected":true,"existence":0.8,"filtered":true},
                             {"object":1,"class":"robot","source":"pose_forwarder","stamp":12.5,"x":0.5,"y":0.5,"filtered":true}],
                             "durable":false})",
                         R"({"results":[{"object":31},{"error":{"code":"not_found","message":"no object 1"}}]})");
  b.request<wm::SetPicture>("store an object's front or back picture (JPEG or PNG bytes in the binary frame)",
                            R"({"id":103,"side":"front"})", "{}");
  b.request<wm::GetPicture>("an object's picture (bytes in the binary frame)", R"({"id":103,"side":"front"})",
                            R"({"format":"jpeg","bytes":48211})");
  b.request<wm::X3d>("the X3D snapshot (XML in the binary frame)", R"({"textures":true})", R"({"seq":41,"bytes":90210})");
  b.request<wm::State>("snapshot of every object (Clone pattern) as of a change sequence", "{}",
                       with_position("wm.object", R"("objects":[)" + object + "]"));
  b.event<wm::Created>("an object was created", R"({"id":12,"version":1,"object":)" + object + "}");
  b.event<wm::Updated>("an object changed", R"({"id":12,"version":3,"object":)" + object + "}");
  b.event<wm::Deleted>("an object was deleted", R"({"id":12,"version":4})");

  // ---- hal ----
  const std::string target = R"({"location":[2.0,3.5,1.57],"sigma":[0.1,0.1,0.2]})";
  b.request<hal::Reserve>("bring a Resource to a target (the context switch); progress on hal.exec",
                          R"({"reservation":"pool.base/7/1","resource":"base","target":)" + target + "}", "{}");
  b.request<hal::CancelReservation>("stop a reservation's motion", R"({"reservation":"pool.base/7/1"})", "{}");
  b.request<hal::PauseReservation>("hold a reservation in a safe state", R"({"reservation":"pool.base/7/1"})", "{}");
  b.request<hal::ResumeReservation>("continue a paused reservation", R"({"reservation":"pool.base/7/1"})", "{}");
  b.request<hal::StartUTask>("run one uTask of an aPlan; progress on hal.exec",
                             R"({"execution":"pool.ptu/21/4","name":"PTU_uTaskTakeImage","resource":"ptu",
                                 "inputs":{"handle":"wall103_1","zoom":2.0,"retries":2}})",
                             "{}");
  b.request<hal::PauseUTask>("pause a running uTask", R"({"execution":"pool.ptu/21/4"})", "{}");
  b.request<hal::ResumeUTask>("resume a paused uTask", R"({"execution":"pool.ptu/21/4"})", "{}");
  b.request<hal::AbortUTask>("abort a uTask (its interruption routine runs)", R"({"execution":"pool.ptu/21/4"})", "{}");
  const std::string base_state = R"({"resource":"base","pose":[1.0,2.0,0.5],"variance":[0.001,0.001,0.0004],"stamp":12.5})";
  b.request<hal::GetResource>("a Resource's state now", R"({"resource":"base"})", base_state);
  b.request<hal::Estimate>("reservation time estimates (t_r, v_r) without moving",
                           R"({"resource":"base","targets":[)" + target + R"(,{"object":103}]})",
                           R"({"estimates":[{"time":6.5,"variance":0.4,"reachable":true},{"time":0,"variance":0,"reachable":false}]})");
  const std::string image = R"({"stamp":12.5,"width":640,"height":480,"pan":0.3,"tilt":-0.1,"zoom":2.0,"hfov":0.4,
      "camera_height":0.85,"robot_pose":{"x":1.0,"y":2.0,"theta":0.5},"ptu_in_robot":{"x":0.1,"y":0,"theta":0}})";
  const std::string scan = R"({"stamp":12.5,"angle_min":-2.09,"angle_increment":0.0061,"range_min":0.02,"range_max":5.6,
      "count":683,"sensor_in_robot":{"x":0.15,"y":0,"theta":0},"robot_pose":{"x":1.0,"y":2.0,"theta":0.5}})";
  b.request<hal::Capture>("one camera frame now (BGR bytes in the binary frame)", "{}", image);
  b.request<hal::Scan>("the latest laser scan (float32 ranges in the binary frame)", "{}", scan);
  b.request<hal::StreamCamera>("demand (or release) the camera stream", R"({"who":"perception","on":true,"rate_hz":5})", "{}");
  b.request<hal::Say>("speak a sentence", R"({"text":"Hello, I am Rolloottori."})", "{}");
  const std::string reservation = R"({"reservation":"pool.base/7/1","resource":"base","owner":"pool.base","target":)" +
                                  target + R"(,"phase":"done","started":10.0,"ended":16.5})";
  const std::string utask = R"({"execution":"pool.ptu/21/4","name":"PTU_uTaskTakeImage","owner":"pool.ptu","phase":"failed",
      "outputs":{},"error":{"code":"failed","message":"camera timeout","source":"uTask PTU_uTaskTakeImage","severity":"fatal"},
      "started":17.0,"ended":19.0})";
  b.request<hal::State>("snapshot of the robot's resources and executions (Clone pattern)", "{}",
                        with_position("hal.exec", R"("robot":"rolloottori","driver":"sim","resources":[)" + base_state +
                                                      R"(],"reservations":[)" + reservation + R"(],"utasks":[)" + utask + "]"));
  b.event<hal::ReservationEvent>("a reservation changed phase", reservation);
  b.event<hal::UTaskEvent>("a uTask execution changed phase", utask);
  b.event<hal::ResourceEvent>("a Resource's state (latest value)", base_state);
  b.event<hal::PoseEstimate>("the localisation estimate (latest value)",
                             R"({"stamp":12.5,"pose":{"x":1.0,"y":2.0,"theta":0.5},"covariance":[0.001,0,0,0,0.001,0,0,0,0.0004],
                                 "velocity":{"x":0.2,"y":0,"theta":0.1}})");
  b.event<hal::LaserScan>("a laser scan (latest value; ranges in the binary frame)", scan);
  b.event<hal::ImageInfo>("a camera frame while the stream is demanded (BGR in the binary frame)", image);

  // ---- perception ----
  b.request<perception::Demand>("demand a perception agent's output", R"({"agent":"laser_humans","who":"EL base/3/1"})", "{}");
  b.request<perception::Release>("release one demand", R"({"agent":"laser_humans","who":"EL base/3/1"})", "{}");
  b.request<perception::ReleaseAll>("release every demand of an EL or Action", R"({"who":"EL base/3/1"})", R"({"released":1})");
  b.request<perception::Status>("which agents run and why", "{}", R"({"agents":[)" + agent + "]}");
  b.request<perception::State>("snapshot of the agents (Clone pattern)", "{}",
                               with_position("perception.agent", R"("agents":[)" + agent + "]"));
  b.event<perception::AgentStarted>("an agent started (first demand)", R"({"agent":)" + agent + "}");
  b.event<perception::AgentStopped>("an agent stopped (last release)",
                                    R"({"agent":{"name":"laser_humans","state":"stopped","period":0.1,"reason":"stopped: no demand"}})");
  b.event<perception::AgentFailed>("an agent's step failed",
                                   R"({"agent":{"name":"camera_objects","state":"running","demands":{"Action ptu/5":1},"period":0.5,
                                       "last_error":{"code":"failed","message":"no camera frame","severity":"recoverable"}}})");
  return b.take();
}

}  // namespace

std::string_view to_string(Kind kind) {
  switch (kind) {
    case Kind::Request: return "request";
    case Kind::Reply: return "reply";
    case Kind::Event: return "event";
  }
  return "request";
}

const std::vector<TypeInfo>& catalog() {
  static const std::vector<TypeInfo> list = build();
  return list;
}

const TypeInfo* find_type(std::string_view name) {
  const auto& list = catalog();
  auto it = std::find_if(list.begin(), list.end(), [&](const TypeInfo& t) { return t.name == name; });
  return it == list.end() ? nullptr : &*it;
}

Json schema_document(const TypeInfo& info) {
  Json doc{{"$schema", "http://json-schema.org/draft-07/schema#"},
           {"$id", "https://actionpool.invalid/schema/" + info.schema + ".json"},
           {"title", info.schema}};
  Json examples = Json::array();
  std::string description;
  for (const TypeInfo& t : catalog()) {
    if (t.schema != info.schema) continue;
    if (description.empty()) description = t.summary;
    examples.push_back(Json::parse(t.example));
  }
  if (info.schema != info.name) description = "body of the " + info.schema + " types (the topic names the kind)";
  doc["description"] = description + " (" + std::string(to_string(info.kind)) + " body; generated from proto/include/actionpool/proto/wire, see proto/WIRE.md)";
  if (info.frames != 0) doc["x-binary-frames"] = info.frames;
  doc.update(info.body_schema());
  doc["examples"] = examples;
  return doc;
}

}  // namespace actionpool::proto::wire
