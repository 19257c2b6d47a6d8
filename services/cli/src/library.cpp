#include "actionpool/cli/library.hpp"

#include <filesystem>
#include <vector>

#include "actionpool/cli/validate.hpp"

namespace actionpool::cli {

std::optional<proto::Library> default_library() {
  std::error_code ec;
  std::vector<std::filesystem::path> starts;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) starts.push_back(exe.parent_path());
  starts.push_back(std::filesystem::current_path(ec));
  return find_library(starts);
}

}  // namespace actionpool::cli
