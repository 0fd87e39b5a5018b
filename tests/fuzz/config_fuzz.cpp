// libFuzzer target for the study's config-file check and the key parsers
// (soaring/study/text.hpp): any input either passes or is rejected with
// soaring::invalid_argument; no crash, hang, leak or sanitizer report; and
// the accepted numbers round-trip through their decimal text.
// Built and run by tests/fuzz/run.sh (clang's libFuzzer, Debian
// libclang-rt-14-dev); .ci/run runs it for 30 s.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

#include "soaring/study/text.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();  // a broken invariant: libFuzzer reports the input
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace st = soaring::detail::study;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    st::check_config_text(text, "fuzz.toml");
    // Accepted: every line is blank, a comment or has a '=' after a key.
    for (const std::string& line : st::split(text, '\n')) {
      const std::string t = st::trim(line);
      check(t.empty() || t.front() == '#' || t.find('=') != std::string::npos);
    }
  } catch (const soaring::invalid_argument& e) {
    check(!e.parameter().empty());
  }
  for (const std::string& line : st::split(text, '\n')) {
    try {
      const long long v = st::parse_integer("fields", line, -1000, 1000);
      check(v >= -1000 && v <= 1000);
      // Round trip: the value written in decimal parses back to itself.
      check(st::parse_integer("fields", std::to_string(v), -1000, 1000) == v);
    } catch (const soaring::invalid_argument& e) {
      check(e.parameter() == "fields");
    }
    if (const auto v = st::parse_double(line)) {
      check(!st::trim(line).empty());
      // Round trips: the shortest text (config.toml, task ids) and the
      // result files' 17 digits give back the same double (NaN stays NaN;
      // csv_number writes it as the empty field).
      const auto same = [&](const std::optional<double>& back) {
        return back.has_value() && (std::isnan(*v) ? std::isnan(*back) : *back == *v);
      };
      check(same(st::parse_double(st::shortest(*v))));
      check(std::isnan(*v) ? st::csv_number(*v).empty() : same(st::parse_double(st::csv_number(*v))));
    }
  }
  return 0;
}
