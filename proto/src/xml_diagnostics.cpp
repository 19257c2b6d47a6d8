#include <algorithm>
#include <string_view>

#include "actionpool/proto/xml.hpp"

namespace actionpool::proto {

std::string Diagnostic::str() const {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  out += severity == Severity::Error ? ": error: " : ": warning: ";
  out += message;
  return out;
}

namespace {
constexpr std::string_view kNotShown = "too many problems; further diagnostics for this file are not shown";
}  // namespace

bool Diagnostics::has_errors() const {
  return suppressed_errors > 0 ||
         std::any_of(items.begin(), items.end(),
                     [](const Diagnostic& d) { return d.severity == Diagnostic::Severity::Error; });
}

void Diagnostics::add(Diagnostic d) {
  std::size_t& shown = shown_[d.file];
  if (shown < kMaxPerFile) {
    ++shown;
    items.push_back(std::move(d));
    return;
  }
  suppress(d.file, d.severity, 1);
}

void Diagnostics::suppress(const std::string& file, Diagnostic::Severity severity, std::size_t n) {
  (severity == Diagnostic::Severity::Error ? suppressed_errors : suppressed_warnings) += n;
  std::size_t& shown = shown_[file];
  if (shown == kMaxPerFile + 1) return;  // the notice is already there
  shown = kMaxPerFile + 1;
  // A warning: the notice itself must not make a file invalid.
  items.push_back({Diagnostic::Severity::Warning, file, 0, std::string(kNotShown)});
}

void Diagnostics::warn(std::string file, int line, std::string message) {
  add({Diagnostic::Severity::Warning, std::move(file), line, std::move(message)});
}

void Diagnostics::error(std::string file, int line, std::string message) {
  add({Diagnostic::Severity::Error, std::move(file), line, std::move(message)});
}

bool Diagnostics::is_cap_notice(const Diagnostic& d) {
  return d.line == 0 && d.severity == Diagnostic::Severity::Warning && d.message == kNotShown;
}

void Diagnostics::append(const Diagnostics& other) {
  std::vector<const std::string*> noticed;  // files whose notice is re-issued here
  for (const Diagnostic& d : other.items) {
    if (is_cap_notice(d)) {
      noticed.push_back(&d.file);
      continue;
    }
    add(d);
  }
  suppressed_errors += other.suppressed_errors;
  suppressed_warnings += other.suppressed_warnings;
  for (const std::string* file : noticed) suppress(*file, Diagnostic::Severity::Warning, 0);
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
