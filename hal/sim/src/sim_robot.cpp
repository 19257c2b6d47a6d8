#include "actionpool/sim/sim_robot.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace actionpool::sim {

struct SimRobot::Devices final {
  struct Motion final : rtl::MotionDriver {
    Simulator& s;
    explicit Motion(Simulator& sim) : s(sim) {}
    void set_velocity(const rtl::Twist& c) override { s.command_velocity(c.vx, c.vy, c.omega); }
    hal::PoseEstimate pose() const override { return s.localization(); }
    hal::LaserScan scan() const override { return s.last_scan(); }
    rtl::DriveLimits limits() const override {
      const auto& p = s.params().platform;
      return {p.kind == PlatformKind::Omni, p.radius, p.max_speed, p.max_lateral, p.max_omega};
    }
  };
  struct Ptu final : rtl::PtuDriver {
    Simulator& s;
    explicit Ptu(Simulator& sim) : s(sim) {}
    void set_target(const rtl::PtuPose& t) override { s.command_ptu(t.pan, t.tilt, t.zoom); }
    rtl::PtuPose current() const override {
      const auto p = s.ptu();
      return {p.pan, p.tilt, p.zoom};
    }
    rtl::PtuLimits limits() const override {
      const auto& q = s.params().ptu;
      rtl::PtuLimits l;
      l.pan_min = q.pan_min, l.pan_max = q.pan_max, l.tilt_min = q.tilt_min, l.tilt_max = q.tilt_max;
      l.zoom_min = q.zoom_min, l.zoom_max = q.zoom_max;
      l.pan_rate = q.pan_rate, l.tilt_rate = q.tilt_rate, l.zoom_rate = q.zoom_rate;
      l.camera_height = s.params().camera.height_above_floor;
      l.mount_x = q.mount_x, l.mount_y = q.mount_y;
      return l;
    }
  };
  struct Loc final : hal::Localization {
    const Simulator& s;
    explicit Loc(const Simulator& sim) : s(sim) {}
    hal::PoseEstimate pose() const override { return s.localization(); }
  };
  struct Las final : hal::Laser {
    const Simulator& s;
    explicit Las(const Simulator& sim) : s(sim) {}
    hal::LaserScan scan() const override { return s.last_scan(); }
  };
  struct Bump final : hal::Bumper {
    const Simulator& s;
    explicit Bump(const Simulator& sim) : s(sim) {}
    bool pressed() const override { return s.bumper(); }
  };
  Motion motion;
  Ptu ptu;
  Loc loc;
  Las laser;
  Bump bumper;
  explicit Devices(Simulator& s) : motion(s), ptu(s), loc(s), laser(s), bumper(s) {}
};

SimRobot::SimRobot(World world, SimRobotParams params, hal::EventLoop& loop)
    : params_(std::move(params)),
      sim_(std::make_unique<Simulator>(std::move(world), params_.sim, loop)),
      dev_(std::make_unique<Devices>(*sim_)),
      sim_world_(*sim_),
      world_(&sim_world_),
      camera_(*sim_),
      speaker_(loop, params_.speech_dir, params_.speech_to_stderr) {
  const double r = params_.sim.platform.radius + params_.planning_margin;
  // The planner's map: walls, wall segments and the footprints of furniture (static obstacles).
  // The roadmap plus corner nodes, all visible pairs connected (issue 11: paths within a few per
  // cent of the shortest); starts and goals where the body fits are escaped from the inflation.
  rtl::PlannerOptions popt;
  popt.visibility_graph = params_.visibility_graph;
  popt.body_radius = params_.sim.platform.radius;
  popt.inside_extent = true;
  popt.corner_clearance = 0.08;
  auto planner = std::make_shared<rtl::Planner>(rtl::LineMap(sim_->world().obstacle_segments(), r + 0.1),
                                                sim_->world().roadmap, r, popt);
  base_ = std::make_unique<rtl::BaseResource>(loop, dev_->motion, std::move(planner), params_.base, world_);
  ptu_ = std::make_unique<rtl::PtuResource>(loop, dev_->ptu, &dev_->loc, params_.ptu, world_);
  sim_->start();
}

SimRobot::~SimRobot() {
  base_.reset();
  ptu_.reset();
  sim_->stop();
}

hal::Resource* SimRobot::resource(std::string_view n) {
  std::string key(n);
  if (auto it = params_.aliases.find(key); it != params_.aliases.end()) key = it->second;
  if (key == "base") return base_.get();
  if (key == "ptu") return ptu_.get();
  return nullptr;
}

hal::Localization* SimRobot::localization() { return &dev_->loc; }
hal::Laser* SimRobot::laser() { return &dev_->laser; }
hal::Bumper* SimRobot::bumper() { return &dev_->bumper; }

void SimRobot::set_world(hal::WorldAccess* w) {
  world_ = w ? w : &sim_world_;
  base_->set_locator(world_);
  ptu_->set_locator(world_);
}

// ---- robot config → simulator setup ----

namespace {

struct ParamReader {
  const proto::RobotConfig& cfg;
  std::optional<proto::Error> error;

  void fail(const std::string& key, const std::string& what) {
    if (!error)
      error = proto::make_error(proto::ErrorCode::InvalidArgument,
                                cfg.file.string() + ": driver 'sim' parameter '" + key + "': " + what, "hal");
  }
  void num(const char* key, double& into, double lo = -1e300, double hi = 1e300) {
    auto v = cfg.driver.get(key);
    if (!v) return;
    double x = 0;
    auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
    if (ec != std::errc() || p != v->data() + v->size() || !std::isfinite(x)) return fail(key, "'" + *v + "' is not a number");
    if (x < lo || x > hi) {
      std::ostringstream m;
      m << x << " is outside [" << lo << ", " << hi << "]";
      return fail(key, m.str());
    }
    into = x;
  }
  void deg(const char* key, double& into, double lo, double hi) {  // written in degrees, kept in radians
    double d = into * 180 / M_PI;
    num(key, d, lo, hi);
    into = d * M_PI / 180;
  }
};

}  // namespace

proto::Result<SimSetup> sim_setup_from_config(const proto::RobotConfig& cfg) {
  SimSetup s;
  SimRobotParams& p = s.params;
  p.name = cfg.name;
  ParamReader r{cfg, std::nullopt};
  const std::string platform = cfg.driver.get("platform").value_or("rolloottori");
  if (platform == "rolloottori" || platform == "differential") p.sim.platform = PlatformParams::rolloottori();
  else if (platform == "mary" || platform == "omni") p.sim.platform = PlatformParams::mary();
  else r.fail("platform", "'" + platform + "' is not one of rolloottori, differential, mary, omni");
  auto& pl = p.sim.platform;
  r.num("radius", pl.radius, 0.05, 2);
  r.num("max_speed", pl.max_speed, 0.01, 5);
  r.num("max_lateral", pl.max_lateral, 0, 5);
  r.num("max_omega", pl.max_omega, 0.01, 10);
  r.num("max_accel", pl.max_accel, 0.01, 20);
  r.num("max_alpha", pl.max_alpha, 0.01, 50);
  r.num("odo_trans_noise", pl.odo_trans_noise, 0, 1);
  r.num("odo_rot_noise", pl.odo_rot_noise, 0, 1);
  r.num("loc_sigma_xy", pl.loc_sigma_xy, 0, 1);
  r.num("loc_sigma_theta", pl.loc_sigma_theta, 0, 1);
  r.num("laser_noise", p.sim.laser.noise, 0, 1);
  r.num("laser_rate_hz", p.sim.laser.rate_hz, 0.1, 100);
  r.num("laser_range", p.sim.laser.range_max, 0.5, 100);
  r.num("laser_x", p.sim.laser.mount.x, -2, 2);
  r.deg("laser_fov_deg", p.sim.laser.fov, 1, 360);
  r.deg("laser_resolution_deg", p.sim.laser.resolution, 0.01, 10);
  r.num("camera_height", p.sim.camera.height_above_floor, 0.1, 5);
  r.deg("camera_hfov_deg", p.sim.camera.hfov_wide, 1, 170);
  double cw = p.sim.camera.width, ch = p.sim.camera.height;
  r.num("camera_width", cw, 16, 4096);
  r.num("camera_height_px", ch, 16, 4096);
  p.sim.camera.width = static_cast<int>(cw);
  p.sim.camera.height = static_cast<int>(ch);
  r.deg("pan_rate_deg", p.sim.ptu.pan_rate, 1, 1000);
  r.deg("tilt_rate_deg", p.sim.ptu.tilt_rate, 1, 1000);
  r.num("zoom_max", p.sim.ptu.zoom_max, 1, 100);
  r.num("step", p.sim.step, 0.001, 0.2);
  double seed = static_cast<double>(p.sim.seed);
  r.num("seed", seed, 0, 4e18);
  p.sim.seed = static_cast<std::uint64_t>(seed);
  r.num("nominal_speed", p.base.nominal_speed, 0.01, 5);
  r.num("turn_rate", p.base.turn_rate, 0.01, 10);
  if (auto d = cfg.driver.get("speech_dir")) p.speech_dir = cfg.resolve(*d);
  for (const auto& res : cfg.resources)
    for (const auto& a : res.aliases) p.aliases[a] = res.name;
  if (r.error) return *r.error;

  const auto wf = cfg.driver.get("world");
  if (!wf)
    return proto::make_error(proto::ErrorCode::InvalidArgument,
                             cfg.file.string() + ": driver 'sim' needs parameter 'world' (a world file)", "hal");
  auto loaded = load_world(cfg.resolve(*wf));
  if (!loaded)
    return proto::make_error(proto::ErrorCode::InvalidArgument,
                             "world file of robot '" + cfg.name + "':\n" + loaded.diagnostics.str(), "hal");
  s.world = std::move(*loaded.value);
  // Start pose: "x, y, theta" or the name of a place in the world.
  if (auto st = cfg.driver.get("start")) {
    if (const Place* pl2 = s.world.place(*st)) {
      p.sim.start = {pl2->x, pl2->y, pl2->theta};
    } else {
      std::istringstream is(*st);
      std::vector<double> v;
      std::string tok;
      while (std::getline(is, tok, ',')) {
        double x = 0;
        const auto b = tok.find_first_not_of(' '), e = tok.find_last_not_of(' ');
        if (b == std::string::npos) break;
        auto [ptr, ec] = std::from_chars(tok.data() + b, tok.data() + e + 1, x);
        if (ec != std::errc() || ptr != tok.data() + e + 1) { v.clear(); break; }
        v.push_back(x);
      }
      if (v.size() < 2 || v.size() > 3)
        return proto::make_error(proto::ErrorCode::InvalidArgument,
                                 cfg.file.string() + ": driver 'sim' parameter 'start': '" + *st +
                                     "' is neither \"x, y[, theta]\" nor a place of the world",
                                 "hal");
      p.sim.start = {v[0], v[1], v.size() > 2 ? v[2] : 0.0};
    }
  }
  return s;
}

void register_driver(hal::DriverRegistry& registry) {
  registry.add("sim", "the simulated robot (hal/sim): world file, platform, laser, PTU camera, speaker",
               [](const proto::RobotConfig& cfg, hal::EventLoop& loop) -> proto::Result<std::unique_ptr<hal::Robot>> {
                 auto setup = sim_setup_from_config(cfg);
                 if (!setup.ok()) return setup.error();
                 auto& s = setup.value();
                 return std::unique_ptr<hal::Robot>(std::make_unique<SimRobot>(std::move(s.world), std::move(s.params), loop));
               });
}

}  // namespace actionpool::sim
