// Parameter sweeps: every public parameter struct and validating constructor
// fed NaN, +-infinity, its boundary values and the values just outside them,
// and out-of-range enum values. Oracle: the allowed ranges documented at each
// member (and in docs/*.md); a value inside must be accepted, a value outside
// must throw soaring::invalid_argument whose parameter() names the field.
// One CHECK per case, the case named by CAPTURE.

#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "support.hpp"

using namespace soaring;

namespace {

constexpr double nan_ = std::numeric_limits<double>::quiet_NaN();
constexpr double inf_ = std::numeric_limits<double>::infinity();
constexpr double tiny_ = std::numeric_limits<double>::denorm_min();
constexpr int int_min_ = std::numeric_limits<int>::min();
constexpr int int_max_ = std::numeric_limits<int>::max();

// The value next to x towards `to` (just inside or just outside a bound).
double next(double x, double to) { return std::nextafter(x, to); }

struct Case {
  std::string name;
  std::function<void()> run;
  std::string expected;  // the parameter() of the throw; empty: accepted
};

// The parameter() thrown by f, "" if it returns, "<other exception>" if it
// throws anything but soaring::invalid_argument.
std::string thrown(const std::function<void()>& f) {
  try {
    f();
  } catch (const soaring::invalid_argument& e) {
    return e.parameter().empty() ? "<unnamed>" : e.parameter();
  } catch (...) {
    return "<other exception>";
  }
  return {};
}

template <class T>
std::string text(const T& v) {
  std::ostringstream s;
  s.precision(17);
  if constexpr (std::is_enum_v<T>)
    s << "enum " << static_cast<long long>(v);
  else
    s << v;
  return s.str();
}

// Cases for one member: `base` with the member set to each value, checked by
// `check`; values in `ok` must pass, values in `bad` must throw naming
// `expected` (the member's own name unless given).
template <class P, class T>
void member(std::vector<Case>& out, const P& base, std::function<void(const P&)> check,
            const std::string& name, std::function<void(P&, T)> set, std::vector<T> ok,
            std::vector<T> bad, const std::string& expected = {}) {
  for (const T v : ok) {
    P p = base;
    set(p, v);
    out.push_back({name + " = " + text(v) + " (accepted)", [p, check] { check(p); }, ""});
  }
  for (const T v : bad) {
    P p = base;
    set(p, v);
    out.push_back({name + " = " + text(v), [p, check] { check(p); },
                   expected.empty() ? name : expected});
  }
}

void run_cases(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    CAPTURE(c.name);
    CHECK(thrown(c.run) == c.expected);
  }
}

const std::vector<double> non_finite = {nan_, inf_, -inf_};
// Bad values of a "finite number > 0".
const std::vector<double> not_positive = {0.0, -0.0, -tiny_, -1.0, nan_, inf_, -inf_};

}  // namespace

TEST_CASE("Scales, WindParams and the wind's constructors reject bad values by name") {
  std::vector<Case> cases;
  const auto scales = [](const Scales& s) { s.validate(); };
  member<Scales, double>(cases, {}, scales, "Scales.velocity", [](Scales& s, double v) { s.velocity = v; },
                         {tiny_, 10.0, 1e300}, not_positive);
  member<Scales, double>(cases, {}, scales, "Scales.time", [](Scales& s, double v) { s.time = v; },
                         {tiny_, 1.0}, not_positive);
  cases.push_back({"Scales::from_gravity(0)", [] { (void)Scales::from_gravity(0.0); }, "Scales.gravity"});
  cases.push_back({"Scales::from_gravity(NaN)", [] { (void)Scales::from_gravity(nan_); }, "Scales.gravity"});
  cases.push_back({"Scales::from_gravity(9.81, inf)", [] { (void)Scales::from_gravity(9.81, inf_); },
                   "Scales.velocity"});
  cases.push_back({"Scales::from_length_and_gravity(-1, 9.81)",
                   [] { (void)Scales::from_length_and_gravity(-1.0, 9.81); }, "Scales.length"});
  cases.push_back({"Scales::from_length_and_gravity(10, -inf)",
                   [] { (void)Scales::from_length_and_gravity(10.0, -inf_); }, "Scales.gravity"});

  const auto wind = [](const WindParams& p) { p.validate(); };
  member<WindParams, int>(cases, {}, wind, "WindParams.n", [](WindParams& p, int v) { p.n = v; },
                          {4, 6, 512}, {2, 3, 5, 511, 513, 514, 0, -4, int_min_, int_max_});
  member<WindParams, double>(cases, {}, wind, "WindParams.box_size",
                             [](WindParams& p, double v) { p.box_size = v; }, {tiny_, 500.0},
                             not_positive);
  member<WindParams, double>(cases, {}, wind, "WindParams.sigma",
                             [](WindParams& p, double v) { p.sigma = v; }, {0.0, 1.0},
                             {-tiny_, -1.0, nan_, inf_, -inf_});
  member<WindParams, double>(cases, {}, wind, "WindParams.tau_c",
                             [](WindParams& p, double v) { p.tau_c = v; },
                             {tiny_, 32.0, WindParams::frozen}, {0.0, -0.0, -1.0, nan_, -inf_});
  member<WindParams, double>(cases, {}, wind, "WindParams.scales.velocity",
                             [](WindParams& p, double v) { p.scales.velocity = v; }, {},
                             {0.0, nan_, inf_}, "Scales.velocity");
  member<WindParams, double>(cases, {}, wind, "WindParams.scales.time",
                             [](WindParams& p, double v) { p.scales.time = v; }, {},
                             {-1.0, nan_, -inf_}, "Scales.time");
  // The constructors that take WindParams validate them.
  const auto kolmogorov = [](const WindParams& p) { (void)KolmogorovKernel(p); };
  WindParams small;
  small.n = 4;
  member<WindParams, int>(cases, small, kolmogorov, "KolmogorovKernel(WindParams.n)",
                          [](WindParams& p, int v) { p.n = v; }, {4}, {3, 514}, "WindParams.n");
  member<WindParams, double>(cases, small, kolmogorov, "KolmogorovKernel(WindParams.tau_c)",
                             [](WindParams& p, double v) { p.tau_c = v; }, {WindParams::frozen},
                             {nan_, -inf_, 0.0}, "WindParams.tau_c");
  member<WindParams, double>(cases, small, kolmogorov, "KolmogorovKernel(WindParams.sigma)",
                             [](WindParams& p, double v) { p.sigma = v; }, {}, {nan_, -1.0},
                             "WindParams.sigma");
  const auto fourier = [](const WindParams& p) { (void)FourierWind(p); };
  member<WindParams, int>(cases, small, fourier, "FourierWind(WindParams.n)",
                          [](WindParams& p, int v) { p.n = v; }, {4}, {0, 7}, "WindParams.n");
  const KolmogorovKernel kernel(small);
  member<double, double>(cases, 0.0, [&kernel](const double& r) { (void)kernel.spectral_rule(r); },
                         "KolmogorovKernel::spectral_rule r_limit", [](double& r, double v) { r = v; },
                         {0.0, 1.0}, {-tiny_, -1.0, nan_, inf_, -inf_});

  const auto thermal = [](const ThermalParams& p) { (void)Thermal(p); };
  for (const char* axis : {"x", "y"}) {
    const bool x = std::string(axis) == "x";
    member<ThermalParams, double>(cases, {}, thermal, std::string("ThermalParams.") + axis,
                                  [x](ThermalParams& p, double v) { (x ? p.x : p.y) = v; },
                                  {-1e300, 0.0, 1e300}, non_finite);
  }
  member<ThermalParams, double>(cases, {}, thermal, "ThermalParams.strength",
                                [](ThermalParams& p, double v) { p.strength = v; }, {-3.0, 0.0, 3.0},
                                non_finite);
  member<ThermalParams, double>(cases, {}, thermal, "ThermalParams.radius",
                                [](ThermalParams& p, double v) { p.radius = v; }, {tiny_, 40.0},
                                not_positive);
  member<ThermalParams, double>(cases, {}, thermal, "ThermalParams.scales.velocity",
                                [](ThermalParams& p, double v) { p.scales.velocity = v; }, {},
                                {0.0, nan_}, "Scales.velocity");
  Thermal field;
  member<double, double>(cases, 0.0, [&field](const double& dt) { field.advance(dt); },
                         "Thermal::advance dt", [](double& d, double v) { d = v; }, {0.5},
                         not_positive);
  run_cases(cases);
}

TEST_CASE("GliderParams, SailplaneParams and states reject bad values by name") {
  std::vector<Case> cases;
  const auto glider = [](const GliderParams& p) { (void)Glider(p); };
  member<GliderParams, double>(cases, {}, glider, "GliderParams.lift_coefficient",
                               [](GliderParams& p, double v) { p.lift_coefficient = v; },
                               {1e-3, 1.0, 1e3}, not_positive);
  member<GliderParams, double>(cases, {}, glider, "GliderParams.drag_coefficient",
                               [](GliderParams& p, double v) { p.drag_coefficient = v; },
                               {1e-3, 1.0 / 15.0}, not_positive);
  // bank_step_deg in (0, 90]; with the limit 0 every step divides it.
  GliderParams level_only;
  level_only.bank_limit_deg = 0.0;
  member<GliderParams, double>(cases, level_only, glider, "GliderParams.bank_step_deg",
                               [](GliderParams& p, double v) { p.bank_step_deg = v; },
                               {1e-3, 10.0, 90.0}, {next(90.0, 100.0), 0.0, -10.0, nan_, inf_, -inf_});
  // bank_limit_deg in [0, 90), a multiple of the step (10 deg).
  member<GliderParams, double>(cases, {}, glider, "GliderParams.bank_limit_deg",
                               [](GliderParams& p, double v) { p.bank_limit_deg = v; },
                               {0.0, 10.0, 80.0},
                               {-tiny_, -10.0, 90.0, 100.0, 45.0, 40.001, nan_, inf_, -inf_});
  // A step that divides the limit into more levels than an int holds (2^60
  // here) must not pass as "a multiple": max_bank_level() would overflow.
  member<GliderParams, double>(cases, {}, glider, "GliderParams.bank_step_deg (over 1000 levels)",
                               [](GliderParams& p, double v) { p.bank_step_deg = v; },
                               {40.0 / 1000.0}, {std::ldexp(40.0, -60), std::ldexp(40.0, -20)},
                               "GliderParams.bank_limit_deg");
  member<GliderParams, double>(cases, {}, glider, "GliderParams.dt",
                               [](GliderParams& p, double v) { p.dt = v; }, {0.05, 0.5, 0.25},
                               not_positive);
  // dt must divide the decision interval (0.5 s): the interval is named.
  member<GliderParams, double>(cases, {}, glider, "GliderParams.dt (not dividing)",
                               [](GliderParams& p, double v) { p.dt = v; }, {},
                               {0.3, 0.6, next(0.5, 1.0) * 1.001, std::ldexp(0.5, -40)},
                               "GliderParams.decision_interval");
  member<GliderParams, double>(cases, {}, glider, "GliderParams.decision_interval",
                               [](GliderParams& p, double v) { p.decision_interval = v; },
                               {0.05, 0.5, 1.0}, {0.0, -0.5, 0.025, 0.52, nan_, inf_, -inf_});
  member<GliderParams, double>(cases, {}, glider, "GliderParams.scales.time",
                               [](GliderParams& p, double v) { p.scales.time = v; }, {}, {0.0, inf_},
                               "Scales.time");

  const auto sailplane = [](const SailplaneParams& p) { (void)Sailplane(p); };
  using SP = SailplaneParams;
  member<SP, double>(cases, {}, sailplane, "SailplaneParams.zero_lift_drag",
                     [](SP& p, double v) { p.zero_lift_drag = v; }, {1e-3}, not_positive);
  member<SP, double>(cases, {}, sailplane, "SailplaneParams.induced_drag_factor",
                     [](SP& p, double v) { p.induced_drag_factor = v; }, {0.0, 0.0165},
                     {-tiny_, nan_, inf_, -inf_});
  member<SP, double>(cases, {}, sailplane, "SailplaneParams.wing_loading",
                     [](SP& p, double v) { p.wing_loading = v; }, {35.0}, not_positive);
  member<SP, double>(cases, {}, sailplane, "SailplaneParams.air_density",
                     [](SP& p, double v) { p.air_density = v; }, {1.225}, not_positive);
  member<SP, double>(cases, {}, sailplane, "SailplaneParams.lift_coefficient_min",
                     [](SP& p, double v) { p.lift_coefficient_min = v; }, {0.3, 0.4},
                     {0.0, -0.3, nan_, inf_, -inf_});
  // max >= min (0.3), min + a whole number (<= 1000) of steps (0.1).
  member<SP, double>(cases, {}, sailplane, "SailplaneParams.lift_coefficient_max",
                     [](SP& p, double v) { p.lift_coefficient_max = v; }, {0.3, 1.4, 100.3},
                     {next(0.3, 0.0), 1.45, 100.4, nan_, inf_, -inf_});
  member<SP, double>(cases, {}, sailplane, "SailplaneParams.lift_coefficient_step",
                     [](SP& p, double v) { p.lift_coefficient_step = v; }, {0.1, 1.1, 0.0011},
                     {0.0, -0.1, nan_, inf_, -inf_});
  member<SP, double>(cases, {}, sailplane, "SailplaneParams.lift_coefficient_step (not whole)",
                     [](SP& p, double v) { p.lift_coefficient_step = v; }, {},
                     {0.3, 0.001, 2.0}, "SailplaneParams.lift_coefficient_max");
  member<SP, double>(cases, {}, sailplane, "SailplaneParams.bank_step_deg",
                     [](SP& p, double v) { p.bank_step_deg = v; }, {10.0}, {nan_, 0.0, 95.0});
  member<SP, double>(cases, {}, sailplane, "SailplaneParams.bank_limit_deg",
                     [](SP& p, double v) { p.bank_limit_deg = v; }, {40.0}, {90.0, 35.0, -inf_});
  member<SP, double>(cases, {}, sailplane, "SailplaneParams.dt",
                     [](SP& p, double v) { p.dt = v; }, {0.05}, {0.0, nan_});

  // States: finite, the bank a whole level within the limit.
  const Glider g;
  const auto state = [&g](const GliderState& s) { g.validate(s); };
  const GliderState level{{0.0, 0.0, 10.0}, {1.0, 0.0, 0.0}, 0.0};
  member<GliderState, double>(cases, level, state, "GliderState.position",
                              [](GliderState& s, double v) { s.position.y = v; }, {-1e300, 1e300},
                              non_finite);
  member<GliderState, double>(cases, level, state, "GliderState.velocity",
                              [](GliderState& s, double v) { s.velocity.z = v; }, {-5.0, 5.0},
                              non_finite);
  const double step = g.params().bank_step();
  member<GliderState, double>(cases, level, state, "GliderState.bank",
                              [](GliderState& s, double v) { s.bank = v; },
                              {-4 * step, 4 * step, 0.0},
                              {5 * step, -5 * step, 0.5 * step, nan_, inf_, -inf_});
  run_cases(cases);
}

TEST_CASE("MctsParams and the planner's grids reject bad values by name") {
  std::vector<Case> cases;
  const auto mcts = [](const MctsParams& p) { p.validate(); };
  member<MctsParams, int>(cases, {}, mcts, "MctsParams.depth", [](MctsParams& p, int v) { p.depth = v; },
                          {1, 20, 200}, {0, 201, -1, int_min_, int_max_});
  member<MctsParams, int>(cases, {}, mcts, "MctsParams.playouts",
                          [](MctsParams& p, int v) { p.playouts = v; }, {1, 10000}, {0, -5, int_min_});
  member<MctsParams, double>(cases, {}, mcts, "MctsParams.exploration",
                             [](MctsParams& p, double v) { p.exploration = v; }, {0.0, 0.5, 1e300},
                             {-tiny_, -0.1, nan_, inf_, -inf_});
  member<MctsParams, MctsChoice>(cases, {}, mcts, "MctsParams.choice",
                                 [](MctsParams& p, MctsChoice v) { p.choice = v; },
                                 {MctsChoice::best_mean, MctsChoice::most_visited},
                                 {static_cast<MctsChoice>(2), static_cast<MctsChoice>(99),
                                  static_cast<MctsChoice>(-1)});
  member<MctsParams, int>(cases, {}, mcts, "MctsParams.segment_steps",
                          [](MctsParams& p, int v) { p.segment_steps = v; }, {1, 10, 1000},
                          {0, 1001, -1});
  member<MctsParams, int>(cases, {}, mcts, "MctsParams.batch", [](MctsParams& p, int v) { p.batch = v; },
                          {1, 8, MctsParams::max_batch}, {0, MctsParams::max_batch + 1, -8});
  // The grid lookup needs a grid: a spacing > 0.
  const auto gridded = [](const MctsParams& p) {
    (void)Mcts<NoInformation, Glider, Uct, HeldWind<IntegratedFlow, GridLookup>>(Glider{}, p, 1, 0);
  };
  member<MctsParams, double>(cases, {}, gridded, "Mcts<..., GridLookup>(MctsParams.wind_grid.spacing)",
                             [](MctsParams& p, double v) { p.wind_grid.spacing = v; }, {10.0, 1e-3},
                             {0.0}, "MctsParams.wind_grid.spacing");
  // Nested structs are validated with the planner's, under their own names.
  member<MctsParams, int>(cases, {}, mcts, "MctsParams.map.speed_cells",
                          [](MctsParams& p, int v) { p.map.speed_cells = v; }, {}, {3},
                          "SegmentMapParams.speed_cells");
  member<MctsParams, double>(cases, {}, mcts, "MctsParams.wind_grid.reach_factor",
                             [](MctsParams& p, double v) { p.wind_grid.reach_factor = v; }, {}, {nan_},
                             "WindGridParams.reach_factor");
  // The constructor validates.
  const auto planner = [](const MctsParams& p) { (void)Mcts<NoInformation>(Glider{}, p, 1, 0); };
  member<MctsParams, int>(cases, {}, planner, "Mcts(MctsParams.depth)",
                          [](MctsParams& p, int v) { p.depth = v; }, {1}, {0, 201}, "MctsParams.depth");

  using SM = SegmentMapParams;
  const auto map = [](const SM& p) { p.validate(); };
  for (const bool speed : {true, false}) {
    member<SM, int>(cases, {}, map, speed ? "SegmentMapParams.speed_cells" : "SegmentMapParams.climb_cells",
                    [speed](SM& p, int v) { (speed ? p.speed_cells : p.climb_cells) = v; },
                    {4, 32, 4096}, {3, 4097, 0, -32});
  }
  member<SM, double>(cases, {}, map, "SegmentMapParams.speed_min",
                     [](SM& p, double v) { p.speed_min = v; }, {tiny_, 0.4, next(2.2, 0.0)},
                     not_positive);
  member<SM, double>(cases, {}, map, "SegmentMapParams.speed_max",
                     [](SM& p, double v) { p.speed_max = v; }, {next(0.4, 1.0), 2.2},
                     {0.4, 0.1, nan_, inf_, -inf_});
  member<SM, double>(cases, {}, map, "SegmentMapParams.climb_max",
                     [](SM& p, double v) { p.climb_max = v; }, {tiny_, 0.6}, not_positive);
  member<SM, int>(cases, {}, map, "SegmentMapParams.substeps", [](SM& p, int v) { p.substeps = v; },
                  {1, 8, 1000}, {0, 1001, -1});

  using WG = WindGridParams;
  const auto grid = [](const WG& p) { p.validate(); };
  member<WG, double>(cases, {}, grid, "WindGridParams.spacing", [](WG& p, double v) { p.spacing = v; },
                     {0.0, tiny_, 10.0}, {-tiny_, -10.0, nan_, inf_, -inf_});
  member<WG, double>(cases, {}, grid, "WindGridParams.reach_factor",
                     [](WG& p, double v) { p.reach_factor = v; }, {1.0, 1.25, 1e300},
                     {next(1.0, 0.0), 0.0, nan_, inf_, -inf_});
  run_cases(cases);
}

TEST_CASE("predictor, kernel and flight parameters reject bad values by name") {
  std::vector<Case> cases;
  const auto validate_gp_params = [](const GpParams& p) { p.validate(); };
  member<GpParams, int>(cases, {}, validate_gp_params, "GpParams.memory_samples",
                        [](GpParams& p, int v) { p.memory_samples = v; },
                        {1, 50, GpParams::max_memory_samples},
                        {0, -1, GpParams::max_memory_samples + 1, int_min_});
  member<GpParams, double>(cases, {}, validate_gp_params, "GpParams.nugget",
                           [](GpParams& p, double v) { p.nugget = v; },
                           {tiny_, 1e-6, 1.0}, {0.0, -1e-6, next(1.0, 2.0), nan_, inf_, -inf_});
  member<GpParams, int>(cases, {}, validate_gp_params, "GpParams.refactor_every",
                        [](GpParams& p, int v) { p.refactor_every = v; }, {1, int_max_}, {0, -1, int_min_});
  member<GpParams, double>(cases, {}, validate_gp_params, "GpParams.min_pivot",
                           [](GpParams& p, double v) { p.min_pivot = v; }, {tiny_, next(1.0, 0.0)},
                           {0.0, 1.0, -1e-9, nan_, inf_, -inf_});
  member<GpParams, double>(cases, {}, validate_gp_params, "GpParams.max_residual",
                           [](GpParams& p, double v) { p.max_residual = v; }, {tiny_, next(1.0, 0.0)},
                           {0.0, 1.0, -1e-9, nan_, inf_, -inf_});
  // The constructor validates, and needs a kernel with a variance > 0.
  const auto gp_ctor = [](const GpParams& p) {
    (void)GaussianProcess<SquaredExponentialKernel>(SquaredExponentialKernel{}, p);
  };
  member<GpParams, int>(cases, {}, gp_ctor, "GaussianProcess(GpParams.memory_samples)",
                        [](GpParams& p, int v) { p.memory_samples = v; }, {1}, {0},
                        "GpParams.memory_samples");
  member<double, double>(
      cases, 1.0,
      [](const double& s2) {
        (void)GaussianProcess<SquaredExponentialKernel>(SquaredExponentialKernel{1.0, 1.0, s2});
      },
      "GaussianProcess kernel.variance()", [](double& s, double v) { s = v; }, {1e-6, 1.0},
      {0.0});
  // A kernel with a validate() is checked first: SquaredExponentialKernel
  // allows sigma2 = 0 (above), not a NaN or infinite one.
  member<double, double>(
      cases, 1.0,
      [](const double& s2) {
        (void)GaussianProcess<SquaredExponentialKernel>(SquaredExponentialKernel{1.0, 1.0, s2});
      },
      "SquaredExponentialKernel.sigma2", [](double& s, double v) { s = v; }, {},
      {nan_, inf_, -1.0});

  using FI = FullInformationParams;
  const auto full = [](const FI& p) { p.validate(); };
  member<FI, SpatialLookup>(cases, {}, full, "FullInformationParams.lookup",
                            [](FI& p, SpatialLookup v) { p.lookup = v; },
                            {SpatialLookup::lattice, SpatialLookup::direct},
                            {static_cast<SpatialLookup>(2), static_cast<SpatialLookup>(99)});
  member<FI, LatticeFft>(cases, {}, full, "FullInformationParams.lattice_fft",
                         [](FI& p, LatticeFft v) { p.lattice_fft = v; },
                         {LatticeFft::paired_float, LatticeFft::planes_double},
                         {static_cast<LatticeFft>(2), static_cast<LatticeFft>(99)});
  member<FI, int>(cases, {}, full, "FullInformationParams.oversample",
                  [](FI& p, int v) { p.oversample = v; }, {1, 4}, {0, 5, -2});
  member<FI, Interpolation>(cases, {}, full, "FullInformationParams.interpolation",
                            [](FI& p, Interpolation v) { p.interpolation = v; },
                            {Interpolation::tricubic, Interpolation::trilinear},
                            {static_cast<Interpolation>(2), static_cast<Interpolation>(99)});
  member<FI, double>(cases, {}, full, "FullInformationParams.horizon",
                     [](FI& p, double v) { p.horizon = v; }, {tiny_, 10.5}, not_positive);
  member<FI, double>(cases, {}, full, "FullInformationParams.node_spacing",
                     [](FI& p, double v) { p.node_spacing = v; }, {3.5, 1e300}, not_positive);
  // At most max_nodes = 64 time nodes: horizon / node_spacing <= 63.
  member<FI, double>(cases, {}, full, "FullInformationParams.horizon (nodes)",
                     [](FI& p, double v) { p.horizon = v; }, {63 * 3.5},
                     {next(63 * 3.5, 1e3), 1e300}, "FullInformationParams.node_spacing");

  const auto flight = [](const FlightParams& p) { p.validate(0.05); };
  for (const std::string name : {"sample_interval", "field_step", "record_interval"}) {
    const auto set = [name](FlightParams& p, double v) {
      (name == "sample_interval" ? p.sample_interval
                                 : name == "field_step" ? p.field_step : p.record_interval) = v;
    };
    member<FlightParams, double>(cases, {}, flight, "FlightParams." + name, set,
                                 {0.05, 0.5, 100.0}, {0.0, -0.5, 0.025, 0.07, 0.52, nan_, inf_, -inf_});
  }
  member<FlightParams, GustTerm>(cases, {}, flight, "FlightParams.gust",
                                 [](FlightParams& p, GustTerm v) { p.gust = v; },
                                 {GustTerm::residual, GustTerm::integrated},
                                 {static_cast<GustTerm>(2), static_cast<GustTerm>(99)});

  const auto se = [](const SquaredExponentialKernel& k) { k.validate(); };
  using SE = SquaredExponentialKernel;
  member<SE, double>(cases, {}, se, "SquaredExponentialKernel.length",
                     [](SE& k, double v) { k.length = v; }, {tiny_, 1.0}, not_positive);
  member<SE, double>(cases, {}, se, "SquaredExponentialKernel.time", [](SE& k, double v) { k.time = v; },
                     {tiny_, 1.0, inf_}, {0.0, -1.0, nan_, -inf_});
  member<SE, double>(cases, {}, se, "SquaredExponentialKernel.sigma2",
                     [](SE& k, double v) { k.sigma2 = v; }, {0.0, 1.0}, {-tiny_, nan_, inf_, -inf_});

  const auto options = [](const TableOptions& o) { o.validate(); };
  member<TableOptions, int>(cases, {}, options, "TableOptions.r_cells",
                            [](TableOptions& o, int v) { o.r_cells = v; }, {2, 8192}, {1, 0, 8193});
  member<TableOptions, int>(cases, {}, options, "TableOptions.t_cells",
                            [](TableOptions& o, int v) { o.t_cells = v; }, {1, 8192}, {0, -1, 8193});
  member<TableOptions, int>(cases, {}, options, "TableOptions.random_checks",
                            [](TableOptions& o, int v) { o.random_checks = v; }, {0, 100'000'000},
                            {-1, 100'000'001});
  // Tabulated's ranges (a cheap kernel and a small table for the accepted ones).
  TableOptions small;
  small.r_cells = 4;
  small.t_cells = 2;
  small.random_checks = 0;
  const auto table = [small](const std::array<double, 2>& range) {
    (void)Tabulated<SquaredExponentialKernel>(SquaredExponentialKernel{}, range[0], range[1], small);
  };
  using Range = std::array<double, 2>;
  member<Range, double>(cases, {1.0, 1.0}, table, "Tabulated r_max",
                        [](Range& r, double v) { r[0] = v; }, {1e-3, 1.0}, not_positive);
  member<Range, double>(cases, {1.0, 1.0}, table, "Tabulated t_max",
                        [](Range& r, double v) { r[1] = v; }, {0.0, 1.0},
                        {-tiny_, -1.0, nan_, inf_, -inf_});
  member<TableOptions, int>(
      cases, small,
      [](const TableOptions& o) {
        (void)Tabulated<SquaredExponentialKernel>(SquaredExponentialKernel{}, 1.0, 1.0, o);
      },
      "Tabulated(TableOptions.r_cells)", [](TableOptions& o, int v) { o.r_cells = v; }, {2}, {1},
      "TableOptions.r_cells");

  member<double, double>(cases, 0.0, [](const double& s2) { (void)NoInformation(s2); },
                         "NoInformation sigma2", [](double& s, double v) { s = v; }, {0.0, 1.0},
                         {-tiny_, -1.0, nan_, inf_, -inf_});
  run_cases(cases);
}
