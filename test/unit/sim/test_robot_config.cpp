// The robot config picks the HAL driver by name; the sim driver builds the robot it describes.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <chrono>
#include <fstream>

#include "actionpool/hal/driver.hpp"
#include "temp_dir.hpp"
#include "actionpool/sim/sim_robot.hpp"

using namespace actionpool;

namespace {
std::string robots() { return std::string(ACTIONPOOL_SOURCE_DIR) + "/tasks/robots/"; }

proto::Loaded<proto::RobotConfig> parse(const std::string& driver_params, const std::string& driver = "sim") {
  return proto::parse_robot_config("<Robot name=\"r\">\n<Resource name=\"base\" aliases=\"PS, B\" endpoint=\"tcp://127.0.0.1:0\"/>\n"
                                   "<Driver name=\"" + driver + "\">\n" + driver_params + "</Driver>\n</Robot>\n",
                                   "r.xml", std::string(ACTIONPOOL_SOURCE_DIR) + "/tasks/robots");
}
}  // namespace

TEST_CASE("the shipped robot configs load and build their robots") {
  hal::DriverRegistry registry;
  sim::register_driver(registry);
  for (const char* name : {"rolloottori.xml", "mary.xml"}) {
    CAPTURE(name);
    auto cfg = proto::load_robot_config(robots() + name);
    INFO(cfg.diagnostics.str());
    REQUIRE(cfg);
    CHECK(cfg.diagnostics.items.empty());
    CHECK(cfg.value->time_scale == 1.0);
    CHECK(cfg.value->resource("base") != nullptr);
    CHECK(cfg.value->resource("PS") == cfg.value->resource("base"));
    CHECK(cfg.value->resource("ptu")->parent == "base");
    CHECK(cfg.value->driver.name == "sim");
    CHECK_FALSE(cfg.value->library.action_dirs.empty());
    for (const char* svc : {"worldmodel", "listener", "perception", "hal"}) {
      CAPTURE(svc);
      CHECK(cfg.value->services.count(svc) == 1);
      CHECK(cfg.value->service_events.count(svc) == 1);  // every node has a PUB for its events
    }
    CHECK(cfg.value->service_events.count("gateway") == 0);
    hal::VirtualLoop loop;
    auto made = registry.create(*cfg.value, loop);
    REQUIRE(made.ok());
    auto& robot = made.value();
    CHECK(robot->name() == cfg.value->name);
    CHECK(robot->resource("base") != nullptr);
    CHECK(robot->resource("PS") == robot->resource("base"));
    CHECK(robot->resource("ptu") != nullptr);
    CHECK(robot->resource("arm") == nullptr);
    CHECK(robot->laser() != nullptr);
    CHECK(robot->camera() != nullptr);
    auto* sr = dynamic_cast<sim::SimRobot*>(robot.get());
    REQUIRE(sr != nullptr);
    const bool omni = std::string(name) == "mary.xml";
    CHECK((sr->simulator().params().platform.kind == sim::PlatformKind::Omni) == omni);
    // Started at the named place.
    const auto& w = sr->simulator().world();
    const auto* start = w.place(omni ? "start" : "home");
    REQUIRE(start != nullptr);
    CHECK(sr->simulator().true_pose().x == start->x);
    loop.run_for(1.0);
    CHECK(sr->simulator().steps() == 50);  // 0.02 s steps
  }
}

TEST_CASE("an unknown driver is an error that lists the known ones") {
  hal::DriverRegistry registry;
  sim::register_driver(registry);
  auto cfg = parse("", "roboteq");
  REQUIRE(cfg);
  hal::VirtualLoop loop;
  auto made = registry.create(*cfg.value, loop);
  REQUIRE(!made.ok());
  CHECK(made.error().message == "robot 'r': unknown HAL driver 'roboteq' (registered: sim)");
  CHECK(made.error().code == proto::ErrorCode::NotFound);
}

TEST_CASE("bad driver parameters name the parameter") {
  auto check = [](const std::string& params, const std::string& expect) {
    auto cfg = parse(params);
    REQUIRE(cfg);
    auto s = sim::sim_setup_from_config(*cfg.value);
    REQUIRE(!s.ok());
    CHECK(s.error().message.find(expect) != std::string::npos);
  };
  check("<Param name=\"world\" value=\"../worlds/office.xml\"/><Param name=\"max_speed\" value=\"fast\"/>",
        "driver 'sim' parameter 'max_speed': 'fast' is not a number");
  check("<Param name=\"world\" value=\"../worlds/office.xml\"/><Param name=\"max_speed\" value=\"50\"/>",
        "parameter 'max_speed': 50 is outside [0.01, 5]");
  check("<Param name=\"world\" value=\"../worlds/office.xml\"/><Param name=\"platform\" value=\"hovercraft\"/>",
        "'hovercraft' is not one of rolloottori, differential, mary, omni");
  check("", "needs parameter 'world'");
  check("<Param name=\"world\" value=\"../worlds/missing.xml\"/>", "missing.xml: error: file not found");
  check("<Param name=\"world\" value=\"../worlds/office.xml\"/><Param name=\"start\" value=\"nowhere\"/>",
        "'nowhere' is neither \"x, y[, theta]\" nor a place of the world");
  auto ok = parse("<Param name=\"world\" value=\"../worlds/office.xml\"/><Param name=\"start\" value=\"3, 6.5, 0.5\"/>");
  REQUIRE(ok);
  auto s = sim::sim_setup_from_config(*ok.value);
  REQUIRE(s.ok());
  CHECK(s.value().params.sim.start.y == 6.5);
  CHECK(s.value().params.aliases.at("B") == "base");
}

TEST_CASE("a service defined twice is an error that names the line") {
  auto cfg = proto::parse_robot_config("<Robot name=\"r\">\n<Service name=\"hal\" endpoint=\"a\"/>\n"
                                       "<Service name=\"hal\" endpoint=\"b\" events=\"c\"/>\n</Robot>\n", "r.xml");
  CHECK_FALSE(cfg);
  CHECK(cfg.diagnostics.str().find("r.xml:3") != std::string::npos);
  CHECK(cfg.diagnostics.str().find("defined twice") != std::string::npos);
}

TEST_CASE("a robot config must be a regular file within the size limit") {
  auto dev = proto::load_robot_config("/dev/zero");
  CHECK_FALSE(dev);
  REQUIRE(dev.diagnostics.items.size() == 1);
  CHECK(dev.diagnostics.items[0].str() == "/dev/zero: error: not a regular file");
  const test::TempDir dir("robot");
  REQUIRE(::mkfifo((dir / "fifo.xml").c_str(), 0600) == 0);
  auto fifo = proto::load_robot_config(dir / "fifo.xml");
  CHECK_FALSE(fifo);
  CHECK(fifo.diagnostics.str().find("error: not a regular file") != std::string::npos);
  std::ofstream(dir / "big.xml") << "<Robot name=\"r\">" << std::string(proto::kMaxRobotConfigBytes, ' ') << "</Robot>";
  auto big = proto::load_robot_config(dir / "big.xml");
  CHECK_FALSE(big);
  CHECK(big.diagnostics.str().find("error: file is too large") != std::string::npos);
  auto missing = proto::load_robot_config(dir / "none.xml");
  CHECK(missing.diagnostics.str() == (dir / "none.xml").string() + ": error: file not found\n");
}

TEST_CASE("robot config errors name file:line") {
  auto cfg = proto::parse_robot_config("<Robot name=\"r\" time_scale=\"-2\">\n<Resource name=\"base\"/>\n</Robot>", "r.xml");
  CHECK_FALSE(cfg);
  REQUIRE(cfg.diagnostics.items.size() >= 2);
  CHECK(cfg.diagnostics.items[0].str() == "r.xml:1: error: time_scale must be a positive number, got '-2'");
  CHECK(cfg.diagnostics.items[1].str() == "r.xml:2: error: <Resource> 'base' needs an endpoint");
  auto dup = proto::parse_robot_config(
      "<Robot name=\"r\">\n<Resource name=\"base\" endpoint=\"e\"/>\n<Resource name=\"base\" endpoint=\"e\"/>\n<Gripper/>\n</Robot>", "r.xml");
  CHECK_FALSE(dup);
  CHECK(dup.diagnostics.items[0].str() == "r.xml:3: error: resource 'base' is defined twice");
  CHECK(dup.diagnostics.items[1].str() == "r.xml:4: warning: unknown element <Gripper> in <Robot>");
}

TEST_CASE("time_scale: the simulator steps in robot time on a scaled real loop") {
  auto cfg = proto::parse_robot_config(
      "<Robot name=\"r\" time_scale=\"50\">\n<Resource name=\"base\" endpoint=\"tcp://127.0.0.1:0\"/>\n"
      "<Driver name=\"sim\"><Param name=\"world\" value=\"../worlds/mary_lab.xml\"/></Driver>\n</Robot>\n",
      "r.xml", std::string(ACTIONPOOL_SOURCE_DIR) + "/tasks/robots");
  REQUIRE(cfg);
  REQUIRE(cfg.value->time_scale == 50.0);  // read from the file, not assumed
  hal::RealLoop loop(cfg.value->time_scale);  // 50 robot seconds per wall-clock second
  hal::DriverRegistry registry;
  sim::register_driver(registry);
  auto made = registry.create(*cfg.value, loop);
  REQUIRE(made.ok());
  auto* sr = dynamic_cast<sim::SimRobot*>(made.value().get());
  REQUIRE(sr != nullptr);
  // Stop once 5 robot seconds have been simulated (0.1 s of wall clock); no sleeps, the loop's
  // own timer ends the run.
  sr->simulator().on_step([&] {
    if (sr->simulator().time() >= 5.0) loop.stop();
  });
  const auto wall = [] { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); };
  const double w0a = wall(), r0 = loop.now(), w0b = wall();
  loop.run();
  const double w1a = wall(), r1 = loop.now(), w1b = wall();
  CHECK(sr->simulator().time() >= 5.0);
  CHECK(sr->simulator().time() < 5.0 + 1e-6 + 0.02);
  CHECK(loop.now() >= 5.0 - 0.05);
  // The scale: robot time over the run is 50 x its wall time, each now() read between two wall
  // readings, so the bounds are exact whatever the scheduler does.
  CHECK((r1 - r0) / 50.0 <= w1b - w0a + 1e-6);
  CHECK((r1 - r0) / 50.0 >= w1a - w0b - 1e-6);
}
