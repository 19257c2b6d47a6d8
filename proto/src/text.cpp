#include "actionpool/proto/text.hpp"

namespace actionpool::proto {

namespace {

// Length of the valid UTF-8 sequence at s[i], or 0 (RFC 3629: no overlongs, no surrogates,
// nothing above U+10FFFF).
std::size_t sequence_at(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char c = b(0);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xbf;
  if (c >= 0xc2 && c <= 0xdf) n = 2;
  else if (c == 0xe0) n = 3, lo = 0xa0;
  else if (c == 0xed) n = 3, hi = 0x9f;
  else if (c >= 0xe1 && c <= 0xef) n = 3;
  else if (c == 0xf0) n = 4, lo = 0x90;
  else if (c >= 0xf1 && c <= 0xf3) n = 4;
  else if (c == 0xf4) n = 4, hi = 0x8f;
  else return 0;
  if (i + n > s.size()) return 0;
  if (b(1) < lo || b(1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (b(k) < 0x80 || b(k) > 0xbf) return 0;
  return n;
}

}  // namespace

std::optional<std::string> text_problem(std::string_view text, bool control) {
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == 0) return "contains a NUL byte (at byte " + std::to_string(i) + ")";
    if (!control && (c < 0x20 || c == 0x7f) && c != '\t' && c != '\n' && c != '\r')
      return "contains a control character (at byte " + std::to_string(i) + ")";
    const std::size_t n = sequence_at(text, i);
    if (n == 0) return "is not valid UTF-8 (at byte " + std::to_string(i) + ")";
    i += n;
  }
  return std::nullopt;
}

std::size_t utf8_length(std::string_view text) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < text.size(); ++count) {
    const std::size_t n = sequence_at(text, i);
    i += n == 0 ? 1 : n;
  }
  return count;
}

std::optional<std::string> check_text_field(std::string_view field, std::string_view text, std::size_t max_chars,
                                            bool may_be_empty) {
  if (auto why = text_problem(text)) return std::string(field) + " " + *why;
  const std::size_t n = utf8_length(text);
  if ((!may_be_empty && n == 0) || n > max_chars)
    return std::string(field) + " must have " + (may_be_empty ? "0" : "1") + " to " + std::to_string(max_chars) +
           " characters (has " + std::to_string(n) + ")";
  return std::nullopt;
}

}  // namespace actionpool::proto
