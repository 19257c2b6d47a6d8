#pragma once
// Private to proto: pugixml documents with source lines, and a reader for one element that turns
// attribute text into typed values with diagnostics. pugixml stays out of the public headers.
#include <pugixml.hpp>

#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "actionpool/proto/model.hpp"
#include "actionpool/proto/xml.hpp"

namespace actionpool::proto::xml_detail {

// Reads at most this much from a file; bigger files are refused, not parsed.
inline constexpr std::size_t kMaxFileBytes = 64u * 1024u * 1024u;
// How many unclosed <Target>s one file may have recovered (the thesis' sampleTask has one); a
// file with more is malformed.
inline constexpr std::size_t kMaxRecoveredTargets = 4;

// Where diagnostics of one file go (Diagnostics keeps at most kMaxPerFile of them); counts errors.
class Sink {
 public:
  Sink(std::string file, Diagnostics& out) : file_(std::move(file)), out_(out) {}
  void error(int line, std::string message);
  void warn(int line, std::string message);
  const std::string& file() const { return file_; }
  bool had_errors() const { return errors_ > 0; }

 private:
  void add(bool error, int line, std::string message);
  std::string file_;
  Diagnostics& out_;
  std::size_t errors_ = 0;
};

// A parsed document that remembers its text so nodes and attributes map back to 1-based lines.
class ParsedXml {
 public:
  // Parses `text`; on failure reports the error (with its line) to sink and returns nullptr.
  // Recovers the thesis' sampleTask defect: an unclosed <Target> is treated as empty (warning).
  static std::unique_ptr<ParsedXml> parse(std::string_view text, Sink& sink);

  pugi::xml_node root() const;  // the single root element
  int line_of(pugi::xml_node node) const;
  int line_of(pugi::xml_attribute attr, pugi::xml_node owner) const;
  int line_of_offset(std::ptrdiff_t offset) const;

 private:
  std::string buffer_;               // parsed in place: pugixml's strings point into it
  std::vector<std::size_t> line_starts_;
  pugi::xml_document doc_;
};

// Reads one element: typed attribute getters that report bad values, and a check that warns
// about attributes nobody asked for (unknown attributes are warnings, SPEC §2).
class Element {
 public:
  Element(const ParsedXml& doc, Sink& sink, pugi::xml_node node);
  ~Element();  // reports unknown attributes
  Element(const Element&) = delete;
  Element& operator=(const Element&) = delete;

  int line() const { return line_; }
  std::string tag() const { return std::string("<") + node_.name() + ">"; }
  pugi::xml_node node() const { return node_; }
  Sink& sink() const { return sink_; }
  const ParsedXml& doc() const { return doc_; }

  bool has(const char* name);
  std::string text(const char* name, bool required = false);
  std::optional<std::string> optional_text(const char* name);  // absent or "" -> nullopt
  std::optional<Id> id(const char* name, bool required = false);  // "" -> unset
  std::optional<int> integer(const char* name, bool required = false);
  std::optional<double> number(const char* name, bool required = false);
  bool flag(const char* name, bool fallback);  // "0"/"1"/"true"/"false"
  std::vector<double> number_list(const char* name);
  std::optional<ValueType> value_type(const char* name);

  void error(const char* attr, const std::string& message);
  void warn(const char* attr, const std::string& message);

  // Every child element, with unknown ones (not in `known`) and stray text reported.
  std::vector<pugi::xml_node> children(std::initializer_list<const char*> known);

 private:
  pugi::xml_attribute get(const char* name);  // marks the attribute as read
  int attr_line(const char* name);
  void missing(const char* name);

  const ParsedXml& doc_;
  Sink& sink_;
  pugi::xml_node node_;
  int line_;
  std::unordered_set<std::string_view> read_;  // attributes asked for (and unknowns reported)
};

// Shortens a quoted value for messages (a 10 MB attribute must not become a 10 MB diagnostic).
std::string quote(std::string_view value);

// Parameter / ReturnValue (Tables 6.2 and 6.4).
Parameter read_parameter(const ParsedXml& doc, Sink& sink, pugi::xml_node node);
std::optional<Block> read_block(const ParsedXml& doc, Sink& sink, pugi::xml_node node);
std::optional<Plan> read_plan(const ParsedXml& doc, Sink& sink, pugi::xml_node node);
std::optional<ElDef> read_el(const ParsedXml& doc, Sink& sink, pugi::xml_node node);

// Reads a file into memory with a size limit; reports what went wrong.
std::optional<std::string> read_file(const std::filesystem::path& file, Sink& sink);  // kMaxFileBytes
std::optional<std::string> read_file(const std::filesystem::path& file, Sink& sink, std::size_t max_bytes);

}  // namespace actionpool::proto::xml_detail
