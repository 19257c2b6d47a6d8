// libFuzzer target for the world file loader (hal/sim/WORLD.md): any input gives diagnostics or a
// world, never a crash, hang or sanitizer report; what loads saves into something that loads the
// same. (Rendering is bounded by test_map_render; it needs the whole simulator.)
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "actionpool/sim/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace actionpool;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto loaded = sim::parse_world(text, "fuzz.xml");
  if (!loaded) {
    if (!loaded.diagnostics.has_errors()) std::abort();  // no value must come with a reason
    return 0;
  }
  const std::string saved = sim::world_to_xml(*loaded.value);
  auto again = sim::parse_world(saved, "saved.xml");
  if (!again) std::abort();                                   // what loaded must load once saved
  if (sim::world_to_xml(*again.value) != saved) std::abort();  // ... and round-trip exactly
  // What the simulator derives from a world must be computable for every world that loads.
  for (const auto& o : loaded.value->objects)
    if (sim::footprint(o).size() != 4) std::abort();
  (void)loaded.value->line_map(0.5);
  return 0;
}
