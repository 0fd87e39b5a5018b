// Atomic result files (soaring/io/csv.hpp): a file is complete or absent.

#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#if __has_include(<sys/resource.h>)
#include <sys/resource.h>
#define SOARING_TEST_HAVE_RLIMIT 1
#endif

#include "soaring/io/csv.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using namespace soaring;

namespace {

using test::TempDir;

std::string read_file(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("CsvWriter: rows go to .partial, commit() renames the whole file into place") {
  TempDir tmp;
  const fs::path path = tmp.path / "sub" / "out.csv";  // parent created
  CsvWriter w(path, "a_m,b_s");
  w.row(1, 2.5);
  w.flush();
  CHECK(!fs::exists(path));
  CHECK(read_file(path.string() + ".partial") == "a_m,b_s\n1,2.5\n");
  w.row(-3, "x");
  w.commit();
  CHECK(w.committed());
  CHECK(read_file(path) == "a_m,b_s\n1,2.5\n-3,x\n");
  CHECK(!fs::exists(path.string() + ".partial"));
}

TEST_CASE("write_file_atomically: the old file stays whole until the new one is complete") {
  TempDir tmp;
  const fs::path path = tmp.path / "tables.md";
  write_file_atomically(path, "first\n");
  CHECK(read_file(path) == "first\n");
  {
    AtomicFile f(path);
    f.stream() << "second";
    f.flush();
    CHECK(read_file(path) == "first\n");  // not yet replaced
    f.commit();
  }
  CHECK(read_file(path) == "second");
}

TEST_CASE("AtomicFile: an unwritable path is rejected naming it") {
  std::string parameter;
  try {
    AtomicFile f("/proc/soaring_forbidden/x.csv");
  } catch (const soaring::invalid_argument& e) {
    parameter = e.parameter();
  }
  CHECK(parameter == "output path");
}

TEST_CASE("AtomicFile: a failed write makes commit() throw and leaves the target as it was") {
#if defined(SOARING_TEST_HAVE_RLIMIT) && defined(RLIMIT_FSIZE) && defined(SIGXFSZ)
  TempDir tmp;
  const fs::path path = tmp.path / "task.csv";
  write_file_atomically(path, "previous\n");
  // Files limited to 4 KiB with SIGXFSZ ignored: write() fails with EFBIG,
  // as it fails with ENOSPC on a full disk.
  rlimit saved{};
  REQUIRE(getrlimit(RLIMIT_FSIZE, &saved) == 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 4096;
  REQUIRE(setrlimit(RLIMIT_FSIZE, &small) == 0);
  bool threw = false;
  std::string what;
  try {
    CsvWriter w(path, "glider,climb_mps");
    for (int i = 0; i < 2000; ++i) w.row(i, 0.123456789);  // ~26 kB
    w.commit();
  } catch (const std::runtime_error& e) {
    threw = true;
    what = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  CHECK(threw);
  CHECK(what.find("task.csv.partial") != std::string::npos);
  CHECK(read_file(path) == "previous\n");
#else
  MESSAGE("no RLIMIT_FSIZE on this platform");
#endif
}
