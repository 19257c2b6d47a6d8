#include "actionpool/engine/worktask_source.hpp"

namespace actionpool::engine {

void MapWorkTaskSource::add(std::string name, proto::Plan plan) {
  plans_[std::move(name)] = std::make_shared<const proto::Plan>(std::move(plan));
}

WorkTaskLookup MapWorkTaskSource::find(std::string_view name) const {
  auto it = plans_.find(name);
  if (it == plans_.end()) return proto::Error{"unknown workTask " + std::string(name), proto::Severity::Fatal, {}};
  return it->second;
}

}  // namespace actionpool::engine
