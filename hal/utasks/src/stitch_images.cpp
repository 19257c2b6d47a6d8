// StitchImages: rectify stored shots onto a wall segment's plane and blend them into one texture
// (thesis §7.2.2, Fig. 7.13). One image per step, so a long stitch can be paused and aborted.
#include <algorithm>
#include <cctype>
#include <memory>
#include <optional>

#include "actionpool/utasks/stitching.hpp"
#include "hal_common.hpp"
#include "hal_registration.hpp"

namespace actionpool::utasks::hal_detail {

namespace {

using hal::Step;

// "a, b c" -> {a, b, c}; "wall12_*" -> every stored handle with that prefix.
std::vector<std::string> expand_handles(const std::string& spec, const hal::ImageStore& store) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    if (cur.empty()) return;
    if (cur.back() == '*') {
      // In taking order: "w_2" before "w_10" (the handles' numbers, not their spelling).
      auto hs = store.handles(std::string_view(cur).substr(0, cur.size() - 1));
      auto key = [](const std::string& h) {
        std::size_t i = h.size();
        while (i > 0 && std::isdigit(static_cast<unsigned char>(h[i - 1]))) --i;
        const std::string digits = h.substr(i);
        return std::make_pair(h.substr(0, i), digits.empty() ? -1LL : std::stoll(digits.substr(0, 18)));
      };
      std::stable_sort(hs.begin(), hs.end(), [&](const std::string& a, const std::string& b) { return key(a) < key(b); });
      for (auto& h : hs) out.push_back(h);
    } else {
      out.push_back(cur);
    }
    cur.clear();
  };
  for (char c : spec) {
    if (c == ',' || c == ';' || c == ' ' || c == '\t' || c == '\n') flush();
    else cur += c;
  }
  flush();
  return out;
}

class StitchImages final : public hal::UTask {
 public:
  Step start(hal::UTaskContext& ctx) override {
    Params p(ctx, "StitchImages");
    const auto id = p.require_integer("wallID");
    const auto spec = p.require_text("images");
    const double ppm = p.number_or("pixelsPerMetre", 0);
    if (ppm < 0) p.invalid("pixelsPerMetre", "must be > 0");
    handle_ = p.text("handle").value_or("");
    StitchParams sp;
    sp.register_overlaps = p.integer("register").value_or(0) != 0;
    if (!p.ok()) return p.failure();
    hal::WorldAccess* world = ctx.robot.world();
    if (!world) return fatal("StitchImages", "robot has no world model");
    const auto obj = world->object(*id);
    if (!obj)
      return Step::fail("StitchImages: wallID " + std::to_string(*id) + " is not in the world model",
                        proto::Severity::Recoverable);
    const auto plane = hal::wall_plane(*obj);
    if (!plane)
      return Step::fail("StitchImages: object " + std::to_string(*id) + " is not a plane with a size",
                        proto::Severity::Recoverable);
    if (handle_.empty()) handle_ = "texture" + std::to_string(*id);
    for (const auto& h : expand_handles(*spec, ctx.robot.images())) {
      auto im = ctx.robot.images().get(h);
      if (!im)
        return Step::fail("StitchImages: no image stored under handle '" + h + "'", proto::Severity::Recoverable);
      images_.push_back(std::move(im));
    }
    if (images_.empty())
      return Step::fail("StitchImages: parameter 'images' names no stored image ('" + *spec + "')",
                        proto::Severity::Recoverable);
    double res = ppm;
    if (res <= 0)
      for (const auto& im : images_) res = std::max(res, wall_resolution(*plane, *im));
    res = std::min(res, sp.max_pixels_per_metre);
    if (!(res > 0)) return Step::fail("StitchImages: none of the images sees the wall", proto::Severity::Recoverable);
    stitcher_.emplace(*plane, res, sp);
    return Step::running(ctx.loop.now());
  }
  Step step(hal::UTaskContext& ctx) override {
    if (next_ < images_.size()) {
      stitcher_->add(*images_[next_++]);
      return Step::running(ctx.loop.now());
    }
    StitchResult r = stitcher_->result();
    if (r.images_used == 0) return Step::fail("StitchImages: none of the images sees the wall", proto::Severity::Recoverable);
    double stamp = 0;
    for (const auto& im : images_) stamp = std::max(stamp, im->stamp);
    r.texture.stamp = stamp;
    ctx.outputs["handle"] = handle_;
    ctx.outputs["coverage"] = r.coverage;
    ctx.outputs["imagesUsed"] = r.images_used;
    ctx.outputs["pixelsPerMetre"] = r.pixels_per_metre;
    ctx.robot.images().put(handle_, std::move(r.texture));
    return Step::done();
  }

 private:
  std::string handle_;
  std::vector<std::shared_ptr<const hal::Image>> images_;
  std::size_t next_ = 0;
  std::optional<WallStitcher> stitcher_;
};

}  // namespace

void register_stitch_images(hal::UTaskRegistry& registry) {
  using proto::ValueType;
  registry.add({"StitchImages",
                "",
                "rectify stored images onto a wall segment's plane (perspective compensation) and blend them into its texture",
                {{"wallID", ValueType::Integer, true, "world-model id of the wall segment (shape plane)"},
                 {"images", ValueType::String, true, "handles separated by commas or spaces; \"prefix*\" = all with that prefix"},
                 {"pixelsPerMetre", ValueType::Double, false, "texture resolution (default: the images' finest, at most 400)"},
                 {"handle", ValueType::String, false, "store the texture under this handle (default texture<wallID>)"},
                 {"register", ValueType::Integer, false,
                  "0 = geometry only (default); 1 = also refine placements by phase correlation (experimental)"}},
                {{"handle", ValueType::String, false, "handle of the stitched texture in the image store"},
                 {"coverage", ValueType::Double, false, "fraction of the wall covered by the images"},
                 {"imagesUsed", ValueType::Integer, false, "images that saw the wall"},
                 {"pixelsPerMetre", ValueType::Double, false, "texture resolution"}}},
               [] { return std::make_unique<StitchImages>(); });
}

}  // namespace actionpool::utasks::hal_detail
