// TakeImage: point the PTU if asked, then capture a frame into the robot's ImageStore (thesis
// §7.2.2: the PTU Action's picture that the base's image-stitching Action uses later). A re-taken
// picture under the same handle replaces the spoiled one (§7.2.3: a human walked into it).
#include "hal_common.hpp"
#include "hal_registration.hpp"

namespace actionpool::utasks::hal_detail {

namespace {

using hal::Step;

class TakeImage final : public hal::UTask {
 public:
  Step start(hal::UTaskContext& ctx) override {
    Params p(ctx, "TakeImage");
    handle_ = p.text("handle").value_or("");
    settle_ = p.number_or("settle", 0.0);
    if (settle_ < 0) p.invalid("settle", "must be >= 0");
    if (!p.ok()) return p.failure();
    if (!ctx.robot.camera()) return fatal("TakeImage", "robot has no camera");
    std::string name;
    hal::Resource* ptu = find_resource(ctx, p, "ptu", &name);
    if (ptu) {
      auto target = ptu_target(ctx, p, *ptu);
      if (!p.ok()) return p.failure();
      if (target) {
        driver_.begin(*ptu, *target, ctx);
        pointing_ = true;
      }
    } else if (p.has("pan") || p.has("objectID") || p.has("x") || p.has("zoom")) {
      return fatal("TakeImage", "robot has no '" + name + "' resource to point the camera");
    }
    if (!pointing_) capture_at_ = ctx.loop.now() + settle_;
    return step(ctx);
  }
  Step step(hal::UTaskContext& ctx) override {
    if (pointing_) {
      if (!driver_.finished()) return Step::running(ctx.loop.now() + kPoll);
      if (driver_.error()) return from_error("TakeImage", *driver_.error());
      pointing_ = false;
      capture_at_ = ctx.loop.now() + settle_;
    }
    if (ctx.loop.now() < capture_at_) return Step::running(capture_at_);
    hal::Image image = ctx.robot.camera()->capture();
    if (image.width <= 0 || image.height <= 0 ||
        image.bgr.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
      return fatal("TakeImage", "camera returned an empty or malformed frame");
    if (handle_.empty()) handle_ = ctx.robot.images().next_handle("image");
    ctx.outputs["handle"] = handle_;
    ctx.outputs["stamp"] = image.stamp;
    ctx.robot.images().put(handle_, std::move(image));
    return Step::done();
  }
  void pause(hal::UTaskContext& ctx) override {
    driver_.pause();
    remaining_ = std::max(0.0, capture_at_ - ctx.loop.now());
  }
  void resume(hal::UTaskContext& ctx) override {
    driver_.resume();
    if (!pointing_) capture_at_ = ctx.loop.now() + remaining_;
  }
  void abort(hal::UTaskContext&) override { driver_.cancel(); }

 private:
  std::string handle_;
  double settle_ = 0, capture_at_ = 0, remaining_ = 0;
  bool pointing_ = false;
  ReservationDriver driver_;
};

}  // namespace

void register_take_image(hal::UTaskRegistry& registry) {
  using proto::ValueType;
  auto params = pointing_params();
  params.insert(params.begin(),
                {{"handle", ValueType::String, false, "store the image under this handle (default: image<N>)"},
                 {"settle", ValueType::Double, false, "wait after pointing before the capture [s] (default 0)"}});
  registry.add({"TakeImage",
                "",
                "point the PTU if pointing parameters are given, then capture an image into the robot's image store",
                std::move(params),
                {{"handle", ValueType::String, false, "handle of the stored image"},
                 {"stamp", ValueType::Double, false, "capture time [s]"}}},
               [] { return std::make_unique<TakeImage>(); });
}

}  // namespace actionpool::utasks::hal_detail
