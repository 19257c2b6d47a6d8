#pragma once
// Helpers shared by the test_xml_*.cpp files.
#include <filesystem>
#include <string>

#include "actionpool/proto/xml.hpp"
#include "proto_strip.hpp"

namespace xml_test {

inline std::filesystem::path source_dir() { return ACTIONPOOL_SOURCE_DIR; }
inline std::filesystem::path data(const std::string& name) {
  return source_dir() / "test/unit/proto/data" / name;
}
inline std::filesystem::path shipped(const std::string& relative) { return source_dir() / "tasks" / relative; }
inline actionpool::proto::Library library() { return actionpool::proto::Library::shipped(source_dir()); }

using actionpool::test::strip;
using actionpool::test::stripped;

inline int count(const actionpool::proto::Diagnostics& d, actionpool::proto::Diagnostic::Severity s) {
  int n = 0;
  for (const auto& item : d.items) n += item.severity == s ? 1 : 0;
  return n;
}

}  // namespace xml_test
