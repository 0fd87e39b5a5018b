// The catalogue (soaring/study/catalogue.hpp): the registries' checks, and a
// glider kind, a dynamics model and a kernel registered here, test-only,
// flown through run_task and the study's files with physical oracles; the
// built-in variants against the kinds they vary; the catalogue's kernel
// tables against the tables they replace, bit for bit.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <typeindex>
#include <vector>

#include "soaring/presets/gliders.hpp"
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
  static void add(NewGlider<D>& g) {
    g.add(StraightPilot<D>{});
  }
};

// Adds no glider, or two.
struct NoneKind {
  static constexpr const char* name = "test-none";
  static constexpr const char* column = "none";
  static constexpr const char* description = "adds no glider (test)";
  static constexpr bool uses_memory = false;
  template <Dynamics D>
  static void add(NewGlider<D>&) {}
};
struct TwoKind {
  static constexpr const char* name = "test-two";
  static constexpr const char* column = "two";
  static constexpr const char* description = "adds two gliders (test)";
  static constexpr bool uses_memory = false;
  template <Dynamics D>
  static void add(NewGlider<D>& g) {
    g.add(StraightPilot<D>{});
    g.add(StraightPilot<D>{});
  }
};

// A third aircraft: the paper's glider integrated by Heun's method (a type
// of its own, so a model of its own).
using HeunGlider = WithIntegrator<Glider, Heun>;
struct HeunGliderModel {
  static constexpr const char* name = "test-heun-glider";
  static constexpr const char* description = "the paper's glider, Heun steps (test)";
  static HeunGlider make(const StudyConfig& c) { return HeunGlider(c.glider); }
};

// A kernel: exp(-r / L - |t| / T) with L = 5 l_c, T = tau_c (in t_c).
struct ExponentialKernel {
  double length = 5.0, time = 1.0, sigma2 = 1.0;
  double operator()(double r, double t) const {
    return std::exp(-std::abs(r) / length - std::abs(t) / time);
  }
  double variance() const { return sigma2; }
};
ExponentialKernel exponential_kernel(const WindParams& w) {
  ExponentialKernel k;
  k.time = std::isinf(w.tau_c) ? 1e300 : w.scales.time_to_nd(w.tau_c);
  k.sigma2 = std::pow(w.scales.velocity_to_nd(w.sigma), 2);
  return k;
}

// Registered once per process (the registries refuse a second registration).
void register_test_entries() {
  static const bool done = [] {
    register_glider_kind<StraightKind>();
    register_glider_kind<NoneKind>();
    register_glider_kind<TwoKind>();
    // The new model meets the new kind in this registration.
    register_dynamics<HeunGliderModel, StraightKind>();
    register_kernel("test-exponential", "exp(-r / 5 l_c - |t| / tau_c) (test)",
                    exponential_kernel);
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

TEST_CASE("catalogue: the built-in entries, and the registries' checks name their keys") {
  const std::vector<std::string> names = glider_kind_names();
  for (const char* k : {"random", "partial", "full", "partial-lattice", "full-scalar"})
    CHECK(std::find(names.begin(), names.end(), k) != names.end());
  CHECK(find_glider_kind("partial").uses_memory);
  CHECK(find_glider_kind("partial-lattice").uses_memory);
  CHECK_FALSE(find_glider_kind("full-scalar").uses_memory);
  CHECK(find_glider_kind("full").flies<Glider>());
  CHECK(find_glider_kind("full").flies<Sailplane>());
  CHECK(rejected_key([] { (void)find_glider_kind("greedy"); }) == "kinds");
  const std::vector<std::string> models = dynamics_names();
  CHECK(models.at(0) == "glider");
  CHECK(models.at(1) == "sailplane");
  const std::vector<std::string> kernels = kernel_names();
  CHECK(kernels.at(0) == "kolmogorov");
  CHECK(std::find(kernels.begin(), kernels.end(), "lattice") != kernels.end());
  CHECK(rejected_key([] { (void)find_kernel("von-karman-x"); }) == "kernel");

  GliderKind copy = find_glider_kind("random");
  CHECK(rejected_key([&] { register_glider_kind(copy); }) == "kinds");  // taken
  for (const char* bad : {"", "Random", "two words", "-lead", "trail-", "a_b"}) {
    GliderKind k = copy;
    k.name = bad;
    CAPTURE(bad);
    CHECK(rejected_key([&] { register_glider_kind(k); }) == "kinds");
    DynamicsModel m = find_dynamics("glider");
    m.name = bad;
    CHECK(rejected_key([&] { register_dynamics(m); }) == "dynamics");
    KernelModel r = find_kernel("kolmogorov");
    r.name = bad;
    CHECK(rejected_key([&] { register_kernel(r); }) == "kernel");
  }
  GliderKind no_adder = copy;
  no_adder.name = "test-no-adder";
  no_adder.adders.clear();
  CHECK(rejected_key([&] { register_glider_kind(no_adder); }) == "kinds");
  CHECK(rejected_key([] { (void)find_glider_kind("test-no-adder"); }) == "kinds");
  DynamicsModel glider_again = find_dynamics("glider");
  glider_again.name = "test-glider-again";  // the Glider type under a second name
  CHECK(rejected_key([&] { register_dynamics(glider_again); }) == "dynamics");
  CHECK(rejected_key([] { register_kernel(find_kernel("lattice")); }) == "kernel");  // taken

  StudyConfig c = tiny();
  c.kinds = {"random", "greedy"};
  CHECK(rejected_key([&] { c.validate(); }) == "kinds");
  c = tiny();
  c.kernel = "none";
  CHECK(rejected_key([&] { c.validate(); }) == "kernel");
  c = tiny();
  c.dynamics = "balloon";
  CHECK(rejected_key([&] { c.validate(); }) == "dynamics");
}

TEST_CASE("catalogue: the Kolmogorov and lattice tables of the catalogue are the presets' tables "
          "bit for bit") {
  // The committed sweeps were flown with Tabulated<KolmogorovKernel>; the
  // catalogue's Tabulated<AnyKernel> must hold the same numbers, so that
  // they resume and reproduce.
  WindParams w;
  w.n = 16;
  w.tau_c = 32.0;
  const PartialKernel a = partial_kernel_table(w, 10.5, 20, 0.5);
  const KernelTable b = kernel_table("kolmogorov", w, 10.5, 20, 0.5);
  const Tabulated<LatticeKernel> c = planning_kernel_table(LatticeKernel(w), w, 10.5, 20, 0.5);
  const KernelTable d = kernel_table("lattice", w, 10.5, 20, 0.5);
  REQUIRE(a.r_max() == b.r_max());
  REQUIRE(a.t_max() == b.t_max());
  REQUIRE(b.kernel().target<KolmogorovKernel>() != nullptr);
  CHECK(b.kernel().target<LatticeKernel>() == nullptr);
  CHECK(a.variance() == b.variance());
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 10; ++j) {
      const double r = a.r_max() * i / 40.0, t = a.t_max() * j / 10.0;
      CAPTURE(r);
      CAPTURE(t);
      CHECK(a(r, t) == b(r, t));
      CHECK(c(r, t) == d(r, t));
    }
  // Beyond the table: the exact kernel, through the erased call.
  CHECK(a(2.0 * a.r_max(), 0.0) == b(2.0 * a.r_max(), 0.0));
}

TEST_CASE("catalogue: a registered kind flies through run_task; in still air its straight "
          "glide sinks at the steady 0.6645 m/s") {
  register_test_entries();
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

TEST_CASE("catalogue: a kind that adds no glider or two is refused by name") {
  register_test_entries();
  StudyConfig c = tiny();
  c.kinds = {"test-none", "test-two"};
  CHECK(rejected_key([&] { (void)run_one(c, "test-none"); }) == "kinds");
  CHECK(rejected_key([&] { (void)run_one(c, "test-two"); }) == "kinds");
}

TEST_CASE("catalogue: a registered dynamics model flies the built-in kinds and the kinds its "
          "registration names, through run_task and the study's files") {
  register_test_entries();
  StudyConfig c = tiny();
  c.dynamics = "test-heun-glider";
  c.kinds = {"test-straight", "random", "partial"};
  CHECK_NOTHROW(c.validate());
  // A kind registered without the model is refused before any work.
  StudyConfig no = c;
  no.kinds = {"test-two"};
  CHECK(rejected_key([&] { no.validate(); }) == "kinds");

  // Physical oracle: Heun's steps keep the steady glide, so in still air the
  // straight glider sinks at 0.6645 m/s as with RK4 (the phugoid of the
  // start is damped out by t = 200 s; Heun's error on it is O(dt^2)).
  StudyConfig still = c;
  still.sigma = 0.0;
  still.duration = 300.0;
  still.t0 = 200.0;
  still.t1 = 300.0;
  for (const GliderResult& g : run_one(still, "test-straight").gliders)
    CHECK(g.climb == doctest::Approx(-0.6645).epsilon(1e-4 / 0.6645));

  // The random glider of the new model flies the Glider's moves (the same
  // stream) with other steps: close (Heun against RK4 over 6 s moves the
  // path by ~1e-3 m) but not the same numbers.
  StudyConfig rk4 = c;
  rk4.dynamics = "glider";
  const TaskResult heun = run_one(c, "random"), ref = run_one(rk4, "random");
  REQUIRE(heun.tracks.size() == ref.tracks.size());
  double most = 0.0;
  for (std::size_t i = 0; i < heun.tracks.size(); ++i)
    for (std::size_t j = 0; j < heun.tracks[i].size(); ++j)
      most = std::max(most, std::abs(heun.tracks[i][j].z - ref.tracks[i][j].z));
  CHECK(most > 0.0);
  CHECK(most < 0.05);

  // The model's name in config.toml, so that a resume flies the same model.
  CHECK(to_toml(c).find("dynamics = \"test-heun-glider\"\n") != std::string::npos);
  const TaskResult p = run_one(c, "partial");
  CHECK(p.gliders.size() == 2);
}

TEST_CASE("catalogue: a registered kernel is the partial kind's prior through the key kernel") {
  register_test_entries();
  StudyConfig c = tiny();
  c.kinds = {"partial"};
  c.kernel = "test-exponential";
  CHECK_NOTHROW(c.validate());
  CHECK(to_toml(c).find("kernel = \"test-exponential\"\n") != std::string::npos);
  CHECK(to_toml(tiny()).find("kernel") == std::string::npos);  // the default: as before the key

  // The table is the registered kernel's: it interpolates exp(-r/L - t/T)
  // within its measured maximum error (measured on the doubled grid and
  // random points; twice it leaves room for a point between them).
  const WindParams w = c.wind(16.0, 1);
  const KernelTable table = kernel_table("test-exponential", w, 2.5, 4, 0.5);
  const ExponentialKernel exact = exponential_kernel(w);
  REQUIRE(table.kernel().target<ExponentialKernel>() != nullptr);
  for (double r : {0.5, 3.0, 20.0})
    for (double t : {0.0, 0.1, 0.4})
      CHECK(std::abs(table(r, t) - exact(r, t)) <= 2.0 * table.max_error() + 1e-12);
  CHECK(table.variance() == exact.variance());

  // Another prior, other predictions: the flights differ from Kolmogorov's.
  const TaskResult e = run_one(c, "partial");
  c.kernel = "kolmogorov";
  const TaskResult k = run_one(c, "partial");
  CHECK(e.gliders != k.gliders);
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

TEST_CASE("catalogue: the planner's kernel table reaches as far as the glider flies; the "
          "Glider's is the half box diagonal for every committed setting") {
  WindParams w;
  w.n = 8;
  const FourierWind wind(w);
  SharedObjects shared;
  const auto reach = [&](const auto& dynamics, int memory_samples, int depth) {
    GliderSpec spec;
    spec.memory_samples = memory_samples;
    spec.planner.depth = depth;
    NewGlider<std::remove_cvref_t<decltype(dynamics)>> g(
        spec, wind, dynamics, shared, [](auto) {}, [](auto) {});
    return std::pair{g.reach(), g.kernel_table().r_max()};
  };
  const double half_diagonal = w.scales.length_to_nd(w.box_size) * std::sqrt(3.0) / 2.0;
  // The Glider at the paper's settings (M = 50, depth 20: 1.1 x 10 m/s x
  // 35.5 s = 390.5 m) and the reference preset's (1 s decisions, depth 12,
  // v_c = 9.90 m/s: 1.1 x 9.90 x 38 s = 414 m): within 433 m, so the table
  // is the one the committed sweeps were flown with.
  const auto [paper_reach, paper_r] = reach(Glider(), 50, 20);
  CHECK(paper_reach == doctest::Approx(1.1 * 10.0 * 35.5));
  CHECK(paper_r == half_diagonal);
  const StudyConfig ref = StudyConfig::reference();
  const auto [ref_reach, ref_r] = reach(Glider(ref.glider), 50, 12);
  CHECK(ref_reach < w.box_size * std::sqrt(3.0) / 2.0);
  CHECK(ref_r == half_diagonal);
  // The Sailplane starts at 26.7 m/s: at M = 40 (t_m = 20 s) its reach,
  // 1.1 x 26.7 x 30.5 s = 896 m, is beyond the diagonal, and the table covers it.
  const Sailplane sailplane;
  const auto [sail_reach, sail_r] = reach(sailplane, 40, 20);
  CHECK(sail_reach == doctest::Approx(1.1 * 26.7 * 30.5).epsilon(2e-3));
  CHECK(sail_r == doctest::Approx(w.scales.length_to_nd(sail_reach)));
}
