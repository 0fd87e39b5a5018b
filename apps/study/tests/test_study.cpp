// The study application's library (soaring/study/, docs/reproducing.md): configuration
// checks, tasks and seeds, the climb-rate and efficiency statistics, the
// summary files and tables, and the resume logic. The program-level tests
// (an interrupted and resumed sweep, MPI, bad command lines) are in
// apps/study/CMakeLists.txt.

#include <doctest/doctest.h>

#include <typeindex>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include "soaring/core/arithmetic.hpp"
#include "soaring/study/study.hpp"
#include "support.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

using namespace soaring;
using namespace soaring::study;
namespace fs = std::filesystem;

namespace {

using test::TempDir;

// The key named by the exception validate() throws ("" if none).
std::string rejected_key(const StudyConfig& c) {
  try {
    c.validate();
  } catch (const soaring::invalid_argument& e) {
    // The message names the key, too (that is what a user reads).
    CHECK(std::string(e.what()).find(e.parameter()) != std::string::npos);
    return e.parameter();
  }
  return "";
}

// Tiny sizes: an N = 8 field, a few gliders, a few seconds.
StudyConfig tiny(const fs::path& out = "unused") {
  StudyConfig c = StudyConfig::paper();
  c.n = 8;
  c.gliders = 2;
  c.fields = 2;
  c.duration = 6.0;
  c.t0 = 2.0;
  c.t1 = 6.0;
  c.planner.playouts = 40;
  c.planner.depth = 4;
  c.tau_c = {16.0, WindParams::frozen};
  c.memory_s = {2.0, 5.0};
  c.out = out;
  return c;
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);)
    out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE(
    "study presets: paper and reference set the decision interval, planner, initial state, scales, "
    "sigma") {
  const StudyConfig p = StudyConfig::from_preset("paper");
  CHECK(p.preset == "paper");
  CHECK(p.glider.decision_interval == 0.5);
  CHECK(p.planner.depth == 20);
  CHECK(p.planner.playouts == 10000);
  CHECK(p.initial == InitialCondition::paper);
  CHECK(p.glider.scales.gravity() == doctest::Approx(10.0));
  CHECK(p.sigma == 1.0);  // per component; the printed 0.5 m/s is --sigma 0.5
  CHECK(p.tau_c.size() == 5);
  CHECK(std::isinf(p.tau_c.back()));
  CHECK(p.memory_s == std::vector<double>{2, 5, 10, 15, 20, 25});
  CHECK(p.fields == 10);
  CHECK(p.gliders == 20);
  CHECK(p.duration == 500.0);
  CHECK(p.t0 == 200.0);
  CHECK(p.t1 == 500.0);
  CHECK_NOTHROW(p.validate());

  const StudyConfig r = StudyConfig::from_preset("reference");
  CHECK(r.preset == "reference");
  CHECK(r.glider.decision_interval == 1.0);
  CHECK(r.planner.depth == 12);
  CHECK(r.planner.playouts == 1000);
  CHECK(r.initial == InitialCondition::reference);
  CHECK(r.glider.scales.gravity() == doctest::Approx(9.80665));
  CHECK(r.glider.scales.length() == doctest::Approx(10.0));
  CHECK(r.sigma == 1.0);
  CHECK(r.wind(16.0, 1).scales.time == r.glider.scales.time);
  CHECK_NOTHROW(r.validate());

  try {
    (void)StudyConfig::from_preset("nonsense");
    FAIL("no exception");
  } catch (const soaring::invalid_argument& e) {
    CHECK(e.parameter() == "preset");
    CHECK(std::string(e.what()).find("paper or reference") != std::string::npos);
  }
}

TEST_CASE("study config: each bad value is rejected naming its key") {
  const StudyConfig good = tiny();
  CHECK(rejected_key(good) == "");
  struct Case {
    const char* name;
    void (*edit)(StudyConfig&);
    const char* key;
  };
  const Case cases[] = {
      {"fields 0", [](StudyConfig& c) { c.fields = 0; }, "fields"},
      {"fields -3", [](StudyConfig& c) { c.fields = -3; }, "fields"},
      {"gliders -1", [](StudyConfig& c) { c.gliders = -1; }, "gliders"},
      {"gliders 0", [](StudyConfig& c) { c.gliders = 0; }, "gliders"},
      {"duration 0", [](StudyConfig& c) { c.duration = 0.0; }, "duration"},
      {"duration -5", [](StudyConfig& c) { c.duration = -5.0; }, "duration"},
      {"duration off the step", [](StudyConfig& c) { c.duration = 6.01; }, "duration"},
      {"n 0", [](StudyConfig& c) { c.n = 0; }, "n"},
      {"n odd", [](StudyConfig& c) { c.n = 9; }, "n"},
      {"playouts 0", [](StudyConfig& c) { c.planner.playouts = 0; }, "playouts"},
      {"depth 0", [](StudyConfig& c) { c.planner.depth = 0; }, "depth"},
      {"depth -1", [](StudyConfig& c) { c.planner.depth = -1; }, "depth"},
      {"batch 0", [](StudyConfig& c) { c.planner.batch = 0; }, "batch"},
      {"batch 65", [](StudyConfig& c) { c.planner.batch = 65; }, "batch"},
      {"wind-grid negative", [](StudyConfig& c) { c.planner.wind_grid.spacing = -1.0; },
       "wind-grid"},
      {"sigma -1", [](StudyConfig& c) { c.sigma = -1.0; }, "sigma"},
      {"threads -1", [](StudyConfig& c) { c.threads = -1; }, "threads"},
      {"record interval 0", [](StudyConfig& c) { c.flight.record_interval = 0.0; },
       "record-interval"},
      {"record interval off the step", [](StudyConfig& c) { c.flight.record_interval = 0.07; },
       "record-interval"},
      {"t1 beyond the duration", [](StudyConfig& c) { c.t1 = 7.0; }, "t1"},
      {"t1 before t0", [](StudyConfig& c) { c.t1 = 1.0; }, "t1"},
      {"t0 negative", [](StudyConfig& c) { c.t0 = -1.0; }, "t0"},
      {"t0 off the record grid", [](StudyConfig& c) { c.t0 = 2.25; }, "t0"},
      {"empty tau-c", [](StudyConfig& c) { c.tau_c.clear(); }, "tau-c"},
      {"tau-c 0", [](StudyConfig& c) { c.tau_c = {0.0}; }, "tau-c"},
      {"tau-c negative",
       [](StudyConfig& c) {
         c.tau_c = {16.0, -32.0};
       },
       "tau-c"},
      {"tau-c twice",
       [](StudyConfig& c) {
         c.tau_c = {16.0, 16.0};
       },
       "tau-c"},
      {"empty memory", [](StudyConfig& c) { c.memory_s.clear(); }, "memory"},
      {"memory 0", [](StudyConfig& c) { c.memory_s = {0.0}; }, "memory"},
      {"memory not a whole number of samples", [](StudyConfig& c) { c.memory_s = {0.75}; },
       "memory"},
      {"memory too long", [](StudyConfig& c) { c.memory_s = {5000.0}; }, "memory"},
      {"empty kinds", [](StudyConfig& c) { c.kinds.clear(); }, "kinds"},
      {"kinds twice",
       [](StudyConfig& c) {
         c.kinds = {"full", "full"};
       },
       "kinds"},
      {"unknown preset", [](StudyConfig& c) { c.preset = "nonsense"; }, "preset"},
      {"sailplane-cd0 0", [](StudyConfig& c) { c.sailplane.zero_lift_drag = 0.0; },
       "sailplane-cd0"},
      {"sailplane-k negative", [](StudyConfig& c) { c.sailplane.induced_drag_factor = -0.01; },
       "sailplane-k"},
      {"wing-loading 0", [](StudyConfig& c) { c.sailplane.wing_loading = 0.0; }, "wing-loading"},
      {"sailplane-cl-min 0", [](StudyConfig& c) { c.sailplane.lift_coefficient_min = 0.0; },
       "sailplane-cl-min"},
      {"sailplane-cl-max below the min",
       [](StudyConfig& c) { c.sailplane.lift_coefficient_max = 0.2; }, "sailplane-cl-max"},
      {"sailplane-cl-max 5", [](StudyConfig& c) { c.sailplane.lift_coefficient_max = 5.0; },
       "sailplane-cl-max"},
      {"sailplane-cl-max off the 0.1 steps",
       [](StudyConfig& c) { c.sailplane.lift_coefficient_max = 1.35; }, "sailplane-cl-max"},
      {"box 0", [](StudyConfig& c) { c.box = 0.0; }, "box"},
      {"box 1e9", [](StudyConfig& c) { c.box = 1e9; }, "box"},
      {"box nan", [](StudyConfig& c) { c.box = std::nan(""); }, "box"},
      {"decision-interval 0", [](StudyConfig& c) { c.glider.decision_interval = 0.0; },
       "decision-interval"},
      {"decision-interval off the step",
       [](StudyConfig& c) { c.glider.decision_interval = 0.52; }, "decision-interval"},
      {"decision-interval 1 h", [](StudyConfig& c) { c.glider.decision_interval = 3600.0; },
       "decision-interval"},
      {"empty out", [](StudyConfig& c) { c.out = ""; }, "out"},
      {"duration 1e12 s", [](StudyConfig& c) { c.duration = 1e12; }, "duration"},
      {"fields beyond 10^6", [](StudyConfig& c) { c.fields = 2000000; }, "fields"},
      // 10^5 gliders x 2 x 10^6 rows x 2 x 112 B = 45 PB of tracks: beyond any
      // machine's memory.
      {"tracks beyond memory",
       [](StudyConfig& c) {
         c.gliders = 100000;
         c.duration = 1e6;
         c.t1 = 1e6;
       },
       "gliders"},
      // 10^6 fields x 10^5 gliders x 2 configurations x 48 B = 9.6 PB of results.
      {"results beyond memory",
       [](StudyConfig& c) {
         c.fields = 1000000;
         c.gliders = 100000;
         c.duration = 0.5;
         c.t0 = 0.0;
         c.t1 = 0.5;
       },
       "fields"},
  };
  for (const Case& k : cases) {
    CAPTURE(k.name);
    StudyConfig c = good;
    k.edit(c);
    CHECK(rejected_key(c) == k.key);
  }
}

TEST_CASE(
    "study lists: tau-c takes inf or frozen, kinds their names; empty lists and bad items name the "
    "key") {
  const std::vector<std::string> tau{"16,32", "inf", " frozen "};
  const auto t = parse_number_list(tau, "tau-c", true);
  REQUIRE(t.size() == 4);
  CHECK(t[0] == 16.0);
  CHECK(t[1] == 32.0);
  CHECK(std::isinf(t[2]));
  CHECK(std::isinf(t[3]));
  const auto key_of = [](auto&& f) {
    try {
      f();
    } catch (const soaring::invalid_argument& e) {
      return e.parameter();
    }
    return std::string();
  };
  const std::vector<std::string> empty_item{""};  // what "--memory ''" gives
  const std::vector<std::string> none;            // no items at all
  const std::vector<std::string> hole{"2,,5"};
  const std::vector<std::string> word{"ten"};
  CHECK(key_of([&] { (void)parse_number_list(empty_item, "memory", false); }) == "memory");
  CHECK(key_of([&] { (void)parse_number_list(none, "memory", false); }) == "memory");
  CHECK(key_of([&] { (void)parse_number_list(hole, "memory", false); }) == "memory");
  CHECK(key_of([&] { (void)parse_number_list(word, "memory", false); }) == "memory");
  const std::vector<std::string> inf_memory{"inf"};
  // "inf" is a number to strtod; as a memory it is caught by validate().
  StudyConfig c = tiny();
  c.memory_s = parse_number_list(inf_memory, "memory", false);
  CHECK(rejected_key(c) == "memory");

  const std::vector<std::string> kinds{"random,partial", "full"};
  CHECK(parse_kind_list(kinds) ==
        std::vector<std::string>{"random", "partial", "full"});
  const std::vector<std::string> bad_kind{"random,greedy"};
  CHECK(key_of([&] { (void)parse_kind_list(bad_kind); }) == "kinds");
  CHECK(key_of([&] { (void)parse_kind_list(empty_item); }) == "kinds");
}

TEST_CASE("study tasks: fixed order, stable ids, memory M = t_m / 0.5 s") {
  StudyConfig c = tiny();
  c.tau_c = {64.0, WindParams::frozen};
  c.memory_s = {2.0, 10.0};
  c.kinds = {"random", "partial", "full"};
  c.fields = 2;
  const auto confs = configurations(c);
  REQUIRE(confs.size() == 2 * 4);
  const auto all = tasks(c);
  REQUIRE(all.size() == 2 * 4 * 2);
  const std::vector<std::string> expected = {
      "tau64_random_f0",        "tau64_random_f1",        "tau64_partial_tm2_f0",
      "tau64_partial_tm2_f1",   "tau64_partial_tm10_f0",  "tau64_partial_tm10_f1",
      "tau64_full_f0",          "tau64_full_f1",          "frozen_random_f0",
      "frozen_random_f1",       "frozen_partial_tm2_f0",  "frozen_partial_tm2_f1",
      "frozen_partial_tm10_f0", "frozen_partial_tm10_f1", "frozen_full_f0",
      "frozen_full_f1"};
  std::set<std::string> ids;
  for (std::size_t i = 0; i < all.size(); ++i) {
    CHECK(all[i].index == i);
    CHECK(all[i].id() == expected[i]);
    ids.insert(all[i].id());
  }
  CHECK(ids.size() == all.size());
  CHECK(all[2].configuration.memory_samples == 4);
  CHECK(all[4].configuration.memory_samples == 20);
  CHECK(all[4].configuration.t_m == 10.0);
  CHECK(all[0].configuration.memory_samples == 0);
  CHECK(all[6].configuration.memory_samples == 0);
  StudyConfiguration odd{12.5, "partial", 2.5, 5};
  CHECK(odd.id() == "tau12.5_partial_tm2.5");
  // The same sweep enumerates the same tasks (ids are file names of a resume).
  const auto again = tasks(c);
  for (std::size_t i = 0; i < all.size(); ++i)
    CHECK(again[i].id() == all[i].id());
}

TEST_CASE("study seeds: every kind and tau_c flies the same field from the same starts") {
  StudyConfig c = tiny();
  c.duration = 1.0;
  c.t0 = 0.0;
  c.t1 = 1.0;
  c.gliders = 3;
  c.validate();
  CHECK(field_seed(c.seed, 0) != field_seed(c.seed, 1));
  CHECK(field_seed(c.seed, 0) != field_seed(c.seed + 1, 0));
  CHECK(field_seed(c.seed, 1) == field_seed(c.seed, 1));
  const auto all = tasks(c);
  std::vector<TaskResult> field1;
  for (const Task& t : all)
    if (t.field == 1)
      field1.push_back(run_task(c, t));
  REQUIRE(field1.size() == 2 * 4);
  const TaskResult& ref = field1.front();
  REQUIRE(ref.tracks.size() == 3);
  for (const TaskResult& r : field1) {
    CAPTURE(r.task.id());
    REQUIRE(r.tracks.size() == 3);
    for (std::size_t g = 0; g < 3; ++g) {
      const FlightRow& a = ref.tracks[g].front();
      const FlightRow& b = r.tracks[g].front();
      CHECK(a.t == 0.0);
      CHECK(b.x == a.x);
      CHECK(b.y == a.y);
      CHECK(b.z == a.z);
      CHECK(b.energy == a.energy);
      // The same initial modes at t = 0 for every tau_c: the same wind.
      CHECK(b.wx == a.wx);
      CHECK(b.wz == a.wz);
    }
  }
  // Another field: other starts and another wind.
  const TaskResult other = run_task(c, all.front());
  CHECK(other.task.field == 0);
  CHECK(other.tracks[0].front().x != ref.tracks[0].front().x);
  // Distinct gliders of a field start apart.
  CHECK(ref.tracks[0].front().x != ref.tracks[1].front().x);
}

TEST_CASE(
    "climb-rate regression on synthetic altitude series: slope over [t0, t1] only, component "
    "rates") {
  // Rows every 0.5 s over 0..600 s: altitude climbs 0.3 m/s inside
  // [200, 500] s plus a zero-mean wiggle whose least-squares slope vanishes
  // (symmetric about the window's centre), and does anything outside it.
  std::vector<FlightRow> rows;
  const double c = 0.3, ce = 0.25;
  for (int i = 0; i <= 1200; ++i) {
    FlightRow r{};
    r.t = 0.5 * i;
    // Row times carry rounding (as Flight's n dt t_c does): the end rows must stay in the fit.
    if (i == 400)
      r.t = 200.0 + 1e-12;
    if (i == 1000)
      r.t = 500.0 - 1e-12;
    const double u = r.t - 350.0;
    const double wiggle = 2.0 * std::cos(2.0 * std::numbers::pi * u / 50.0);  // even about 350 s
    r.z = r.t < 200.0 ? -0.8 * r.t : (r.t > 500.0 ? 1e3 - 5.0 * r.t : 10.0 + c * r.t + wiggle);
    r.energy = 40.0 + ce * r.t + (r.t > 500.0 ? 7.0 * (r.t - 500.0) : 0.0);
    r.drag = -0.6 * r.t;
    r.updraft = 0.7 * r.t + (r.t > 500.0 ? 100.0 : 0.0);
    r.gust = 0.15 * r.t;
    rows.push_back(r);
  }
  const GliderResult g = glider_result(rows, 200.0, 500.0, 0.5, 4);
  CHECK(g.glider == 4);
  CHECK(g.climb == doctest::Approx(c).epsilon(1e-9));
  CHECK(g.energy_gain == doctest::Approx(ce).epsilon(1e-9));
  CHECK(g.drag == doctest::Approx(-0.6).epsilon(1e-9));
  CHECK(g.updraft == doctest::Approx(0.7).epsilon(1e-9));
  CHECK(g.gust == doctest::Approx(0.15).epsilon(1e-9));

  // Against an independent least-squares slope of the window's rows (noisy z).
  const CounterRng rng(5, RngDomain::user);
  std::vector<double> t, z;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].z += rng.normal(i);
    if (i >= 400 && i <= 1000) {
      t.push_back(rows[i].t);
      z.push_back(rows[i].z);
    }
  }
  const GliderResult noisy = glider_result(rows, 200.0, 500.0, 0.5, 0);
  CHECK(noisy.climb == doctest::Approx(soaring::test::slope(t, z)).epsilon(1e-12));
  CHECK(std::abs(noisy.climb - c) < 0.01);  // 601 unit-noise samples over 300 s
  // A window end without a row is an error naming it.
  try {
    (void)glider_result(rows, 200.0, 700.0, 0.5, 0);
    FAIL("no exception");
  } catch (const soaring::invalid_argument& e) {
    CHECK(e.parameter() == "t1");
  }
}

TEST_CASE("efficiency formula: eta = (c - c_random) / (c_full - c_random), SE propagated") {
  CHECK(efficiency(-0.8, -0.8, 0.2) == 0.0);
  CHECK(efficiency(0.2, -0.8, 0.2) == 1.0);
  CHECK(efficiency(-0.3, -0.8, 0.2) == doctest::Approx(0.5));
  CHECK(efficiency(-1.0, -0.8, 0.2) == doctest::Approx(-0.2));  // worse than random
  CHECK(efficiency(0.7, -0.8, 0.2) == doctest::Approx(1.5));    // better than full
  // Exact bounds: the SE of c scaled by 1 / |c_max - c_min|.
  CHECK(efficiency_se(-0.3, 0.05, -0.8, 0.0, 0.2, 0.0) == doctest::Approx(0.05));
  CHECK(efficiency_se(0.0, 0.05, 0.2, 0.0, -0.3, 0.0) == doctest::Approx(0.1));
  // Oracle: first-order propagation with the gradient of efficiency() taken
  // by central differences (step 1e-6: truncation O(h^2 eta'') ~ 1e-12,
  // rounding ~ 1e-10 relative), so the analytic derivatives are checked.
  for (const auto& [c, lo, hi] : {std::tuple{-0.3, -0.8, 0.2}, std::tuple{0.4, -0.7, 0.9},
                                  std::tuple{-1.0, -0.6, 0.1}, std::tuple{0.5, 0.2, -0.3}}) {
    const double se[3] = {0.03, 0.04, 0.06}, h = 1e-6;
    const double g[3] = {
        (efficiency(c + h, lo, hi) - efficiency(c - h, lo, hi)) / (2 * h),
        (efficiency(c, lo + h, hi) - efficiency(c, lo - h, hi)) / (2 * h),
        (efficiency(c, lo, hi + h) - efficiency(c, lo, hi - h)) / (2 * h)};
    const double expected = std::sqrt(g[0] * g[0] * se[0] * se[0] + g[1] * g[1] * se[1] * se[1] +
                                      g[2] * g[2] * se[2] * se[2]);
    CAPTURE(c);
    CHECK(efficiency_se(c, se[0], lo, se[1], hi, se[2]) ==
          doctest::Approx(expected).epsilon(1e-8));
  }
  {
    // The rounding of the sum of squares is fixed, fma(e, e, fma(a, a, b b)),
    // whatever the compiler would contract: at these inputs the two-rounding
    // sum a a + b b + e e gives another last bit, so this is no tautology.
    const double c = 0.10100000000000001, lo = -0.7, hi = 0.9;
    const double a = 0.01001, eta = (c - lo) / (hi - lo);
    const double b = (1.0 - eta) * 0.03, e = eta * 0.05;
    const double fused = std::sqrt(std::fma(e, e, std::fma(a, a, b * b))) / std::abs(hi - lo);
    const double separate =
        std::sqrt(soaring::detail::rounded_product(a, a) + soaring::detail::rounded_product(b, b) +
                  soaring::detail::rounded_product(e, e)) /
        std::abs(hi - lo);
    CHECK(fused != separate);
    CHECK(efficiency_se(c, a, lo, 0.03, hi, 0.05) == fused);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(std::isnan(efficiency(0.1, 0.2, 0.2)));  // c_max = c_min
  CHECK(std::isnan(efficiency(0.1, nan, 0.2)));  // no random glider
  CHECK(std::isnan(efficiency(0.1, 0.2, nan)));  // no full-information glider
  CHECK(std::isnan(efficiency_se(0.1, 0.01, 0.2, 0.0, 0.2, 0.0)));
  CHECK(std::isnan(efficiency_se(0.1, 0.01, -0.2, nan, 0.2, 0.0)));  // one random glider
}

TEST_CASE(
    "study summary: means, standard errors, efficiency and tables from synthetic task files") {
  TempDir dir;
  StudyConfig c = tiny(dir.path / "out");
  c.gliders = 3;
  c.fields = 2;
  c.validate();
  (void)prepare_output(c, false);
  // Climb rates: a base per configuration plus offsets per (field, glider)
  // with mean 0 and a known spread.
  const double offsets[2][3] = {{-0.02, 0.0, 0.02}, {-0.01, 0.0, 0.01}};
  double ss = 0;
  for (const auto& f : offsets)
    for (double o : f)
      ss += o * o;
  const double se = std::sqrt(ss / 5.0) / std::sqrt(6.0);  // SD (n - 1) / sqrt(n), n = 6
  const auto base = [](const StudyConfiguration& k) {
    const double shift = std::isinf(k.tau_c) ? 0.1 : 0.0;
    if (k.kind == "random")
      return -0.8 + shift;
    if (k.kind == "full")
      return 0.4 + shift;
    return -0.8 + 1.2 * (k.t_m == 2.0 ? 0.25 : 0.5) + shift;  // partial
  };
  for (const Task& t : tasks(c)) {
    std::vector<GliderResult> g;
    std::vector<std::vector<FlightRow>> tracks(3);
    for (int i = 0; i < 3; ++i) {
      const double climb = base(t.configuration) + offsets[t.field][i];
      g.push_back({i, climb, climb + 0.1, -0.7, 0.5 + climb, 0.1});
      tracks[static_cast<std::size_t>(i)].push_back(
          FlightRow{0.0, 1, 2, 3, 0, 4, 0, 0, 0, 0, 0, 0, 1});
    }
    write_task(c, TaskResult{t, g, tracks, 0.0});
  }
  const std::string tables = write_results(c);
  const auto per_task = read_all_tasks(c);
  const auto summary = summarize(c, per_task);
  REQUIRE(summary.size() == 2 * 4);
  for (const ConfigurationSummary& s : summary) {
    CAPTURE(s.configuration.id());
    CHECK(s.gliders == 6);
    CHECK(s.climb == doctest::Approx(base(s.configuration)).epsilon(1e-12));
    CHECK(s.climb_se == doctest::Approx(se).epsilon(1e-9));
    CHECK(s.energy_gain == doctest::Approx(base(s.configuration) + 0.1).epsilon(1e-12));
    CHECK(s.drag == doctest::Approx(-0.7));
    CHECK(s.gust == doctest::Approx(0.1));
    if (s.configuration.kind == "random") {
      CHECK(s.efficiency == 0.0);
      CHECK(std::isnan(s.efficiency_se));
    } else if (s.configuration.kind == "full") {
      CHECK(s.efficiency == 1.0);
      CHECK(std::isnan(s.efficiency_se));
    } else {
      REQUIRE(s.configuration.kind == "partial");
      CHECK(s.efficiency == doctest::Approx(s.configuration.t_m == 2.0 ? 0.25 : 0.5));
      // Every cell has the same SE, so the propagated SE is
      // se sqrt(1 + (1 - eta)^2 + eta^2) / (c_full - c_random).
      const double eta = s.configuration.t_m == 2.0 ? 0.25 : 0.5;
      CHECK(s.efficiency_se ==
            doctest::Approx(se * std::sqrt(1 + (1 - eta) * (1 - eta) + eta * eta) / 1.2));
    }
  }
  // summary.csv: header with units, one row per configuration in order.
  const auto csv = lines_of(read_file(c.out / "summary.csv"));
  REQUIRE(csv.size() == 1 + 8);
  CHECK(csv[0] == std::string(summary_header));
  CHECK(csv[1].rfind("16,random,0,0,6,", 0) == 0);
  CHECK(csv[2].rfind("16,partial,2,4,6,", 0) == 0);
  CHECK(csv[5].rfind("inf,random,0,0,6,", 0) == 0);
  // The random row's efficiency_se is empty (0 by definition).
  CHECK(detail::study::split(csv[1], ',')[8].empty());
  CHECK(detail::study::parse_double(detail::study::split(csv[2], ',')[7]).value() ==
        doctest::Approx(0.25));
  const auto gl = lines_of(read_file(c.out / "gliders.csv"));
  CHECK(gl.size() == 1 + 16 * 3);
  CHECK(gl[0] == std::string(all_gliders_header));
  // Tables: rows tau_c then frozen, columns random, t_m..., full.
  CHECK(read_file(c.out / "tables.md") == tables);
  const auto md = lines_of(tables);
  const auto has = [&](const std::string& line) {
    return std::find(md.begin(), md.end(), line) != md.end();
  };
  char cell[64];
  std::snprintf(cell, sizeof cell, "%.3f", se);
  const std::string s3 = cell;
  CHECK(has("| tau_c | random | t_m = 2 s | t_m = 5 s | full information |"));
  CHECK(has("| 16 s | -0.800 ± " + s3 + " | -0.500 ± " + s3 + " | -0.200 ± " + s3 + " | 0.400 ± " +
            s3 + " |"));
  CHECK(has("| frozen | -0.700 ± " + s3 + " | -0.400 ± " + s3 + " | -0.100 ± " + s3 +
            " | 0.500 ± " + s3 + " |"));
  std::snprintf(cell, sizeof cell, "%.1f", 100.0 * se * std::sqrt(1.625) / 1.2);
  const std::string e1 = cell;
  std::snprintf(cell, sizeof cell, "%.1f", 100.0 * se * std::sqrt(1.5) / 1.2);
  const std::string e2 = cell;
  CHECK(has("| 16 s | 0 | 25.0 ± " + e1 + " | 50.0 ± " + e2 + " | 100 |"));
  CHECK(has("| frozen | 0 | 25.0 ± " + e1 + " | 50.0 ± " + e2 + " | 100 |"));
  // The second efficiency: c_min the steady straight glide, -0.6645 m/s
  // for the paper's glider (docs/model.md#check-values).
  const double glide = glide_climb(c);
  CHECK(glide == doctest::Approx(-0.6645).epsilon(1e-4 / 0.6645));
  for (const ConfigurationSummary& s : summary) {
    CAPTURE(s.configuration.id());
    const double full = base({s.configuration.tau_c, "full", 0.0, 0});
    CHECK(s.efficiency_glide == doctest::Approx((s.climb - glide) / (full - glide)));
    if (s.configuration.kind == "full")
      CHECK(std::isnan(s.efficiency_glide_se));
    else
      CHECK(s.efficiency_glide_se ==
            doctest::Approx(std::hypot(s.climb_se, s.efficiency_glide * se) / (full - glide)));
  }
  // Its table: the random column is not 0 by definition here.
  const double eta_random = (-0.8 - glide) / (0.4 - glide);
  std::snprintf(cell, sizeof cell, "%.1f ± %.1f", 100.0 * eta_random,
                100.0 * std::hypot(se, eta_random * se) / (0.4 - glide));
  CHECK(tables.find("| 16 s | " + std::string(cell) + " |") != std::string::npos);
  CHECK(tables.find("c_glide = -0.6645 m/s") != std::string::npos);
  // Frozen is the last row even if listed first.
  StudyConfig f = c;
  f.tau_c = {WindParams::frozen, 16.0};
  const std::string ft = markdown_tables(f, summary);
  CHECK(ft.find("| 16 s |") < ft.find("| frozen |"));
  // Without full-information gliders there is no efficiency.
  StudyConfig nf = c;
  nf.kinds = {"random", "partial"};
  std::vector<ConfigurationSummary> partial_only;
  for (const auto& s : summary)
    if (s.configuration.kind != "full")
      partial_only.push_back(s);
  for (auto& s : partial_only)
    s.efficiency = s.efficiency_se = std::numeric_limits<double>::quiet_NaN();
  const auto nmd = lines_of(markdown_tables(nf, partial_only));
  CHECK(std::find(nmd.begin(), nmd.end(), "| 16 s | n/a | n/a | n/a |") != nmd.end());
}

TEST_CASE(
    "study resume: finished tasks are skipped, missing, partial or corrupt ones rerun; a used "
    "--out needs --resume") {
  TempDir dir;
  StudyConfig c = tiny(dir.path / "out");
  c.tau_c = {16.0};
  c.kinds = {"random"};
  c.fields = 4;
  c.duration = 2.0;
  c.t0 = 0.0;
  c.t1 = 2.0;
  c.validate();
  const auto all = tasks(c);
  REQUIRE(all.size() == 4);
  auto pending = prepare_output(c, false);
  CHECK(pending.size() == 4);
  CHECK(fs::exists(c.out / "config.toml"));
  CHECK(fs::exists(task_dir(c) / "runs.log"));
  for (const Task& t : all)
    CHECK_FALSE(task_finished(c, t));
  for (const Task& t : all)
    write_task(c, run_task(c, t));
  for (const Task& t : all)
    CHECK(task_finished(c, t));
  // Round trip: the per-glider file holds the exact doubles.
  const TaskResult again = run_task(c, all[1]);
  CHECK(read_task(c, all[1]).value() == again.gliders);

  // Damage three tasks: a truncated file (one glider row), garbage, a lost series.
  {
    const auto text = lines_of(read_file(task_file(c, all[0])));
    std::ofstream f(task_file(c, all[0]), std::ios::trunc);
    f << text[0] << "\n" << text[1] << "\n";
  }
  {
    std::ofstream f(task_file(c, all[2]), std::ios::trunc);
    f << std::string(glider_header) << "\n0,abc,1,2,3,4\n1,0,0,0,0,0\n";
  }
  fs::remove(series_file(c, all[3]));
  CHECK_FALSE(task_finished(c, all[0]));
  CHECK(task_finished(c, all[1]));
  CHECK_FALSE(task_finished(c, all[2]));
  CHECK_FALSE(task_finished(c, all[3]));
  // A stale .partial file never counts.
  {
    std::ofstream f(task_file(c, all[1]).string() + ".partial");
    f << "junk\n";
  }

  // Without --resume the directory is refused (naming out, suggesting --resume).
  try {
    (void)prepare_output(c, false);
    FAIL("no exception");
  } catch (const soaring::invalid_argument& e) {
    CHECK(e.parameter() == "out");
    CHECK(std::string(e.what()).find("--resume") != std::string::npos);
  }
  pending = prepare_output(c, true);
  REQUIRE(pending.size() == 3);
  CHECK(pending[0].id() == all[0].id());
  CHECK(pending[1].id() == all[2].id());
  CHECK(pending[2].id() == all[3].id());

  // Resuming with another configuration would mix results: refused.
  StudyConfig other = c;
  other.sigma = 0.5;
  try {
    (void)prepare_output(other, true);
    FAIL("no exception");
  } catch (const soaring::invalid_argument& e) {
    CHECK(e.parameter() == "resume");
    CHECK(std::string(e.what()).find("sigma") != std::string::npos);
  }
  // Run settings (threads) do not change the results: resuming with them is fine.
  StudyConfig threads = c;
  threads.threads = 1;
  CHECK(prepare_output(threads, true).size() == 3);

  // An output directory that cannot be created is refused naming out.
  StudyConfig bad = c;
  bad.out = "/proc/forbidden/study";
  try {
    (void)prepare_output(bad, false);
    FAIL("no exception");
  } catch (const soaring::invalid_argument& e) {
    CHECK(e.parameter() == "out");
  }
  // The summary needs every task.
  try {
    (void)read_all_tasks(c);
    FAIL("no exception");
  } catch (const soaring::invalid_argument& e) {
    CHECK(e.parameter() == "out");
  }
}

TEST_CASE(
    "study runs.log: each run names its machine; a log from before the machine column reads "
    "and resumes") {
  TempDir dir;
  // The CPU model as one CSV field, from a cpuinfo file.
  const auto cpuinfo = [&](const std::string& text) {
    const fs::path p = dir.path / "cpuinfo";
    std::ofstream(p, std::ios::trunc) << text;
    return machine_name(p);
  };
  CHECK(cpuinfo("processor\t: 0\nmodel name\t: AMD EPYC\nflags\t\t: fpu\n"
                "model name\t: second\n") == "AMD EPYC");
  CHECK(cpuinfo("model name\t:  Intel(R) Xeon(R) CPU   E5-2680,\t\"v4\" @ 2.40GHz \n") ==
        "Intel(R) Xeon(R) CPU E5-2680 v4 @ 2.40GHz");
  CHECK(cpuinfo("processor\t: 0\nvendor_id\t: ARM\n") == "unknown");
  CHECK(cpuinfo("model name\t: , \"\n") == "unknown");
  CHECK(machine_name(dir.path / "no_such_file") == "unknown");
  const std::string here = machine_name();
  CHECK_FALSE(here.empty());
  CHECK(here.find(',') == std::string::npos);

  // Two tasks (fields), which only their log lines are written for here.
  StudyConfig c = tiny(dir.path / "out");
  c.kinds = {"random"};
  c.tau_c = {16.0};
  c.validate();
  const auto all = tasks(c);
  REQUIRE(all.size() == 2);
  const fs::path log = task_dir(c) / "runs.log";
  // A new log: the four-column header, and a run's line ends in its machine.
  (void)prepare_output(c, false);
  append_run_log(c, all[0], 1, 12.5);
  CHECK(lines_of(read_file(log)) ==
        std::vector<std::string>{std::string(runs_header), all[0].id() + ",1,12.5," + here});
  // A log of the earlier format keeps its header; runs appended to it have
  // four fields, and both kinds of line read.
  {
    std::ofstream f(log, std::ios::trunc);
    f << "task,rank,wall_s\n" << all[0].id() << ",0,261.45\n";
  }
  (void)prepare_output(c, true);
  append_run_log(c, all[1], 0, 3.0);
  const auto lines = lines_of(read_file(log));
  REQUIRE(lines.size() == 3);
  CHECK(lines[0] == "task,rank,wall_s");
  CHECK(lines[2] == all[1].id() + ",0,3," + here);
  const auto runs = read_run_log(c);
  REQUIRE(runs.size() == 2);
  CHECK(runs[0].task == all[0].id());
  CHECK(runs[0].rank == 0);
  CHECK(runs[0].wall_s == 261.45);
  CHECK(runs[0].machine.empty());
  CHECK(runs[1].task == all[1].id());
  CHECK(runs[1].wall_s == 3.0);
  CHECK(runs[1].machine == here);
}

TEST_CASE("study run_task: results do not depend on the thread count") {
  StudyConfig c = tiny();
  c.gliders = 3;
  c.validate();
  const auto all = tasks(c);
  // One partial-information and one full-information task of field 0.
  std::vector<Task> pick;
  for (const Task& t : all)
    if (t.field == 0 && t.configuration.tau_c == 16.0 &&
        (t.configuration.kind == "full" || t.configuration.memory_samples == 10))
      pick.push_back(t);
  REQUIRE(pick.size() == 2);
#if defined(_OPENMP)
  const int before = omp_get_max_threads();
  for (const Task& t : pick) {
    CAPTURE(t.id());
    omp_set_num_threads(1);
    const TaskResult one = run_task(c, t);
    omp_set_num_threads(2);
    const TaskResult two = run_task(c, t);
    CHECK(one.gliders == two.gliders);
    REQUIRE(one.tracks.size() == two.tracks.size());
    for (std::size_t g = 0; g < one.tracks.size(); ++g) {
      REQUIRE(one.tracks[g].size() == two.tracks[g].size());
      CHECK(one.tracks[g].back().z == two.tracks[g].back().z);
      CHECK(one.tracks[g].back().energy == two.tracks[g].back().energy);
    }
    CHECK(one.tracks[0].size() == 13);  // rows 0, 0.5, ..., 6 s
  }
  omp_set_num_threads(before);
#else
  for (const Task& t : pick)
    CHECK(run_task(c, t).gliders == run_task(c, t).gliders);
#endif
}

TEST_CASE("study dynamics: the key selects a registered model; an unknown value is named") {
  CHECK(find_dynamics("glider").type == std::type_index(typeid(Glider)));
  CHECK(find_dynamics("sailplane").type == std::type_index(typeid(Sailplane)));
  CHECK(find_dynamics(std::type_index(typeid(Sailplane)))->name == "sailplane");
  try {
    (void)find_dynamics("balloon");
    FAIL("no exception");
  } catch (const soaring::invalid_argument& e) {
    CHECK(e.parameter() == "dynamics");
    const std::string what = e.what();
    CHECK(what.find("balloon") != std::string::npos);
    CHECK(what.find("glider, sailplane") != std::string::npos);
  }
  StudyConfig c = tiny();
  CHECK(c.dynamics == "glider");  // the default
  // A glider run's config.toml has no dynamics keys (as before the key).
  CHECK(to_toml(c).find("dynamics") == std::string::npos);
  c.dynamics = "sailplane";
  c.sailplane.wing_loading = 40.0;
  CHECK(rejected_key(c) == "");
  const std::string toml = to_toml(c);
  CHECK(toml.find("dynamics = \"sailplane\"\n") != std::string::npos);
  CHECK(toml.find("wing-loading = 40\n") != std::string::npos);
  CHECK(toml.find("sailplane-k = 0.0165\n") != std::string::npos);
  // The sailplane flies with the preset's timing.
  const StudyConfig r = [] {
    StudyConfig x = StudyConfig::reference();
    x.dynamics = "sailplane";
    return x;
  }();
  CHECK(r.sailplane_params().decision_interval == 1.0);
  CHECK(r.sailplane_params().scales.gravity() == doctest::Approx(9.80665));
  CHECK(r.sailplane_params().wing_loading == 35.0);
  // A c_L range off the 0.1 levels is refused naming the study's key.
  c.sailplane.lift_coefficient_max = 1.45;
  CHECK(rejected_key(c) == "sailplane-cl-max");
}

TEST_CASE("study box, decision-interval and the sailplane's c_L range: in config.toml only when "
          "not the default, and flown") {
  StudyConfig c = tiny();
  const std::string plain = to_toml(c);
  for (const char* key : {"box", "decision-interval", "sailplane-cl"}) {
    CAPTURE(key);
    CHECK(plain.find(std::string("\n") + key) == std::string::npos);
  }
  // The box is the field's.
  c.box = 2000.0;
  CHECK(rejected_key(c) == "");
  CHECK(c.wind(16.0, 1).box_size == 2000.0);
  CHECK(to_toml(c).find("\nbox = 2000\n") != std::string::npos);
  // The decision interval is both models' and sets the planner's horizon.
  c.glider.decision_interval = 1.25;
  CHECK(rejected_key(c) == "");
  CHECK(to_toml(c).find("\ndecision-interval = 1.25\n") != std::string::npos);
  CHECK(c.sailplane_params().decision_interval == 1.25);
  // The reference preset's own interval (1 s) is not written.
  StudyConfig r = StudyConfig::reference();
  CHECK(to_toml(r).find("decision-interval") == std::string::npos);
  // Bank moves only: one lift level, so every move the sailplane offers
  // keeps c_L (0.8, its start), and the keys are recorded.
  StudyConfig s = tiny();
  s.dynamics = "sailplane";
  s.sailplane.lift_coefficient_min = 0.8;
  s.sailplane.lift_coefficient_max = 0.8;
  CHECK(rejected_key(s) == "");
  const Sailplane bank_only(s.sailplane_params());
  CHECK(bank_only.start_lift_coefficient() == doctest::Approx(0.8));
  const SailplaneState start =
      start_state(bank_only, Vec3{}, 0.0, InitialCondition::paper, 0.0);
  const Moves m = bank_only.moves(start);
  CHECK(m.count == 3);
  for (int i = 0; i < m.count; ++i) {
    SailplaneState x = start;
    bank_only.apply(x, m.move[static_cast<std::size_t>(i)]);
    CHECK(x.lift_coefficient == start.lift_coefficient);
  }
  const std::string toml = to_toml(s);
  CHECK(toml.find("\nsailplane-cl-min = 0.8\n") != std::string::npos);
  CHECK(toml.find("\nsailplane-cl-max = 0.8\n") != std::string::npos);
}

TEST_CASE("the planner's approximations are written to config.toml only when on") {
  StudyConfig c = tiny();
  const std::string plain = to_toml(c);
  CHECK(plain.find("segment-map") == std::string::npos);
  CHECK(plain.find("batch") == std::string::npos);
  CHECK(plain.find("wind-grid") == std::string::npos);
  c.segment_map = true;
  c.planner.batch = 8;
  c.planner.wind_grid.spacing = 10.0;
  CHECK(rejected_key(c) == "");
  const std::string fast = to_toml(c);
  CHECK(fast.find("segment-map = true\n") != std::string::npos);
  CHECK(fast.find("batch = 8\n") != std::string::npos);
  CHECK(fast.find("wind-grid = 10\n") != std::string::npos);
  // The move taken and subtree reuse, likewise.
  CHECK(plain.find("choice") == std::string::npos);
  CHECK(plain.find("reuse-subtree") == std::string::npos);
  c.planner.choice = parse_choice("most-visited");
  c.planner.reuse_subtree = true;
  CHECK(rejected_key(c) == "");
  const std::string options = to_toml(c);
  CHECK(options.find("choice = \"most-visited\"\n") != std::string::npos);
  CHECK(options.find("reuse-subtree = true\n") != std::string::npos);
  CHECK(parse_choice(" best-mean ") == MctsChoice::best_mean);
  try {
    (void)parse_choice("greedy");
    FAIL("parse_choice accepted 'greedy'");
  } catch (const soaring::invalid_argument& e) {
    CHECK(e.parameter() == "choice");
  }
}

TEST_CASE(
    "study tree-policy: the key round-trips through config.toml; each policy flies its own "
    "numbers") {
  // The names parse to the policies and back; the default (uct) is not
  // written, so earlier runs' config.toml stay the same bytes.
  CHECK(parse_tree_policy("uct") == TreePolicyKind::uct);
  CHECK(parse_tree_policy(" proportional ") == TreePolicyKind::proportional);
  CHECK(parse_tree_policy("proportional-flt-min") == TreePolicyKind::proportional_flt_min);
  CHECK(parse_tree_policy("reference") == TreePolicyKind::reference);
  StudyConfig c = tiny();
  CHECK(c.tree_policy == TreePolicyKind::uct);
  CHECK(to_toml(c).find("tree-policy") == std::string::npos);
  for (const TreePolicyKind p : {TreePolicyKind::proportional, TreePolicyKind::proportional_flt_min,
                                 TreePolicyKind::reference}) {
    c.tree_policy = p;
    CHECK(rejected_key(c) == "");
    const std::string toml = to_toml(c);
    CAPTURE(toml);
    CHECK_NOTHROW(detail::study::check_config_text(toml, "config.toml"));
    // The written line, read back as the config file's value.
    const std::string key = "tree-policy = \"";
    const auto at = toml.find(key);
    REQUIRE(at != std::string::npos);
    const auto end = toml.find("\"\n", at + key.size());
    REQUIRE(end != std::string::npos);
    const std::string value = toml.substr(at + key.size(), end - at - key.size());
    CHECK(value == tree_policy_name(p));
    CHECK(parse_tree_policy(value) == p);
  }
  // A bad value names the key and the allowed values; so does validate().
  try {
    (void)parse_tree_policy("greedy");
    FAIL("parse_tree_policy accepted 'greedy'");
  } catch (const soaring::invalid_argument& e) {
    CHECK(e.parameter() == "tree-policy");
    const std::string what = e.what();
    CHECK(what.find("greedy") != std::string::npos);
    CHECK(what.find("uct, proportional, proportional-flt-min or reference") != std::string::npos);
  }
  c.tree_policy = static_cast<TreePolicyKind>(5);
  CHECK(rejected_key(c) == "tree-policy");
  // A tiny task flown with each policy: the planning gliders (partial and
  // full information) make other decisions, so their results differ from
  // uct's and from each other; the random gliders do not plan.
  // (20 s: in tiny()'s 6 s the nearly uniform searches of the FLT_MIN rule
  // and of the roulette, both sinking, can pick the same few moves.)
  c = tiny();
  c.kinds = {"partial", "full"};
  c.duration = 20.0;
  c.t1 = 20.0;
  c.validate();
  const Task task = tasks(c).front();
  std::vector<std::vector<GliderResult>> results;
  const std::vector<TreePolicyKind> all = {TreePolicyKind::uct, TreePolicyKind::proportional,
                                           TreePolicyKind::proportional_flt_min,
                                           TreePolicyKind::reference};
  for (const TreePolicyKind p : all) {
    c.tree_policy = p;
    results.push_back(run_task(c, task).gliders);
  }
  for (std::size_t i = 0; i < results.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      CAPTURE(i);
      CAPTURE(j);
      CHECK(results[i] != results[j]);
    }
  // And each is reproducible.
  CHECK(run_task(c, task).gliders == results.back());
}

TEST_CASE("study field-update: exact by default, recorded only when not; it moves a field, not a frozen one") {
  StudyConfig c = tiny();
  CHECK(c.field_update == FieldUpdate::exact);  // the default
  CHECK(c.wind(16.0, 1).update == FieldUpdate::exact);
  // An exact run's config.toml has no field-update key (as before the key).
  CHECK(to_toml(c).find("field-update") == std::string::npos);
  for (const FieldUpdate u : {FieldUpdate::exact, FieldUpdate::euler_maruyama})
    CHECK(parse_field_update(field_update_name(u)) == u);
  CHECK(parse_field_update(" euler-maruyama ") == FieldUpdate::euler_maruyama);
  c.field_update = FieldUpdate::euler_maruyama;
  CHECK(rejected_key(c) == "");
  CHECK(c.wind(16.0, 1).update == FieldUpdate::euler_maruyama);
  // The key round-trips through config.toml: the recorded value parses back.
  const std::string toml = to_toml(c);
  const std::string key = "field-update = \"";
  const std::size_t at = toml.find(key);
  REQUIRE(at != std::string::npos);
  const std::size_t end = toml.find("\"\n", at + key.size());
  REQUIRE(end != std::string::npos);
  CHECK(toml.substr(at + key.size(), end - at - key.size()) == "euler-maruyama");
  CHECK(parse_field_update(toml.substr(at + key.size(), end - at - key.size())) ==
        FieldUpdate::euler_maruyama);
  // Bad values are named.
  for (const char* bad : {"milstein", "", "Exact", "euler_maruyama"}) {
    CAPTURE(bad);
    try {
      (void)parse_field_update(bad);
      FAIL("parse_field_update accepted it");
    } catch (const soaring::invalid_argument& e) {
      CHECK(e.parameter() == "field-update");
      CHECK(std::string(e.what()).find("exact or euler-maruyama") != std::string::npos);
    }
  }
  StudyConfig bad = tiny();
  bad.field_update = static_cast<FieldUpdate>(7);
  CHECK(rejected_key(bad) == "field-update");
  // Euler-Maruyama needs the field step (0.5 s) below every tau_n: at N = 8
  // the shortest is 1.33 tau_c, so tau_c = 0.3 s is refused (0.4 s), and
  // accepted with the exact update.
  bad = tiny();
  bad.tau_c = {16.0, 0.3};
  CHECK(rejected_key(bad) == "");
  bad.field_update = FieldUpdate::euler_maruyama;
  CHECK(rejected_key(bad) == "field-update");
  bad.tau_c = {16.0, 0.5};  // tau_min = 0.66 s
  CHECK(rejected_key(bad) == "");

  // A tiny run: at tau_c = 16 s the two updates fly different numbers, in a
  // frozen field the same bits.
  StudyConfig exact = tiny();
  exact.kinds = {"random", "full"};
  exact.validate();
  StudyConfig em = exact;
  em.field_update = FieldUpdate::euler_maruyama;
  em.validate();
  int moving = 0, frozen = 0;
  for (const Task& t : tasks(exact)) {
    if (t.field != 0)
      continue;
    CAPTURE(t.id());
    const TaskResult a = run_task(exact, t);
    const TaskResult b = run_task(em, t);
    REQUIRE(a.tracks.size() == b.tracks.size());
    bool same = a.gliders == b.gliders;
    for (std::size_t g = 0; g < a.tracks.size(); ++g) {
      REQUIRE(a.tracks[g].size() == b.tracks[g].size());
      // The same initial field and starts.
      CHECK(a.tracks[g].front().wz == b.tracks[g].front().wz);
      for (std::size_t r = 0; r < a.tracks[g].size(); ++r) {
        const FlightRow& x = a.tracks[g][r];
        const FlightRow& y = b.tracks[g][r];
        same = same && x.z == y.z && x.energy == y.energy && x.wx == y.wx && x.wy == y.wy &&
               x.wz == y.wz;
      }
    }
    if (std::isinf(t.configuration.tau_c)) {
      ++frozen;
      CHECK(same);
    } else {
      ++moving;
      CHECK(!same);
      // The winds differ at the end (not only the decisions).
      CHECK(a.tracks[0].back().wz != b.tracks[0].back().wz);
    }
  }
  CHECK(moving == 2);
  CHECK(frozen == 2);
}

TEST_CASE("study planner-seed: other planner noise over the same fields and starts") {
  StudyConfig c = tiny();
  c.kinds = {"random", "partial", "full"};
  c.memory_s = {2.0};
  // Deeper than tiny()'s 4: with 40 playouts a depth-4 tree is nearly all
  // stored nodes (39 of them fill three levels), so its few random moves rarely
  // change a decision; at depth 8 the completions carry most of each score.
  c.planner.depth = 8;
  c.validate();
  // Unset by default, and then not in config.toml (earlier runs resume).
  CHECK_FALSE(c.planner_seed.has_value());
  CHECK(to_toml(c).find("planner-seed") == std::string::npos);
  StudyConfig same = c;  // planner-seed = seed: the planners' seed is unchanged
  same.planner_seed = c.seed;
  StudyConfig other = c;
  other.planner_seed = 7;
  CHECK(to_toml(other).find("\nplanner-seed = 7\n") != std::string::npos);
  int compared = 0;
  for (const Task& t : tasks(c)) {
    if (t.field != 1 || !std::isinf(t.configuration.tau_c))
      continue;
    CAPTURE(t.id());
    const TaskResult a = run_task(c, t);
    const TaskResult b = run_task(same, t);
    const TaskResult d = run_task(other, t);
    // The identity: the same planner seed flies the same bits.
    CHECK(a.gliders == b.gliders);
    REQUIRE(a.tracks.size() == d.tracks.size());
    bool differs = false;
    for (std::size_t g = 0; g < a.tracks.size(); ++g) {
      // The same start and the same field under it (the first row, before any
      // decision has moved the glider apart)...
      const FlightRow& x = a.tracks[g].front();
      const FlightRow& y = d.tracks[g].front();
      CHECK(x.x == y.x);
      CHECK(x.y == y.y);
      CHECK(x.z == y.z);
      CHECK(x.wz == y.wz);
      // ...and other decisions after it (a bank somewhere along the path).
      REQUIRE(a.tracks[g].size() == d.tracks[g].size());
      for (std::size_t r = 0; r < a.tracks[g].size(); ++r)
        differs = differs || a.tracks[g][r].bank != d.tracks[g][r].bank;
    }
    CHECK(differs);
    ++compared;
  }
  CHECK(compared == 3);  // random, partial t_m = 2 s, full
}

TEST_CASE("study run_task flies the configured dynamics") {
  // The same task flown by gliders and by sailplanes: the sailplane's
  // records hold its c_L levels and it flies 2-3 times faster (start at
  // 26.7 m/s against 10 m/s), so it covers more ground in 6 s.
  StudyConfig c = tiny();
  c.kinds = {"random", "partial"};
  c.validate();
  const Task task = tasks(c).front();
  const TaskResult g = run_task(c, task);
  c.dynamics = "sailplane";
  c.validate();
  const TaskResult s = run_task(c, task);
  REQUIRE(g.tracks.size() == s.tracks.size());
  for (std::size_t i = 0; i < g.tracks.size(); ++i) {
    const auto& a = g.tracks[i];
    const auto& b = s.tracks[i];
    REQUIRE(a.size() == b.size());
    CHECK(a.front().x == b.front().x);  // the same starting points
    CHECK(a.back().lift == 1.0);
    const auto dist = [](const std::vector<FlightRow>& t) {
      double d = 0.0;
      for (std::size_t r = 1; r < t.size(); ++r)
        d += std::hypot(t[r].x - t[r - 1].x, t[r].y - t[r - 1].y);
      return d;
    };
    CHECK(dist(b) > 2.0 * dist(a));
    bool on_level = true;
    for (const FlightRow& r : b)
      on_level = on_level && std::abs(r.lift * 10.0 - std::round(r.lift * 10.0)) < 1e-9 &&
                 r.lift >= 0.3 - 1e-12 && r.lift <= 1.4 + 1e-12;
    CHECK(on_level);
  }
  // The partial-information task runs with the sailplane too.
  const auto all = tasks(c);
  const auto partial_it = std::find_if(all.begin(), all.end(), [](const Task& t) {
    return t.configuration.kind == "partial";
  });
  REQUIRE(partial_it != all.end());
  const Task partial = *partial_it;
  CHECK(run_task(c, partial).gliders.size() == static_cast<std::size_t>(c.gliders));
}

TEST_CASE("study integers: digits only, within the range, or an error naming the key") {
  using detail::study::parse_integer;
  CHECK(parse_integer("fields", "1000", 1, 2000) == 1000);
  CHECK(parse_integer("seed", " +7 ", 0, 10) == 7);
  CHECK(parse_integer("threads", "-1", -5, 5) == -1);
  const auto message = [](const char* text) {
    try {
      (void)parse_integer("fields", text, 1, 1000000);
    } catch (const soaring::invalid_argument& e) {
      CHECK(e.parameter() == "fields");
      return std::string(e.what());
    }
    return std::string();
  };
  for (const char* bad : {"1e3", "10.0", "10 00", "", "ten", "0x10", "99999999999999999999",
                          "0", "1000001"}) {
    CAPTURE(bad);
    const std::string m = message(bad);
    CHECK(m.find("fields") != std::string::npos);
    CHECK(m.find("[1, 1000000]") != std::string::npos);  // what is allowed
  }
}

TEST_CASE("study config files: malformed lines and keys given twice are rejected with the line") {
  using detail::study::check_config_text;
  // What to_toml writes, and comments, blank lines, quoted '#'.
  StudyConfig c = tiny();
  CHECK_NOTHROW(check_config_text(to_toml(c), "config.toml"));
  CHECK_NOTHROW(check_config_text("# a sweep\n\nfields = 2  # two\nout = \"a#b\"\n"
                                  "tau-c = [16, \"inf\"]\nkinds = [\"random\", \"full\"]\n",
                                  "run.toml"));
  struct Case {
    const char* name;
    const char* text;
    const char* key;    // the key the error names
    const char* shown;  // and a piece of the message: the line or the lines
  };
  const Case cases[] = {
      {"key twice", "fields = 2\ngliders = 3\nfields = 4\n", "fields", "lines 1 and 3"},
      {"unclosed list", "tau-c = [16, 32\n", "tau-c", "line 1"},
      {"list closed twice", "memory = [2, 5]]\n", "memory", "line 1"},
      {"unclosed quote", "out = \"runs\n", "config", "line 1"},
      {"no '='", "fields 2\n", "config", "line 1"},
      {"a section", "[study]\nfields = 2\n", "config", "line 1"},
      {"no key", "= 2\n", "config", "line 1"},
      {"no value", "\nfields =\n", "fields", "line 2"},
      {"a bad key", "fie lds = 2\n", "config", "line 1"},
  };
  for (const Case& k : cases) {
    CAPTURE(k.name);
    std::string key, what;
    try {
      check_config_text(k.text, "run.toml");
    } catch (const soaring::invalid_argument& e) {
      key = e.parameter();
      what = e.what();
    }
    CHECK(key == k.key);
    CHECK(what.find(k.shown) != std::string::npos);
    CHECK(what.find("run.toml") != std::string::npos);
  }
}

TEST_CASE("study projection: CPU time from a calibration flight, disk from its files") {
  TempDir tmp;
  StudyConfig c = tiny(tmp.path / "never");
  c.kinds = {"random", "partial"};
  c.memory_s = {2.0};
  const RunProjection p = project_run(c, 2.0);
  // 2 tau_c x 2 configurations x 2 fields.
  CHECK(p.tasks == 8);
  REQUIRE(p.calibration.size() == 2);
  CHECK(p.calibration[0].configuration == "random");
  CHECK(p.calibration[1].configuration == "partial_tm2");
  double expected = 0.0;
  for (const auto& k : p.calibration) {
    CHECK(k.cpu_per_glider_second >= 0.0);
    expected += k.cpu_per_glider_second * c.gliders * c.duration * 4.0;  // 4 tasks per kind
  }
  CHECK(p.cpu_seconds == doctest::Approx(expected).epsilon(1e-12));
  // The disk projection against a real run of the same sweep: the series
  // scale with rows (number widths vary a little between fields, hence 20%).
  CHECK(!fs::exists(c.out));
  c.out = tmp.path / "run";
  for (const Task& t : prepare_output(c, false)) write_task(c, run_task(c, t));
  double bytes = 0.0;
  for (const auto& e : fs::directory_iterator(task_dir(c)))
    if (e.path().extension() == ".csv") bytes += static_cast<double>(fs::file_size(e.path()));
  CHECK(p.disk_bytes == doctest::Approx(bytes).epsilon(0.2));
}

TEST_CASE("study series = false: no time series, the same results, resumable") {
  TempDir tmp;
  StudyConfig a = tiny(tmp.path / "with_series");
  a.kinds = {"random", "partial"};
  a.memory_s = {2.0};
  StudyConfig b = a;
  b.out = tmp.path / "without";
  b.series = false;
  for (const StudyConfig* c : {&a, &b}) {
    for (const Task& t : prepare_output(*c, false)) write_task(*c, run_task(*c, t));
    (void)write_results(*c);
  }
  for (const Task& t : tasks(b)) {
    CAPTURE(t.id());
    CHECK(task_finished(b, t));
    CHECK(!fs::exists(series_file(b, t)));
    CHECK(fs::exists(series_file(a, t)));
  }
  CHECK(read_file(a.out / "summary.csv") == read_file(b.out / "summary.csv"));
  CHECK(read_file(a.out / "gliders.csv") == read_file(b.out / "gliders.csv"));
  CHECK(read_file(b.out / "config.toml").find("series = false") != std::string::npos);
  // Runs with series keep the config.toml of before the key existed.
  CHECK(read_file(a.out / "config.toml").find("series =") == std::string::npos);
  CHECK(prepare_output(b, true).empty());  // nothing left to run
}

TEST_CASE("study config text: a NUL byte, a second '=', a device and an oversized file are "
          "refused with the whole message; booleans are true or false") {
  using detail::study::check_config_text;
  const auto message = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const soaring::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  // The NUL is shown as \x00 and the rest of the line follows it.
  const std::string nul = message(
      [] { check_config_text(std::string("fields = 2\0 tail\n", 17), "c.toml"); });
  CHECK(nul.find("\\x00 tail") != std::string::npos);
  CHECK(nul.find("c.toml line 1") != std::string::npos);
  const std::string twice = message([] { check_config_text("fields = = 1\n", "c.toml"); });
  CHECK(twice.find("invalid fields") != std::string::npos);
  CHECK(twice.find("c.toml line 1") != std::string::npos);
  // A device would be read without end, a directory is not a config.
  CHECK(message([] { (void)detail::study::read_config_file("/dev/zero"); }).find("regular file") !=
        std::string::npos);
  test::TempDir dir;
  CHECK(message([&] { (void)detail::study::read_config_file(dir.path.string()); })
            .find("regular file") != std::string::npos);
  const auto big = dir.path / "big.toml";
  {
    std::ofstream f(big);
    f << std::string(detail::study::max_config_bytes + 1, '#');
  }
  CHECK(message([&] { (void)detail::study::read_config_file(big.string()); })
            .find("at most 1048576 bytes") != std::string::npos);
  CHECK(detail::study::read_config_file((dir.path / "missing.toml").string()).empty());
  // Booleans.
  CHECK(detail::study::parse_bool("series", " true "));
  CHECK_FALSE(detail::study::parse_bool("series", "0"));
  for (const char* bad : {"2", "-1", "", "truth"}) {
    CAPTURE(bad);
    CHECK(message([&] { (void)detail::study::parse_bool("series", bad); })
              .find("invalid series") != std::string::npos);
  }
}

TEST_CASE("study limits: threads, sigma, playouts and the wind grid are bounded before any "
          "task runs") {
  const auto key = [](const StudyConfig& c) {
    try {
      c.validate();
    } catch (const soaring::invalid_argument& e) {
      return e.parameter();
    }
    return std::string();
  };
  StudyConfig c = StudyConfig::paper();
  CHECK(key(c).empty());
  c.threads = StudyConfig::max_threads;
  CHECK(key(c).empty());
  c.threads = StudyConfig::max_threads + 1;
  CHECK(key(c) == "threads");
  c = StudyConfig::paper();
  c.sigma = StudyConfig::max_sigma;
  CHECK(key(c).empty());
  c.sigma = 1e300;
  CHECK(key(c) == "sigma");
  c = StudyConfig::paper();
  c.planner.playouts = MctsParams::max_playouts + 1;
  CHECK(key(c) == "playouts");
  c = StudyConfig::paper();
  c.planner.wind_grid.spacing = 10.0;  // the suggested spacing: fits
  CHECK(key(c).empty());
  c.planner.wind_grid.spacing = 1e-3;  // ~10^16 nodes per glider
  CHECK(key(c) == "wind-grid");
  // The estimate is the grid WindGrid::reset sizes: one slice of reach
  // R = 1 s x 10 m/s x 1.25 + h at h = 1 m holds (2R/h + 2)^2 (2(R/4 + h)/h + 2)
  // nodes, rounded up.
  WindGridParams g;
  g.spacing = 1.0;
  const double r = 12.5 + 1.0, nx = std::ceil(2.0 * r) + 2.0, nz = std::ceil(2.0 * (0.25 * r + 1.0)) + 2.0;
  CHECK(g.nodes(1, 1.0, 10.0) == nx * nx * nz);
}

TEST_CASE("study output lock: a second run on the same --out is refused while the first holds "
          "it, and a killed holder releases it") {
  test::TempDir dir;
  StudyConfig c = StudyConfig::paper();
  c.out = dir.path / "out";
  const auto refused = [&] {
    try {
      (void)lock_output(c);
    } catch (const soaring::invalid_argument& e) {
      return e.parameter() == "out" &&
             std::string(e.what()).find("in use by another running study") != std::string::npos;
    }
    return false;
  };
  {
    const OutLock held = lock_output(c);
    CHECK(refused());  // another run in this process
  }
  CHECK_FALSE(refused());  // released with its object
  // Another process holds it, then dies by SIGKILL.
  // (The child makes system calls only: no allocation after a fork.)
  const std::string path = c.out.string();
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd < 0 || ::flock(fd, LOCK_EX) != 0)
      ::_exit(1);
    const char byte = 'x';
    (void)!::write(ready[1], &byte, 1);
    for (;;)
      ::pause();
  }
  char byte = 0;
  REQUIRE(::read(ready[0], &byte, 1) == 1);
  CHECK(refused());
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  CHECK_FALSE(refused());
  ::close(ready[0]);
  ::close(ready[1]);
  // No file of the lock's own in --out.
  CHECK(std::filesystem::is_empty(c.out));
}
