#include <algorithm>

#include "actionpool/hal/utask.hpp"

namespace actionpool::hal {

std::optional<std::pair<std::string, std::string>> UTaskRegistry::split_name(std::string_view node_name) {
  constexpr std::string_view marker = "_uTask";
  const auto pos = node_name.find(marker);
  if (pos == std::string_view::npos || pos == 0 || pos + marker.size() >= node_name.size()) return std::nullopt;
  return std::make_pair(std::string(node_name.substr(0, pos)), std::string(node_name.substr(pos + marker.size())));
}

void UTaskRegistry::add(UTaskInfo info, Factory factory) {
  auto same = [&](const Entry& e) { return e.info.name == info.name && e.info.category == info.category; };
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(), same), entries_.end());
  entries_.push_back({std::move(info), std::move(factory)});
}

const UTaskRegistry::Entry* UTaskRegistry::find(std::string_view node_name) const {
  auto split = split_name(node_name);
  if (!split) return nullptr;
  const auto& [category, name] = *split;
  const Entry* generic = nullptr;
  for (const auto& e : entries_) {
    if (e.info.name != name) continue;
    if (e.info.category == category) return &e;  // a resource-specific uTask wins
    if (e.info.category.empty()) generic = &e;
  }
  return generic;
}

std::unique_ptr<UTask> UTaskRegistry::create(std::string_view node_name) const {
  const Entry* e = find(node_name);
  return e ? e->factory() : nullptr;
}

const UTaskInfo* UTaskRegistry::info(std::string_view node_name) const {
  const Entry* e = find(node_name);
  return e ? &e->info : nullptr;
}

std::vector<UTaskInfo> UTaskRegistry::list() const {
  std::vector<UTaskInfo> out;
  for (const auto& e : entries_) out.push_back(e.info);
  return out;
}

}  // namespace actionpool::hal
