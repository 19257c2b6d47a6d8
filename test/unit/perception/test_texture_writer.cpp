// The texture writer agent: stitched wall images become the wall object's picture via the sink.
#include <doctest/doctest.h>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/perception/attention_controller.hpp"
#include "actionpool/perception/recording_sink.hpp"
#include "actionpool/perception/texture_writer.hpp"

using namespace actionpool;
using namespace actionpool::perception;

namespace {
hal::Image gradient(int w, int h) {
  hal::Image im;
  im.width = w;
  im.height = h;
  im.bgr.resize(static_cast<std::size_t>(w * h * 3));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto* p = &im.bgr[static_cast<std::size_t>((y * w + x) * 3)];
      p[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
      p[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
      p[2] = 77;
    }
  im.stamp = 12.5;
  return im;
}

// A sink whose texture store fails a given number of times first (a database hiccup).
struct FlakySink final : ObservationSink {
  int fail_first = 0;
  std::vector<TextureObservation> stored;
  ObserveResult observe(const ObjectObservation&) override { return Id{0}; }
  proto::Status store_texture(const TextureObservation& t) override {
    if (fail_first-- > 0) return proto::Error{"database unavailable", proto::Severity::Recoverable, "test"};
    stored.push_back(t);
    return {};
  }
};
}  // namespace

TEST_CASE("a queued texture is written only once the writer runs, at the wall's aspect ratio") {
  hal::VirtualLoop loop;
  RecordingSink sink;
  TextureWriter writer(sink);
  AttentionController attention(loop);
  REQUIRE(attention.add(writer).ok());
  // Stitched 400x100 px for a 4 m x 2 m wall: the texture is resampled to 400x200.
  REQUIRE(writer.submit({17, true, gradient(400, 100), 4.0, 2.0}).ok());
  loop.run_for(5);
  CHECK(sink.textures().empty());  // no demand, no writing
  CHECK(writer.pending() == 1);
  REQUIRE(attention.demand("texture_writer", "Action texture_wall_17").ok());
  loop.run_for(0.1);
  REQUIRE(sink.textures().size() == 1);
  const auto& t = sink.textures()[0];
  CHECK(t.object_id == 17);
  CHECK(t.front);
  CHECK(t.source == "texture_writer");
  CHECK(t.stamp == 12.5);
  CHECK(t.image.width == 400);
  CHECK(t.image.height == 200);
  // The picture is stretched, not cropped: the bottom-right corner keeps the gradient's end.
  const auto* br = &t.image.bgr[static_cast<std::size_t>(((200 - 1) * 400 + 399) * 3)];
  CHECK(br[0] > 240);
  CHECK(br[1] > 240);
  CHECK(writer.pending() == 0);
  CHECK(writer.written() == 1);
  CHECK(sink.flushes() == 1);
}

TEST_CASE("large textures are bounded; bad jobs are refused with the reason") {
  RecordingSink sink;
  TextureWriter writer(sink, TextureWriterParams{1000, 1000, 3});
  REQUIRE(writer.submit({20, false, gradient(3000, 600), 0, 0}).ok());
  REQUIRE(writer.start(0).ok());
  REQUIRE(writer.step(0).ok());
  REQUIRE(sink.textures().size() == 1);
  CHECK(sink.textures()[0].image.width == 1000);
  CHECK(sink.textures()[0].image.height == 200);
  CHECK_FALSE(sink.textures()[0].front);

  auto e = writer.submit({21, true, hal::Image{}, 0, 0});
  REQUIRE(!e.ok());
  CHECK(e.error().message == "texture for object 21: image is 0x0");
  e = writer.submit({1, true, gradient(10, 10), 0, 0});
  REQUIRE(!e.ok());
  CHECK(e.error().message.find("ids 0 (world) and 1 (robot)") != std::string::npos);
  e = writer.submit({22, true, gradient(10, 10), 3.0, 0});
  REQUIRE(!e.ok());
  CHECK(e.error().message.find("is not positive") != std::string::npos);
  CHECK(writer.pending() == 0);
}

TEST_CASE("a failed write is retried, then reported") {
  FlakySink sink;
  sink.fail_first = 1;
  TextureWriter writer(sink, TextureWriterParams{4096, 4096, 2});
  REQUIRE(writer.start(0).ok());
  REQUIRE(writer.submit({30, true, gradient(8, 8), 0, 0}).ok());
  CHECK(writer.step(0).ok());  // first attempt fails quietly, kept for retry
  CHECK(writer.pending() == 1);
  CHECK(writer.step(1).ok());
  CHECK(sink.stored.size() == 1);
  sink.fail_first = 5;
  REQUIRE(writer.submit({31, true, gradient(8, 8), 0, 0}).ok());
  CHECK(writer.step(2).ok());
  auto e = writer.step(3);
  REQUIRE(!e.ok());
  CHECK(e.error().message == "database unavailable");
  REQUIRE(writer.failures().size() == 1);
  CHECK(writer.failures()[0].object_id == 31);
  CHECK(writer.pending() == 0);
}
