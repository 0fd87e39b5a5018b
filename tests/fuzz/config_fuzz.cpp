// libFuzzer target for the study's config-file check and the key parsers
// (soaring/study/text.hpp): any input either passes or is rejected with
// soaring::invalid_argument; no crash, hang, leak or sanitizer report.
// Built and run by tests/fuzz/run.sh (clang's libFuzzer, Debian
// libclang-rt-14-dev); .ci/run runs it for 30 s.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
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
    } catch (const soaring::invalid_argument& e) {
      check(e.parameter() == "fields");
    }
    (void)st::parse_double(line);
  }
  return 0;
}
