#pragma once
// An ObjectLocator for engine tests: object poses from a map; an id not in it is unknown.
#include <map>
#include <optional>

#include "actionpool/hal/resource.hpp"

namespace actionpool::test {

struct MapLocator final : hal::ObjectLocator {
  std::map<proto::Id, hal::ObjectPose> poses;
  std::optional<hal::ObjectPose> locate(proto::Id id) const override {
    auto it = poses.find(id);
    if (it == poses.end()) return std::nullopt;
    return it->second;
  }
};

}  // namespace actionpool::test
