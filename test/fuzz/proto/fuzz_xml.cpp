// libFuzzer target for the thesis-XML loader: any input gives diagnostics or a model, never a
// crash, hang or sanitizer report; and whatever loads must survive save + load unchanged.
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <variant>

#include "actionpool/proto/xml.hpp"

namespace {

using namespace actionpool::proto;

void strip(Parameter& p) { p.line = 0; }
void strip(Plan& plan) {
  for (auto& p : plan.parameters) strip(p);
  for (auto& p : plan.return_values) strip(p);
  for (auto& n : plan.nodes) {
    n.line = 0;
    for (auto& p : n.parameters) strip(p);
    for (auto& p : n.return_values) strip(p);
  }
  for (auto& c : plan.connections) c.line = 0;
}
void strip(ElDef& el) {
  el.line = 0;
  el.source_file.clear();
  for (auto& r : el.responses) r.line = 0;
}
void strip(Action& a) {
  a.line = 0;
  a.source_file.clear();
  for (auto* list : {&a.el_start, &a.el_final}) {
    for (auto& in : *list) {
      in.line = 0;
      if (in.header) strip(*in.header);
    }
  }
  strip(a.plan);
}
void strip(Task& t) {
  t.line = 0;
  t.source_file.clear();
  for (auto& x : t.targets) x.line = 0;
  for (auto& p : t.parameters) strip(p);
  for (auto& e : t.entries) {
    e.line = 0;
    for (auto& p : e.parameters) strip(p);
  }
}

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
