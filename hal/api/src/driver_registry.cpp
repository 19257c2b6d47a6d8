#include "actionpool/hal/driver.hpp"

namespace actionpool::hal {

void DriverRegistry::add(std::string name, std::string description, DriverFactory factory) {
  for (auto& e : entries_)
    if (e.name == name) {
      e = {std::move(name), std::move(description), std::move(factory)};
      return;
    }
  entries_.push_back({std::move(name), std::move(description), std::move(factory)});
}

proto::Result<std::unique_ptr<Robot>> DriverRegistry::create(const proto::RobotConfig& config, EventLoop& loop) const {
  for (const auto& e : entries_)
    if (e.name == config.driver.name) return e.factory(config, loop);
  std::string known;
  for (const auto& e : entries_) known += (known.empty() ? "" : ", ") + e.name;
  return proto::make_error(proto::ErrorCode::NotFound,
                           "robot '" + config.name + "': unknown HAL driver '" + config.driver.name +
                               "' (registered: " + (known.empty() ? "none" : known) + ")",
                           "hal");
}

std::vector<std::pair<std::string, std::string>> DriverRegistry::list() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : entries_) out.push_back({e.name, e.description});
  return out;
}

}  // namespace actionpool::hal
