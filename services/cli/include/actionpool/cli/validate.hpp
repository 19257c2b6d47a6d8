#pragma once
// `actionpool validate`: checks Task, Action, EL and aPlan files the way the pool loads them,
// including the Action and EL files a Task names, and prints compiler-style diagnostics.
#include <filesystem>
#include <optional>
#include <ostream>
#include <span>
#include <vector>

#include "actionpool/proto/xml.hpp"

namespace actionpool::cli {

// Validates each file (its kind told by the root element; a folder stands for every *.xml below
// it) and resolves what it names against library. Prints "file:line: error|warning: message" lines, each once, then a summary line.
// Returns kExitOk when every file is valid (warnings allowed), kExitFailure otherwise.
int validate_files(std::span<const std::filesystem::path> paths, const proto::Library& library,
                   std::ostream& out);

// The task library in `dir`: either a checkout (dir/tasks/actions exists) or the tasks folder
// itself (dir/actions exists). nullopt if dir is neither.
std::optional<proto::Library> library_in(const std::filesystem::path& dir);

// The first checkout found at or above any of `starts` (e.g. the executable's folder, then the
// current directory), as a library.
std::optional<proto::Library> find_library(const std::vector<std::filesystem::path>& starts);

}  // namespace actionpool::cli
