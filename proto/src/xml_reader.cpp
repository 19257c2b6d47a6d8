#include "xml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>

namespace actionpool::proto::xml_detail {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool blank(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c) != 0; });
}

std::string describe(const pugi::xml_parse_result& result) {
  switch (result.status) {
    case pugi::status_end_element_mismatch:
      return "malformed XML: start and end tags do not match (an element is not closed, or closed "
             "with the wrong name)";
    case pugi::status_no_document_element: return "malformed XML: no root element";
    case pugi::status_unrecognized_tag: return "malformed XML: a tag that cannot be read";
    case pugi::status_bad_start_element: return "malformed XML: broken start tag";
    case pugi::status_bad_end_element: return "malformed XML: broken end tag";
    case pugi::status_bad_attribute: return "malformed XML: broken attribute (missing quote or '=')";
    default: return std::string("malformed XML: ") + result.description();
  }
}

// The first <Target> of a partially parsed tree that has element children: per Table 6.2 a
// Target never has children, so this is an unclosed Target swallowing its following siblings.
pugi::xml_node unclosed_target(const pugi::xml_document& doc) {
  pugi::xml_node node = doc.first_child();
  while (node) {  // iterative pre-order walk: hostile nesting must not overflow the stack
    if (node.type() == pugi::node_element && std::strcmp(node.name(), "Target") == 0 &&
        node.find_child([](pugi::xml_node c) { return c.type() == pugi::node_element; })) {
      return node;
    }
    if (node.first_child()) {
      node = node.first_child();
      continue;
    }
    while (node && !node.next_sibling()) node = node.parent();
    if (node) node = node.next_sibling();
  }
  return {};
}

// Offset of the '>' that ends the start tag whose name begins at `name_offset`, skipping quoted
// attribute values; npos if there is none.
std::size_t start_tag_end(std::string_view text, std::size_t name_offset) {
  char quote_char = 0;
  for (std::size_t i = name_offset; i < text.size(); ++i) {
    const char c = text[i];
    if (quote_char) {
      if (c == quote_char) quote_char = 0;
    } else if (c == '"' || c == '\'') {
      quote_char = c;
    } else if (c == '>') {
      return i;
    } else if (c == '<') {
      return std::string_view::npos;
    }
  }
  return std::string_view::npos;
}

// For a start/end tag mismatch: which element is open (deepest element on the partial tree's
// last path whose start tag is not self-closing) and which end tag met it.
// `text` is the unparsed source, `buffer` the in-place parsed copy the node names point into.
std::string describe_mismatch(std::string_view text, const char* buffer, const pugi::xml_document& doc,
                              std::ptrdiff_t offset, const auto& line_of_offset) {
  pugi::xml_node open;
  for (pugi::xml_node n = doc.document_element(); n;) {
    const std::ptrdiff_t name_offset = n.name() - buffer;
    const std::size_t end = name_offset >= 0 ? start_tag_end(text, static_cast<std::size_t>(name_offset))
                                             : std::string_view::npos;
    if (end == std::string_view::npos || end == 0 || text[end - 1] != '/') open = n;
    pugi::xml_node last;
    for (pugi::xml_node c = n.last_child(); c; c = c.previous_sibling()) {
      if (c.type() == pugi::node_element) {
        last = c;
        break;
      }
    }
    n = last;
  }
  if (!open) return {};
  const int open_line = line_of_offset(open.name() - buffer);
  const auto o = static_cast<std::size_t>(offset);
  if (offset >= 2 && o < text.size() && text[o - 1] == '/' && text[o - 2] == '<') {
    std::size_t e = o;
    while (e < text.size() && text[e] != '>' && !std::isspace(static_cast<unsigned char>(text[e]))) ++e;
    return "malformed XML: </" + std::string(text.substr(o, e - o)) + "> does not close <" +
           open.name() + "> opened at line " + std::to_string(open_line);
  }
  return std::string("malformed XML: <") + open.name() + "> opened at line " +
         std::to_string(open_line) + " is not closed before the end of the file";
}

}  // namespace

// ---- Sink ----------------------------------------------------------------------------------

void Sink::add(bool error, int line, std::string message) {
  if (error) {
    ++errors_;
    out_.error(file_, line, std::move(message));  // Diagnostics caps what it keeps per file
  } else {
    out_.warn(file_, line, std::move(message));
  }
}
void Sink::error(int line, std::string message) { add(true, line, std::move(message)); }
void Sink::warn(int line, std::string message) { add(false, line, std::move(message)); }

std::string quote(std::string_view value) {
  constexpr std::size_t kMax = 60;
  std::string out = "\"";
  for (char c : value.substr(0, kMax)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      static constexpr char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  out += "\"";
  if (value.size() > kMax) out += "... (" + std::to_string(value.size()) + " characters)";
  return out;
}

// ---- ParsedXml -----------------------------------------------------------------------------

std::unique_ptr<ParsedXml> ParsedXml::parse(std::string_view text, Sink& sink) {
  auto doc = std::make_unique<ParsedXml>();
  doc->line_starts_.push_back(0);
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n' || (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n'))) {
      doc->line_starts_.push_back(i + 1);
    }
  }
  if (text.starts_with("\xff\xfe") || text.starts_with("\xfe\xff")) {
    sink.error(1, "UTF-16 files are not supported; save the file as UTF-8");
    return nullptr;
  }
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    sink.error(doc->line_of_offset(static_cast<std::ptrdiff_t>(nul)),
               "not an XML text file: contains a NUL byte");
    return nullptr;
  }

  std::string patched(text);
  // Each round closes one unclosed <Target> (the thesis listing needs one). Past the bound the
  // file is refused: a hostile file must not cost thousands of re-parses, and the tree of a
  // failed parse is never used.
  for (std::size_t round = 0;; ++round) {
    doc->buffer_ = patched;
    const pugi::xml_parse_result result =
        doc->doc_.load_buffer_inplace(doc->buffer_.data(), doc->buffer_.size(), pugi::parse_default,
                                      pugi::encoding_auto);
    if (result) break;
    if (result.status == pugi::status_end_element_mismatch) {
      if (const pugi::xml_node target = unclosed_target(doc->doc_)) {
        const std::ptrdiff_t name_offset = target.name() - doc->buffer_.data();
        const std::size_t end =
            name_offset > 0 ? start_tag_end(patched, static_cast<std::size_t>(name_offset))
                            : std::string_view::npos;
        if (end != std::string_view::npos && end > 0 && patched[end - 1] != '/') {
          if (round == kMaxRecoveredTargets) {
            sink.error(doc->line_of_offset(name_offset),
                       "malformed XML: more than " + std::to_string(kMaxRecoveredTargets) +
                           " unclosed <Target> elements (only a few are recovered, as in the "
                           "thesis' sampleTask listing)");
            return nullptr;
          }
          sink.warn(doc->line_of_offset(name_offset),
                    "<Target> is not closed; treated as empty, as in the thesis' sampleTask listing");
          patched.insert(end, "/");  // no newline inserted: line numbers stay those of the file
          continue;
        }
      }
    }
    std::string message;
    if (result.status == pugi::status_end_element_mismatch) {
      message = describe_mismatch(patched, doc->buffer_.data(), doc->doc_, result.offset,
                                  [&](std::ptrdiff_t off) { return doc->line_of_offset(off); });
    }
    sink.error(doc->line_of_offset(result.offset), message.empty() ? describe(result) : message);
    return nullptr;
  }

  int roots = 0;
  for (pugi::xml_node child : doc->doc_.children()) {
    if (child.type() != pugi::node_element) continue;
    if (++roots == 2) {
      sink.error(doc->line_of(child), std::string("more than one root element (second is <") +
                                          child.name() + ">)");
      return nullptr;
    }
  }
  if (roots == 0) {
    sink.error(1, "malformed XML: no root element");
    return nullptr;
  }
  return doc;
}

pugi::xml_node ParsedXml::root() const { return doc_.document_element(); }

int ParsedXml::line_of_offset(std::ptrdiff_t offset) const {
  if (offset < 0) return 0;
  const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(),
                                   static_cast<std::size_t>(offset));
  return static_cast<int>(it - line_starts_.begin());
}

int ParsedXml::line_of(pugi::xml_node node) const {
  // Names point into buffer_ (parsed in place); a converted encoding would put them elsewhere.
  const char* name = node.name();
  const char* begin = buffer_.data();
  if (name >= begin && name < begin + buffer_.size()) return line_of_offset(name - begin);
  return 0;
}

int ParsedXml::line_of(pugi::xml_attribute attr, pugi::xml_node owner) const {
  const char* name = attr.name();
  const char* begin = buffer_.data();
  if (name >= begin && name < begin + buffer_.size()) return line_of_offset(name - begin);
  return line_of(owner);
}

// ---- Element -------------------------------------------------------------------------------

Element::Element(const ParsedXml& doc, Sink& sink, pugi::xml_node node)
    : doc_(doc), sink_(sink), node_(node), line_(doc.line_of(node)) {
  std::unordered_set<std::string_view> seen;  // hash set: hostile files carry 100000s of attributes
  for (pugi::xml_attribute a : node_.attributes()) {
    if (!seen.insert(a.name()).second) {
      sink_.error(doc_.line_of(a, node_),
                  std::string("attribute '") + a.name() + "' of " + tag() + " is given twice");
    }
  }
}

Element::~Element() {
  for (pugi::xml_attribute a : node_.attributes()) {
    if (read_.insert(a.name()).second) {  // a duplicated unknown attribute is reported once
      sink_.warn(doc_.line_of(a, node_),
                 std::string("unknown attribute '") + a.name() + "' of " + tag() + " (ignored)");
    }
  }
}

pugi::xml_attribute Element::get(const char* name) {
  read_.insert(name);
  return node_.attribute(name);
}

int Element::attr_line(const char* name) {
  const pugi::xml_attribute a = node_.attribute(name);
  return a ? doc_.line_of(a, node_) : line_;
}

void Element::missing(const char* name) {
  sink_.error(line_, tag() + " needs attribute '" + name + "'");
}

void Element::error(const char* attr, const std::string& message) {
  sink_.error(attr ? attr_line(attr) : line_, message);
}
void Element::warn(const char* attr, const std::string& message) {
  sink_.warn(attr ? attr_line(attr) : line_, message);
}

bool Element::has(const char* name) { return static_cast<bool>(get(name)); }

std::string Element::text(const char* name, bool required) {
  const pugi::xml_attribute a = get(name);
  if (!a) {
    if (required) missing(name);
    return {};
  }
  return a.value();
}

std::optional<std::string> Element::optional_text(const char* name) {
  const pugi::xml_attribute a = get(name);
  if (!a || blank(a.value())) return std::nullopt;
  return std::string(a.value());
}

std::optional<Id> Element::id(const char* name, bool required) {
  const pugi::xml_attribute a = get(name);
  if (!a || blank(a.value())) {  // "Some of the ID attributes in the code can be undefined" (§6.2.1)
    if (required) missing(name);
    return std::nullopt;
  }
  const auto v = Value::parse(ValueType::Integer, a.value());
  if (!v || *v->as_int() < 0) {
    error(name, std::string("attribute '") + name + "' of " + tag() +
                    " must be a non-negative integer id, got " + quote(a.value()));
    return std::nullopt;
  }
  return v->as_int();
}

std::optional<int> Element::integer(const char* name, bool required) {
  const pugi::xml_attribute a = get(name);
  if (!a || blank(a.value())) {
    if (required) missing(name);
    return std::nullopt;
  }
  const auto v = Value::parse(ValueType::Integer, a.value());
  if (!v || *v->as_int() < -2147483647 || *v->as_int() > 2147483647) {
    error(name, std::string("attribute '") + name + "' of " + tag() +
                    " must be an integer, got " + quote(a.value()));
    return std::nullopt;
  }
  return static_cast<int>(*v->as_int());
}

std::optional<double> Element::number(const char* name, bool required) {
  const pugi::xml_attribute a = get(name);
  if (!a || blank(a.value())) {
    if (required) missing(name);
    return std::nullopt;
  }
  const auto v = Value::parse(ValueType::Double, a.value());
  if (!v) {
    error(name, std::string("attribute '") + name + "' of " + tag() +
                    " must be a number, got " + quote(a.value()));
    return std::nullopt;
  }
  return v->as_double();
}

bool Element::flag(const char* name, bool fallback) {
  const pugi::xml_attribute a = get(name);
  if (!a || blank(a.value())) return fallback;
  const std::string v = lower(a.value());
  if (v == "1" || v == "true") return true;
  if (v == "0" || v == "false") return false;
  error(name, std::string("attribute '") + name + "' of " + tag() + " must be 0 or 1, got " +
                  quote(a.value()));
  return fallback;
}

std::vector<double> Element::number_list(const char* name) {
  const pugi::xml_attribute a = get(name);
  if (!a) return {};
  auto list = parse_number_list(a.value());
  if (!list) {
    error(name, std::string("attribute '") + name + "' of " + tag() +
                    " must be a list of numbers separated by commas, got " + quote(a.value()));
    return {};
  }
  return *list;
}

std::optional<ValueType> Element::value_type(const char* name) {
  const pugi::xml_attribute a = get(name);
  if (!a) return ValueType::Unknown;
  auto type = parse_value_type(a.value());
  if (!type) {
    error(name, std::string("type ") + quote(a.value()) + " of " + tag() +
                    " is not one of Double, Float, Integer, Int, String, Unknown");
  }
  return type;
}

std::vector<pugi::xml_node> Element::children(std::initializer_list<const char*> known) {
  std::vector<pugi::xml_node> out;
  for (pugi::xml_node child : node_.children()) {
    switch (child.type()) {
      case pugi::node_element: {
        const bool ok = std::any_of(known.begin(), known.end(),
                                    [&](const char* k) { return std::strcmp(k, child.name()) == 0; });
        if (ok) {
          out.push_back(child);
        } else {
          sink_.warn(doc_.line_of(child), std::string("unknown tag <") + child.name() + "> in " +
                                              tag() + " (ignored)");
        }
        break;
      }
      case pugi::node_pcdata:
      case pugi::node_cdata:
        if (!blank(child.value())) {
          sink_.warn(line_, "unexpected text " + quote(child.value()) + " in " + tag() + " (ignored)");
        }
        break;
      default: break;  // comments, processing instructions
    }
  }
  return out;
}

// ---- files ---------------------------------------------------------------------------------

std::optional<std::string> read_file(const std::filesystem::path& file, Sink& sink) {
  return read_file(file, sink, kMaxFileBytes);
}

std::optional<std::string> read_file(const std::filesystem::path& file, Sink& sink, std::size_t max_bytes) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(file, ec);
  if (status.type() == std::filesystem::file_type::not_found ||
      ec == std::errc::no_such_file_or_directory || ec == std::errc::not_a_directory) {
    sink.error(0, "file not found");
    return std::nullopt;
  }
  if (ec) {
    sink.error(0, "cannot read file: " + ec.message());
    return std::nullopt;
  }
  if (status.type() != std::filesystem::file_type::regular) {
    sink.error(0, "not a regular file");
    return std::nullopt;
  }
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) {
    sink.error(0, "cannot read file: " + ec.message());
    return std::nullopt;
  }
  if (size > max_bytes) {
    sink.error(0, "file is too large (" + std::to_string(size) + " bytes; the limit is " +
                      std::to_string(max_bytes) + ")");
    return std::nullopt;
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    sink.error(0, std::string("cannot read file: ") + std::strerror(errno));
    return std::nullopt;
  }
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

}  // namespace actionpool::proto::xml_detail

namespace actionpool::proto {

std::optional<std::string> read_input_file(const std::filesystem::path& file, std::size_t max_bytes,
                                           Diagnostics& diagnostics) {
  xml_detail::Sink sink(file.string(), diagnostics);
  return xml_detail::read_file(file, sink, max_bytes);
}

}  // namespace actionpool::proto
