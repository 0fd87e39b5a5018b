// soaring::study::read_command_line: the study program's command line and
// --config files read and checked as cli() does, with nothing run or
// written (soaring/study/cli.hpp).

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "soaring/study/cli.hpp"
#include "soaring/study/files.hpp"
#include "support.hpp"

using namespace soaring::study;
namespace fs = std::filesystem;

namespace {

CommandLine read(std::vector<std::string> args, std::string& messages) {
  args.insert(args.begin(), "study");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return read_command_line(static_cast<int>(args.size()), argv.data(), &messages);
}

}  // namespace

TEST_CASE("read_command_line: the configuration of the flags and the file, nothing run") {
  const soaring::test::TempDir dir;
  const fs::path out = dir.path / "out";
  const fs::path file = dir.path / "run.toml";
  std::ofstream(file) << "fields = 3\ntau-c = [16, \"inf\"]\n";
  std::string messages;
  const CommandLine c = read({"--config", file.string(), "--gliders", "4", "--out", out.string(),
                              "--resume"},
                             messages);
  REQUIRE_FALSE(c.exit_code.has_value());
  CHECK(messages.empty());
  CHECK(c.config.fields == 3);   // from the file
  CHECK(c.config.gliders == 4);  // from the flag
  CHECK(c.config.tau_c.size() == 2);
  CHECK(c.config.out == out);
  CHECK_FALSE(fs::exists(out));  // nothing written
  // The configuration's config.toml reads back as the same configuration.
  const fs::path again = dir.path / "again.toml";
  std::ofstream(again) << to_toml(c.config);
  std::string more;
  const CommandLine back = read({"--config", again.string()}, more);
  REQUIRE_FALSE(back.exit_code.has_value());
  CHECK(back.config.fields == 3);
  CHECK(back.config.gliders == 4);
  CHECK(back.config.tau_c == c.config.tau_c);
}

TEST_CASE("read_command_line: a refused key is one line naming it; --help is exit 0") {
  struct Case {
    std::vector<std::string> args;
    const char* names;
  };
  const std::vector<Case> cases = {
      {{"--fields", "1e3"}, "fields"},
      {{"--threads", "100000"}, "threads"},
      {{"--kinds", "random,,full"}, "kinds"},
      {{"--series", "2"}, "series"},
      {{"--gliders", "2", "--gliders", "3"}, "gliders"},
      {{"--batch", "65"}, "batch"},
      {{"--no-such-key", "1"}, "no-such-key"},
  };
  for (const Case& k : cases) {
    CAPTURE(k.names);
    std::string messages;
    const CommandLine c = read(k.args, messages);
    REQUIRE(c.exit_code.has_value());
    CHECK(*c.exit_code == 2);
    CHECK(messages.find(k.names) != std::string::npos);
    CHECK(messages.find('\n') == messages.size() - 1);  // one line
  }
  std::string messages;
  const CommandLine help = read({"--help"}, messages);
  REQUIRE(help.exit_code.has_value());
  CHECK(*help.exit_code == 0);
}
