// libFuzzer target for the robot configuration loader (tasks/robots/README.md): diagnostics or a
// config, never a crash, hang or sanitizer report.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "actionpool/proto/robot_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace actionpool;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto loaded = proto::parse_robot_config(text, "fuzz.xml", "/nonexistent");
  if (!loaded) {
    if (!loaded.diagnostics.has_errors()) std::abort();
    return 0;
  }
  const auto& c = *loaded.value;
  if (c.resources.empty() || c.name.empty() || !(c.time_scale > 0)) std::abort();  // what the loader promises
  for (const auto& r : c.resources)
    if (c.resource(r.name) == nullptr) std::abort();
  return 0;
}
