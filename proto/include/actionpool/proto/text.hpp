#pragma once
// Text every store and loader accepts: valid UTF-8 without NUL (a NUL truncates silently in C
// strings and PostgreSQL; "goto\0evil" must not become "goto"). Lengths count characters
// (code points), not bytes, so 100 CJK characters are 100.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace actionpool::proto {

// Why `text` is not acceptable (NUL byte, invalid UTF-8, with the byte offset), or nullopt.
// control = false also refuses the C0 control characters other than tab, newline and return.
std::optional<std::string> text_problem(std::string_view text, bool control = true);

// Code points in valid UTF-8 (each invalid byte counts as one).
std::size_t utf8_length(std::string_view text);

// "<field> ..." for a field that must be valid text of 1 (or 0 when may_be_empty) to max_chars
// characters; nullopt when it is.
std::optional<std::string> check_text_field(std::string_view field, std::string_view text, std::size_t max_chars,
                                            bool may_be_empty = false);

}  // namespace actionpool::proto
