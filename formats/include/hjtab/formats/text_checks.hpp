// Checks on text that comes from files (JSON metadata, axis and parameter names) before it is
// parsed or printed: bounded JSON nesting, UTF-8 names, control characters escaped for terminals.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace hjtab::formats {

// Deepest JSON nesting of arrays and objects a file may hold (METADATA, sidecars, descriptions).
inline constexpr std::size_t kMaxJsonDepth = 64;

// Throws hjtab::Error (kFormat) "<where>: JSON nested deeper than 64 levels (at byte N)" before a
// parser or a printer recurses that deep. Brackets inside strings do not count.
void check_json_depth(std::string_view text, const std::string& where);

// Throws kFormat "<where> is not UTF-8 text (byte 0xNN at offset K)" for invalid UTF-8.
void check_utf8(std::string_view text, const std::string& where);

// `text` with control characters (and DEL) written as \xNN, for printing to a terminal.
std::string printable(std::string_view text);

// At most `max_bytes` of `text`, and a note of how many bytes were left out.
std::string clipped(const std::string& text, std::size_t max_bytes);

}  // namespace hjtab::formats
