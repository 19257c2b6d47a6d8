// workTasks from files; kept apart from worktask_source.cpp so a program that only uses in-memory
// workTasks does not pull in the XML loader.
#include "actionpool/engine/worktask_source.hpp"

namespace actionpool::engine {

proto::Result<std::shared_ptr<const proto::Plan>> LibraryWorkTaskSource::find(std::string_view name) const {
  std::lock_guard lock(mu_);
  if (auto it = cache_.find(name); it != cache_.end()) return it->second;
  const std::string file = std::string(name) + ".xml";
  if (auto why = proto::Library::refusal(file))
    return proto::make_error(proto::ErrorCode::InvalidArgument, "workTask name '" + std::string(name) + "' refused: " + *why);
  auto path = library_.find(library_.worktask_dirs, file);
  if (!path) {
    std::string dirs;
    for (const auto& d : library_.worktask_dirs) dirs += (dirs.empty() ? "" : ", ") + d.string();
    return proto::make_error(proto::ErrorCode::NotFound, "unknown workTask " + std::string(name) + ": no " + file +
                                                             " in the worktask folders (" +
                                                             (dirs.empty() ? std::string("none configured") : dirs) + ")");
  }
  auto loaded = proto::load_plan(*path);
  if (!loaded) {
    std::string why = loaded.diagnostics.str();
    while (!why.empty() && why.back() == '\n') why.pop_back();
    return proto::make_error(proto::ErrorCode::InvalidArgument, "workTask " + std::string(name) + " does not load: " + why);
  }
  auto plan = std::make_shared<const proto::Plan>(std::move(*loaded.value));
  cache_.emplace(std::string(name), plan);
  return plan;
}

}  // namespace actionpool::engine
