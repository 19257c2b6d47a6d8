#include "actionpool/engine/worktask_source.hpp"

namespace actionpool::engine {

void MapWorkTaskSource::add(std::string name, proto::Plan plan) {
  plans_[std::move(name)] = std::make_shared<const proto::Plan>(std::move(plan));
}

proto::Result<std::shared_ptr<const proto::Plan>> MapWorkTaskSource::find(std::string_view name) const {
  auto it = plans_.find(name);
  if (it == plans_.end()) return proto::make_error(proto::ErrorCode::NotFound, "unknown workTask " + std::string(name));
  return it->second;
}

}  // namespace actionpool::engine
