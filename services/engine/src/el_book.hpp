#pragma once
// The one record of which Event Listeners a pool has started and not stopped, by (Task, EL_ID),
// with the definition each was started with (so an undone stop can start it again). Every start,
// stop, undo and "stop all of a Task" goes through it, so an EL is listed once however often it is
// started (issue 12, point 13).
#include <algorithm>
#include <optional>
#include <vector>

#include "actionpool/proto/model.hpp"

namespace actionpool::engine::detail {

class ElBook {
 public:
  // Lists the EL as running with `def`; false if it was listed already (its definition is updated).
  bool start(proto::Id task, int el, std::optional<proto::ElDef> def) {
    if (Entry* e = find(task, el)) {
      if (def) e->def = std::move(def);
      return false;
    }
    entries_.push_back({task, el, std::move(def)});
    return true;
  }
  // Takes the EL off the list; the definition it was started with, if the pool knew it.
  std::optional<proto::ElDef> stop(proto::Id task, int el) {
    auto it = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.task == task && e.el == el; });
    if (it == entries_.end()) return std::nullopt;
    std::optional<proto::ElDef> def = std::move(it->def);
    entries_.erase(it);
    return def;
  }
  bool running(proto::Id task, int el) const { return find(task, el) != nullptr; }
  const proto::ElDef* def(proto::Id task, int el) const {
    const Entry* e = find(task, el);
    return e && e->def ? &*e->def : nullptr;
  }
  // EL_IDs of the Task's running ELs, in the order they were started.
  std::vector<int> of(proto::Id task) const {
    std::vector<int> out;
    for (const auto& e : entries_)
      if (e.task == task) out.push_back(e.el);
    return out;
  }
  // Takes all of the Task's ELs off the list and returns their EL_IDs.
  std::vector<int> stop_all(proto::Id task) {
    std::vector<int> out = of(task);
    std::erase_if(entries_, [&](const Entry& e) { return e.task == task; });
    return out;
  }

 private:
  struct Entry {
    proto::Id task = 0;
    int el = 0;
    std::optional<proto::ElDef> def;
  };
  Entry* find(proto::Id task, int el) {
    for (auto& e : entries_)
      if (e.task == task && e.el == el) return &e;
    return nullptr;
  }
  const Entry* find(proto::Id task, int el) const {
    for (const auto& e : entries_)
      if (e.task == task && e.el == el) return &e;
    return nullptr;
  }
  std::vector<Entry> entries_;
};

}  // namespace actionpool::engine::detail
