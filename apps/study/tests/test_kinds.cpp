// Glider kinds (soaring/study/kinds.hpp): the registry's checks, a kind
// registered by a user flown through run_task with a physical oracle, and
// the built-in variants against the kinds they vary.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "soaring/study/study.hpp"
#include "support.hpp"

using namespace soaring;
using namespace soaring::study;

namespace {

std::string rejected_key(auto&& f) {
  try {
    f();
  } catch (const soaring::invalid_argument& e) {
    return e.parameter();
  }
  return "";
}

// A pilot that never banks: the straight glide.
template <Dynamics D>
struct StraightPilot {
  using dynamics_type = D;
  void observe(double, const Vec3&, const Vec3&) noexcept {}
  [[nodiscard]] int decide(const typename D::State&, double, std::uint64_t) const noexcept {
    return 0;  // the "hold" move of the bank control
  }
};

struct StraightKind {
  static constexpr const char* name = "test-straight";
  static constexpr const char* column = "straight";
  static constexpr const char* description = "never banks (test)";
  static constexpr bool uses_memory = false;
  template <Dynamics D>
  static void build(TaskGliders<D>& task) {
    for (int g = 0; g < task.count(); ++g)
      task.add(StraightPilot<D>{});
  }
};

// Adds one glider too few.
struct ShortKind {
  static constexpr const char* name = "test-short";
  static constexpr const char* column = "short";
  static constexpr const char* description = "adds too few gliders (test)";
  static constexpr bool uses_memory = false;
  template <Dynamics D>
  static void build(TaskGliders<D>& task) {
    for (int g = 0; g + 1 < task.count(); ++g)
      task.add(StraightPilot<D>{});
  }
};

// Registered once per process (the registry refuses a second registration).
void register_test_kinds() {
  static const bool done = [] {
    register_glider_kind<StraightKind>();
    register_glider_kind<ShortKind>();
    return true;
  }();
  (void)done;
}

StudyConfig tiny() {
  StudyConfig c = StudyConfig::paper();
  c.n = 8;
  c.gliders = 2;
  c.fields = 1;
  c.duration = 6.0;
  c.t0 = 2.0;
  c.t1 = 6.0;
  c.planner.playouts = 40;
  c.planner.depth = 4;
  c.tau_c = {16.0};
  c.memory_s = {2.0};
  return c;
}

TaskResult run_one(const StudyConfig& c, std::string_view kind) {
  for (const Task& t : tasks(c))
    if (t.configuration.kind == kind)
      return run_task(c, t);
  FAIL("no task of kind " << kind);
  return {};
}

}  // namespace

TEST_CASE("glider kinds: the built-in kinds, and the registry's checks name the key 'kinds'") {
  const std::vector<std::string> names = glider_kind_names();
  for (const char* k : {"random", "partial", "full", "partial-lattice", "full-scalar"})
    CHECK(std::find(names.begin(), names.end(), k) != names.end());
  CHECK(find_glider_kind("partial").uses_memory);
  CHECK(find_glider_kind("partial-lattice").uses_memory);
  CHECK_FALSE(find_glider_kind("full-scalar").uses_memory);
  CHECK(rejected_key([] { (void)find_glider_kind("greedy"); }) == "kinds");

  GliderKind copy = find_glider_kind("random");
  CHECK(rejected_key([&] { register_glider_kind(copy); }) == "kinds");  // taken
  for (const char* bad : {"", "Random", "two words", "-lead", "trail-", "a_b"}) {
    GliderKind k = copy;
    k.name = bad;
    CAPTURE(bad);
    CHECK(rejected_key([&] { register_glider_kind(k); }) == "kinds");
  }
  GliderKind no_build = copy;
  no_build.name = "test-no-build";
  no_build.build_sailplane = nullptr;
  CHECK(rejected_key([&] { register_glider_kind(no_build); }) == "kinds");
  CHECK(rejected_key([] { (void)find_glider_kind("test-no-build"); }) == "kinds");

  StudyConfig c = tiny();
  c.kinds = {"random", "greedy"};
  CHECK(rejected_key([&] { c.validate(); }) == "kinds");
}

TEST_CASE("glider kinds: a registered kind flies through run_task; in still air its straight "
          "glide sinks at the steady 0.6645 m/s") {
  register_test_kinds();
  StudyConfig c = tiny();
  c.sigma = 0.0;  // still air
  c.duration = 300.0;
  c.t0 = 200.0;
  c.t1 = 300.0;
  c.kinds = {"random", "test-straight", "full"};
  CHECK_NOTHROW(c.validate());
  REQUIRE(configurations(c).size() == 3);
  CHECK(configurations(c)[1].id() == "tau16_test-straight");
  const TaskResult r = run_one(c, "test-straight");
  REQUIRE(r.gliders.size() == 2);
  for (const GliderResult& g : r.gliders) {
    // Steady straight glide of c_L = 1, c_D = 1/15 at v_c = 10 m/s:
    // sink 0.6645 m/s (docs/model.md#check-values). The start (level,
    // 10 m/s) relaxes by a damped phugoid with a time constant of a few
    // seconds; by t = 200 s what is left is far below 1e-4 m/s.
    CHECK(g.climb == doctest::Approx(-0.6645).epsilon(1e-4 / 0.6645));
    CHECK(g.updraft == 0.0);  // no wind: no updraft term
  }

  // The kind's column in the tables, between random and full information.
  test::TempDir dir;
  c.out = dir.path;
  c.duration = 6.0;
  c.t0 = 2.0;
  c.t1 = 6.0;
  (void)prepare_output(c, false);
  for (const Task& t : tasks(c))
    write_task(c, run_task(c, t));
  const std::string tables = write_results(c);
  CHECK(tables.find("| tau_c | random | straight | full information |") != std::string::npos);
}

TEST_CASE("glider kinds: a kind that adds the wrong number of gliders is refused by name") {
  register_test_kinds();
  StudyConfig c = tiny();
  c.kinds = {"test-short"};
  CHECK(rejected_key([&] { (void)run_one(c, "test-short"); }) == "kinds");
}

TEST_CASE("glider kinds: full-scalar equals full in a frozen field and differs at tau_c = 16 s; "
          "partial-lattice differs from partial") {
  StudyConfig c = tiny();
  c.tau_c = {WindParams::frozen, 16.0};
  c.kinds = {"full", "full-scalar", "partial", "partial-lattice"};
  // The flights depend on the predictions only through the moves: long
  // enough, and with a horizon long enough (4 s) for the decays to differ,
  // that some move differs.
  c.duration = c.t1 = 40.0;
  c.planner.depth = 8;
  c.planner.playouts = 100;
  const auto results = [&](double tau, std::string_view kind) {
    for (const Task& t : tasks(c))
      if (t.configuration.kind == kind && t.configuration.tau_c == tau)
        return run_task(c, t).gliders;
    return std::vector<GliderResult>{};
  };
  // Frozen: K(0, s) = 1 and e^(-s / tau_n) = 1, so both predict the current
  // field and plan the same moves: the same numbers bit for bit.
  const auto full_frozen = results(WindParams::frozen, "full");
  REQUIRE(full_frozen.size() == 2);
  CHECK(full_frozen == results(WindParams::frozen, "full-scalar"));
  // Decaying: the two predictions differ, and so do the flights.
  CHECK(results(16.0, "full") != results(16.0, "full-scalar"));
  // Another prior, other predictions and other flights.
  const auto partial = results(16.0, "partial");
  REQUIRE(partial.size() == 2);
  CHECK(partial != results(16.0, "partial-lattice"));
}
