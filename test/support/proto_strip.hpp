#pragma once
// Clears what legitimately differs between a model and the same model after save + load (source
// lines and file names), so the rest can be compared with operator==. Used by the XML tests and
// the XML fuzz target.
#include "actionpool/proto/model.hpp"

namespace actionpool::test {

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

}  // namespace actionpool::test
