// libFuzzer target for the thesis-XML loader: any input gives diagnostics or a model, never a
// crash, hang or sanitizer report; and whatever loads must survive save + load unchanged.
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <variant>

#include "actionpool/proto/xml.hpp"
#include "proto_strip.hpp"

namespace {

using namespace actionpool::proto;

using actionpool::test::strip;

std::string save(const Document& doc) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Task>) return save_task(x);
        else if constexpr (std::is_same_v<T, Action>) return save_action(x);
        else if constexpr (std::is_same_v<T, ElDef>) return save_el(x);
        else return save_plan(x);
      },
      doc);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto loaded = parse_document(text, "fuzz.xml");
  if (!loaded) {
    if (!loaded.diagnostics.has_errors()) std::abort();  // no value must come with a reason
    return 0;
  }
  auto again = parse_document(save(*loaded.value), "saved.xml");
  if (!again) std::abort();  // what loaded must save into something that loads
  std::visit([](auto& x) { strip(x); }, *loaded.value);
  std::visit([](auto& x) { strip(x); }, *again.value);
  if (!(*loaded.value == *again.value)) std::abort();  // load(save(x)) == x
  return 0;
}
