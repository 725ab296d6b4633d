#pragma once
// Text forms shared by the configuration dump, the metrics files and the plots.
#include <cstddef>
#include <string>
#include <string_view>

namespace spd::cli {

// Shortest text that reads back as the same double ("0.001", "1e-08", "3"); "nan", "inf",
// "-inf" for the non-finite values.
std::string format_double(double value);
// Four significant digits ("0.0123", "1.235e+05"), for log lines and reports; the metrics
// files keep every digit (format_double).
std::string format_significant(double value);
// A TOML basic string: quotes, backslash escapes, \uXXXX for control characters.
std::string toml_quote(std::string_view text);
// A JSON string literal (same escapes as TOML's basic strings; they coincide).
std::string json_quote(std::string_view text);
// The offset of the first byte where `text` stops being UTF-8 (RFC 3629: no overlong forms,
// surrogates or code points above U+10FFFF), or std::string_view::npos when all of it is.
// TOML, the stored configuration, holds UTF-8 text only.
std::size_t invalid_utf8_at(std::string_view text);

}  // namespace spd::cli
