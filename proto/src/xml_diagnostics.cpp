#include <algorithm>

#include "actionpool/proto/xml.hpp"

namespace actionpool::proto {

std::string Diagnostic::str() const {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  out += severity == Severity::Error ? ": error: " : ": warning: ";
  out += message;
  return out;
}

bool Diagnostics::has_errors() const {
  return std::any_of(items.begin(), items.end(),
                     [](const Diagnostic& d) { return d.severity == Diagnostic::Severity::Error; });
}

void Diagnostics::warn(std::string file, int line, std::string message) {
  items.push_back({Diagnostic::Severity::Warning, std::move(file), line, std::move(message)});
}

void Diagnostics::error(std::string file, int line, std::string message) {
  items.push_back({Diagnostic::Severity::Error, std::move(file), line, std::move(message)});
}

std::string Diagnostics::str() const {
  std::string out;
  for (const Diagnostic& d : items) {
    out += d.str();
    out += '\n';
  }
  return out;
}

}  // namespace actionpool::proto
