// Private helpers for the small text formats of Cornell (rectangle files, PCD point clouds, z.txt):
// whole-file reading, lines split on LF with CR and trailing blanks removed, strict numbers.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace vqgrasp::data::detail {

/// The whole file; FileError naming the path when it cannot be opened.
std::string read_text_file(const std::filesystem::path& path);

/// Lines split on '\n', each without its '\r' and trailing spaces or tabs (line i is line i + 1 of
/// the file). A final newline does not start an extra line.
std::vector<std::string_view> split_lines(std::string_view text);

/// Whitespace-separated tokens of one line.
std::vector<std::string_view> split_tokens(std::string_view line);

/// Parses a whole token as a number (integers, decimals, exponents, "NaN", "inf"), whatever the
/// locale; false when any character is left over.
bool parse_number(std::string_view token, double& value);

}  // namespace vqgrasp::data::detail
