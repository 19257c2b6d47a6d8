#pragma once
// Helpers shared by the test_xml_*.cpp files.
#include <filesystem>
#include <string>

#include "actionpool/proto/xml.hpp"

namespace xml_test {

inline std::filesystem::path source_dir() { return ACTIONPOOL_SOURCE_DIR; }
inline std::filesystem::path data(const std::string& name) {
  return source_dir() / "test/unit/proto/data" / name;
}
inline std::filesystem::path shipped(const std::string& relative) { return source_dir() / "tasks" / relative; }
inline actionpool::proto::Library library() { return actionpool::proto::Library::shipped(source_dir()); }

// Clears what legitimately differs after save + load (source lines and file names), so the rest
// can be compared with operator==.
inline void strip(actionpool::proto::Parameter& p) { p.line = 0; }
inline void strip(actionpool::proto::Plan& plan) {
  for (auto& p : plan.parameters) strip(p);
  for (auto& p : plan.return_values) strip(p);
  for (auto& n : plan.nodes) {
    n.line = 0;
    for (auto& p : n.parameters) strip(p);
    for (auto& p : n.return_values) strip(p);
  }
  for (auto& c : plan.connections) c.line = 0;
}
inline void strip(actionpool::proto::ElDef& el) {
  el.line = 0;
  el.source_file.clear();
  for (auto& r : el.responses) r.line = 0;
}
inline void strip(actionpool::proto::Action& a) {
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
inline void strip(actionpool::proto::Task& t) {
  t.line = 0;
  t.source_file.clear();
  for (auto& x : t.targets) x.line = 0;
  for (auto& p : t.parameters) strip(p);
  for (auto& e : t.entries) {
    e.line = 0;
    for (auto& p : e.parameters) strip(p);
    if (e.action) strip(*e.action);
  }
}
template <class T>
T stripped(T value) {
  strip(value);
  return value;
}

inline int count(const actionpool::proto::Diagnostics& d, actionpool::proto::Diagnostic::Severity s) {
  int n = 0;
  for (const auto& item : d.items) n += item.severity == s ? 1 : 0;
  return n;
}

}  // namespace xml_test
