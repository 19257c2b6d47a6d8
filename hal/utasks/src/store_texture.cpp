// StoreTexture: a stored image becomes an object's front (or back) texture in the world model
// (thesis §6.2.1 "uploading the texture of an object from an image file"; Table A.2 pic_front).
#include "hal_common.hpp"
#include "hal_registration.hpp"

namespace actionpool::utasks::hal_detail {

namespace {

using hal::Step;

class StoreTexture final : public hal::UTask {
 public:
  Step start(hal::UTaskContext& ctx) override {
    Params p(ctx, "StoreTexture");
    const auto id = p.require_integer("objectID");
    const auto handle = p.require_text("handle");
    const bool front = p.integer("front").value_or(1) != 0;
    if (!p.ok()) return p.failure();
    hal::WorldAccess* world = ctx.robot.world();
    if (!world) return fatal("StoreTexture", "robot has no world model");
    auto image = ctx.robot.images().get(*handle);
    if (!image)
      return Step::fail("StoreTexture: no image stored under handle '" + *handle + "'", proto::Severity::Recoverable);
    if (auto stored = world->store_texture(*id, *image, front); !stored.ok())
      return from_error("StoreTexture", stored.error());
    return Step::done();
  }
  Step step(hal::UTaskContext&) override { return Step::done(); }
};

}  // namespace

void register_store_texture(hal::UTaskRegistry& registry) {
  using proto::ValueType;
  registry.add({"StoreTexture",
                "",
                "store an image of the image store as an object's texture in the world model",
                {{"objectID", ValueType::Integer, true, "world-model object that gets the texture"},
                 {"handle", ValueType::String, true, "image-store handle (from TakeImage or StitchImages)"},
                 {"front", ValueType::Integer, false, "1 = front picture (default), 0 = back"}},
                {}},
               [] { return std::make_unique<StoreTexture>(); });
}

}  // namespace actionpool::utasks::hal_detail
