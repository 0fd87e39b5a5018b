#pragma once
// The text side of the study: splitting and trimming, whole-string numbers,
// integer keys written in digits, the line-by-line check of a --config file
// (a key given twice, malformed lines, unclosed lists or quotes), and the
// number formats of its files. Standard library only (and the library's
// error type), so that the fuzz target (tests/fuzz/config_fuzz.cpp) builds
// it alone.

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "soaring/core/errors.hpp"

namespace soaring::detail::study {

inline std::vector<std::string> split(std::string_view s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t p = s.find(sep, start);
    out.emplace_back(s.substr(start, p == std::string_view::npos ? s.npos : p - start));
    if (p == std::string_view::npos)
      break;
    start = p + 1;
  }
  return out;
}

inline std::string trim(std::string_view s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string_view::npos)
    return {};
  const auto b = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(a, b - a + 1));
}

// The whole string as a double (no trailing characters); nullopt otherwise.
inline std::optional<double> parse_double(std::string_view s) {
  const std::string t = trim(s);
  if (t.empty())
    return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size())
    return std::nullopt;
  return v;
}

// The integer value of `key` written in decimal digits with an optional
// sign ("1000", "-1"; not "1e3", "1000.0" or "10 00"), in [lo, hi]; throws
// invalid_argument naming the key, the text and what is allowed.
inline long long parse_integer(std::string_view key, std::string_view text, long long lo,
                               long long hi) {
  const std::string t = trim(text);
  const std::string allowed = "an integer in [" + std::to_string(lo) + ", " +
                              std::to_string(hi) +
                              "] written in decimal digits (no exponent, no decimal point)";
  long long v = 0;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (!t.empty() && t[0] == '+')
    ++first;  // from_chars takes '-' only
  const auto r = std::from_chars(first, last, v);
  if (t.empty() || r.ec == std::errc::invalid_argument || r.ptr != last)
    detail::throw_invalid(key, t.empty() ? std::string("\"\"") : t, allowed);
  if (r.ec == std::errc::result_out_of_range || v < lo || v > hi)
    detail::throw_invalid(key, t, allowed);
  return v;
}

// `text` with its control characters (NUL included) written \xNN, so that
// a message quoting it is printed whole.
inline std::string printable(std::string_view text) {
  std::string out;
  for (const char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

// A boolean key: true / false (also yes / no, on / off, 1 / 0); anything
// else, "2" or "-1" included, is refused naming the key.
inline bool parse_bool(std::string_view key, std::string_view text) {
  const std::string t = trim(text);
  if (t == "true" || t == "yes" || t == "on" || t == "1")
    return true;
  if (t == "false" || t == "no" || t == "off" || t == "0")
    return false;
  detail::throw_invalid(key, t.empty() ? std::string("\"\"") : printable(t),
                        "true or false (or yes / no, on / off, 1 / 0)");
}

// The largest --config file read (bytes): a config is a few dozen lines.
inline constexpr std::uintmax_t max_config_bytes = 1 << 20;

// The text of a --config file: a regular file of at most max_config_bytes;
// else throws naming "config" (a missing file is reported by the parser).
inline std::string read_config_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    return {};
  if (!std::filesystem::is_regular_file(status))
    detail::throw_invalid("config", printable(path), "a regular file (not a device, pipe or directory)");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > max_config_bytes)
    detail::throw_invalid("config", printable(path) + " (" + std::to_string(size) + " bytes)",
                          "a file of at most " + std::to_string(max_config_bytes) + " bytes");
  std::ifstream f(path, std::ios::binary);
  std::string text(static_cast<std::size_t>(size), '\0');
  f.read(text.data(), static_cast<std::streamsize>(size));
  text.resize(static_cast<std::size_t>(f.gcount()));
  return text;
}

// Checks the text of a --config file before it is read (file: its name, for
// the messages): every line is blank, a comment (# ...), or
//   key = value    [# comment]
// with a key of letters, digits, '-' and '_' and a value that is a number, a
// word, a quoted string or a list [...] closed on the same line; no key is
// given twice. Throws invalid_argument naming the key (or the line) and what
// is wrong. What the keys mean is checked afterwards, key by key.
inline void check_config_text(std::string_view text, const std::string& file) {
  std::vector<std::pair<std::string, int>> seen;  // key, line
  int number = 0;
  for (const std::string& raw : split(text, '\n')) {
    ++number;
    const std::string where = file + " line " + std::to_string(number);
    // Cut a comment: a '#' outside quotes.
    std::string line;
    char quote = 0;
    for (const char ch : raw) {
      if (quote != 0) {
        if (ch == quote)
          quote = 0;
      } else if (ch == '"' || ch == '\'') {
        quote = ch;
      } else if (ch == '#') {
        break;
      }
      line += ch;
    }
    line = trim(line);
    if (line.empty())
      continue;
    std::string shown = "'";  // (appended: GCC 12 -O3 warns wrongly on "'" + std::string)
    shown += printable(trim(raw));
    shown += "' (";
    shown += where;
    shown += ")";
    if (quote != 0)
      detail::throw_invalid("config", shown, "a value whose quotes are closed on its line");
    if (raw.find('\0') != std::string::npos)
      detail::throw_invalid("config", shown, "text without NUL bytes");
    const auto eq = line.find('=');
    if (line.front() == '[' || eq == std::string::npos)
      detail::throw_invalid("config", shown,
                            "'key = value' lines, comments (#) and blank lines (no sections)");
    const std::string key = trim(std::string_view(line).substr(0, eq));
    const std::string value = trim(std::string_view(line).substr(eq + 1));
    const bool key_ok =
        !key.empty() && std::all_of(key.begin(), key.end(), [](char ch) {
          return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '-' || ch == '_';
        });
    if (!key_ok)
      detail::throw_invalid("config", shown, "a key of letters, digits, '-' and '_' before '='");
    if (value.empty())
      detail::throw_invalid(key, "nothing (" + where + ")", "a value after '='");
    if (value.front() == '=')
      detail::throw_invalid(key, printable(value) + " (" + where + ")",
                            "one '=' between the key and its value");
    if (value.front() == '[' || value.back() == ']') {
      int depth = 0;
      bool balanced = value.front() == '[' && value.back() == ']';
      char q = 0;
      for (std::size_t i = 0; i < value.size() && balanced; ++i) {
        const char ch = value[i];
        if (q != 0) {
          if (ch == q) q = 0;
        } else if (ch == '"' || ch == '\'') {
          q = ch;
        } else if (ch == '[') {
          ++depth;
        } else if (ch == ']') {
          if (--depth < 0 || (depth == 0 && i + 1 != value.size())) balanced = false;
        }
      }
      if (!balanced || depth != 0)
        detail::throw_invalid(key, value + " (" + where + ")",
                              "a list [a, b, ...] opened and closed on its line");
    }
    for (const auto& [k, at] : seen)
      if (k == key)
        detail::throw_invalid(key, "given twice (" + file + " lines " + std::to_string(at) +
                                       " and " + std::to_string(number) + ")",
                              "each key at most once in a config file");
    seen.emplace_back(key, number);
  }
}

// Shortest text that reads back to the same double ("16", "2.5", "inf"):
// used in ids, file names and config.toml, so they never depend on a
// printf precision.
inline std::string shortest(double v) {
  if (std::isinf(v))
    return v > 0 ? "inf" : "-inf";
  if (std::isnan(v))
    return "nan";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Full precision for result files ("%.17g" round-trips); missing (NaN) is an
// empty field.
inline std::string csv_number(double v) {
  if (std::isnan(v))
    return "";
  if (std::isinf(v))
    return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Ten significant digits: the time series (sub-micrometre at 1 km, and
// files 40% smaller than at full precision).
inline std::string series_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

inline std::string bytes_text(double b) {
  char buf[48];
  if (b >= 1e9)
    std::snprintf(buf, sizeof buf, "%.3g GB", b / 1e9);
  else if (b >= 1e6)
    std::snprintf(buf, sizeof buf, "%.3g MB", b / 1e6);
  else
    std::snprintf(buf, sizeof buf, "%.3g kB", b / 1e3);
  return buf;
}

inline std::string join(const std::vector<std::string>& v, std::string_view sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i)
      s += sep;
    s += v[i];
  }
  return s;
}

}  // namespace soaring::detail::study
