#pragma once
// A robot with no devices, for tests of uTasks and aPlans that do not touch hardware (Sleep,
// Template, flow uTasks). Resources can be added by name for uTasks that look them up.
#include <map>
#include <string>
#include <string_view>

#include "actionpool/hal/robot.hpp"

namespace actionpool::test {

class TestRobot final : public hal::Robot {
 public:
  std::string name() const override { return "test"; }
  hal::Resource* resource(std::string_view name) override {
    auto it = resources_.find(name);
    return it == resources_.end() ? nullptr : it->second;
  }
  hal::Localization* localization() override { return nullptr; }
  hal::Laser* laser() override { return nullptr; }
  hal::Camera* camera() override { return nullptr; }
  hal::Bumper* bumper() override { return nullptr; }
  hal::Speaker* speaker() override { return nullptr; }
  hal::WorldAccess* world() override { return nullptr; }

  void add_resource(std::string name, hal::Resource& resource) { resources_[std::move(name)] = &resource; }

 private:
  std::map<std::string, hal::Resource*, std::less<>> resources_;
};

}  // namespace actionpool::test
