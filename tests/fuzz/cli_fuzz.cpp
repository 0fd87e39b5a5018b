// libFuzzer target for the study program's command line: the input, split
// at NUL bytes, is argv after "study", read by the same parser and checks as
// the program (soaring::study::read_command_line: the flags, the --config
// files, every key), with nothing run or written. Invariants:
//   - the exit code is 0 (--help) or 2 (refused), or there is none (accepted);
//   - a refusal is said in one line, and an acceptance says nothing;
//   - an accepted configuration's config.toml (to_toml) read back with
//     --config gives the same configuration (the same key lines).
// Built and run by tests/fuzz/run.sh with the study's library compiled in;
// .ci/run runs it for 30 s.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>
#include <unistd.h>
#include <vector>

#include "soaring/study/cli.hpp"
#include "soaring/study/files.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();  // a broken invariant: libFuzzer reports the input
}

soaring::study::CommandLine read(std::vector<std::string> args, std::string& messages) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return soaring::study::read_command_line(static_cast<int>(args.size()), argv.data(), &messages);
}

// The key lines of a config.toml (its comments hold the run settings).
std::string key_lines(const std::string& toml) {
  std::string out;
  std::size_t start = 0;
  while (start < toml.size()) {
    std::size_t end = toml.find('\n', start);
    if (end == std::string::npos) end = toml.size();
    const std::string line = toml.substr(start, end - start);
    if (!line.empty() && line.front() != '#') out += line + "\n";
    start = end + 1;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> args{"study"};
  std::size_t start = 0;
  while (start <= text.size() && args.size() <= 64) {
    std::size_t end = text.find('\0', start);
    if (end == std::string_view::npos) end = text.size();
    args.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  std::string messages;
  const soaring::study::CommandLine c = read(args, messages);
  if (c.exit_code) {
    check(*c.exit_code == 0 || *c.exit_code == 2);
    if (*c.exit_code == 2) {
      check(!messages.empty() && messages.find('\n') == messages.size() - 1);
    }
    return 0;
  }
  check(messages.empty());
  // The round trip through config.toml.
  const std::string toml = soaring::study::to_toml(c.config);
  static const std::string path = "/tmp/soaring_cli_fuzz_" + std::to_string(getpid()) + ".toml";
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << toml;
  }
  std::string again;
  const soaring::study::CommandLine back = read({"study", "--config", path}, again);
  if (back.exit_code) std::fprintf(stderr, "config.toml refused: %s\n%s", again.c_str(), toml.c_str());
  check(!back.exit_code && again.empty());
  check(key_lines(soaring::study::to_toml(back.config)) == key_lines(toml));
  return 0;
}
