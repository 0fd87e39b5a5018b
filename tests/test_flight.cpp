// Flights: the runner of one field and many gliders (docs/flight.md), the
// thermal test of the full-information planner, energy accounting along the
// true path and thread-count independence.

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "soaring/kernel/kolmogorov.hpp"
#include "soaring/kernel/tabulated.hpp"
#include "soaring/predict/gaussian_process.hpp"
#include "soaring/predict/known_wind.hpp"
#include "soaring/predict/no_information.hpp"
#include "soaring/sim/flight.hpp"
#include "soaring/presets/gliders.hpp"
#include "soaring/sim/statistics.hpp"
#include "soaring/wind/fourier_wind.hpp"
#include "soaring/wind/thermal.hpp"
#include "support.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

using namespace soaring;
using soaring::test::make_wind;

namespace {

double track_climb(std::span<const FlightRow> rows, double t0, double t1) {
  std::vector<double> t, z;
  for (const FlightRow& r : rows) {
    t.push_back(r.t);
    z.push_back(r.z);
  }
  return climb_rate(t, z, t0, t1);
}

}  // namespace

TEST_CASE("in a thermal the full-information MCTS glider circles and climbs, the random one sinks") {
  // A steady 3 m/s thermal of radius 40 m. Circling at 30-40 deg (radius
  // 15-20 m) inside it gives ~2.3-2.6 m/s of lift against 0.8-1 m/s of sink:
  // a climb of ~1.5 m/s once centred. Random gliders started at the same
  // points wander out of it and sink (0.80 m/s in still air).
  const Thermal thermal(ThermalParams{});
  using Full = SharedMctsPilot<KnownWind<Thermal>>;
  const KnownWind<Thermal> known(thermal);
  Thermal field = thermal;
  const Glider glider;
  MctsParams mp;
  mp.playouts = 3000;
  Flight<Thermal, Glider, Full, RandomPilot<Glider>> flight(field, glider);
  const std::vector<GliderState> starts = {
      {{0.0, -5.0, 10.0}, {1.0, 0.0, 0.0}, 0.0},
      {{4.0, 3.0, 10.0}, {0.0, 1.0, 0.0}, 0.0},
  };
  for (std::size_t i = 0; i < starts.size(); ++i) {
    flight.add(Full(known, glider, mp, 3, i), starts[i]);
    flight.add(RandomPilot(glider, 3, i), starts[i]);
  }
  flight.run(150.0);
  for (std::size_t i = 0; i < flight.size(); ++i) {
    const double c = track_climb(flight.track(i), 50.0, 150.0);
    const bool planner = i % 2 == 0;
    MESSAGE("glider " << i << std::string(planner ? " (MCTS)" : " (random)") << " climb " << c
                      << " m/s");
    if (planner) {
      CHECK(c > 0.5);
      // Circling: it stays within 3 radii of the axis.
      const GliderState& s = flight.state(i);
      CHECK(std::hypot(s.position.x, s.position.y) < 12.0);
    } else {
      CHECK(c < 0.0);
    }
  }
}

TEST_CASE("along a flight in a Fourier field the energy components add up to the change of eps") {
  // The field is piecewise constant in time (updated every 0.5 s), so
  // d eps/dt = -c_D V^3 + w_z - v . (u . grad) w between updates and eps jumps
  // at updates; the Flight integrates the first with the RK4 stages (exact
  // Jacobian) and adds the jumps to the gust term. What remains is the RK4
  // error of eps over 60 s at dt = 0.05 s: |eps4| ~ (h omega)^5 per step with
  // the phugoid omega ~ 1.4 ~ 1e-8 per step, 1200 steps ~ 1e-5 of l_c at
  // most, 1e-4 m; measured <= 3e-6 m. Bound 1e-4 m (energy heights).
  // The default GustTerm::residual flight of the same gliders must give the
  // same gust (it is the residual of the same states) to that error too.
  FourierWind wind = make_wind(16, 3, 16.0);
  FourierWind wind2 = wind;
  const Glider glider;
  FlightParams fp;
  fp.gust = GustTerm::integrated;
  Flight<FourierWind, Glider, RandomPilot<Glider>> flight(wind, glider, fp);
  Flight<FourierWind, Glider, RandomPilot<Glider>> residual(wind2, glider);
  for (std::uint64_t i = 0; i < 4; ++i) {
    const GliderState s = initial_state(glider, wind.box_length(), 9, i);
    flight.add(RandomPilot(glider, 9, i), s);
    residual.add(RandomPilot(glider, 9, i), s);
  }
  flight.run(60.0);
  residual.run(60.0);
  for (std::size_t i = 0; i < flight.size(); ++i) {
    const auto rows = flight.track(i);
    const auto rrows = residual.track(i);
    REQUIRE(rrows.size() == rows.size());
    // Same states (the wind at the stages is the same number either way).
    CHECK(rrows.back().z == rows.back().z);
    CHECK(std::abs(rrows.back().gust - rows.back().gust) < 1e-4);
    REQUIRE(rows.size() == 121);  // 0, 0.5, ..., 60 s
    CHECK(rows.back().t == doctest::Approx(60.0));
    const double change = rows.back().energy - rows.front().energy;
    const double sum = rows.back().drag + rows.back().updraft + rows.back().gust;
    MESSAGE("energy residual " << change - sum << " m, gust " << rows.back().gust << " m");
    CHECK(std::abs(change - sum) < 1e-4);
    CHECK(rows.back().drag < 0.0);
    // The gust term is not negligible in a 1 m/s field (a few m over 60 s).
    CHECK(std::abs(rows.back().gust) > 1e-2);
  }
}

TEST_CASE("same seed, 1, 2, 4 and 8 threads: identical trajectories of mixed gliders") {
#if defined(_OPENMP)
  const int saved = omp_get_max_threads();
  // Partial-information, full-information and random gliders in one field,
  // with the default planner, with its approximations (segment map, wind
  // grid, batched playouts) and with the proportional tree policies
  // (sequential, and FLT_MIN's with 8 playouts in flight, whose draws are
  // keyed by playout and tree level): each planner's tables and grids are its own,
  // the full-information predictor is shared. 4 and 8 threads oversubscribe
  // a 2-core machine, which only changes the interleaving.
  // The flight with the tree policy Tree for the MCTS gliders.
  const auto fly_with = [&]<class Tree, class Seg, class Play = Sequential>(int threads, int variant) {
    const bool fast = variant == 1;
    omp_set_num_threads(threads);
    FourierWind wind = make_wind(16, 21, 32.0);
    const Glider glider;
    using Gp = GaussianProcess<Tabulated<KolmogorovKernel>>;
    const Tabulated<KolmogorovKernel> table(KolmogorovKernel(wind.params()), 20.0, 40.0);
    GpParams gp_params;
    gp_params.memory_samples = 10;
    MctsParams mp;
    mp.playouts = 300;
    mp.wind_grid.spacing = fast ? 10.0 : 0.0;
    mp.batch = fast || variant == 3 ? 8 : 1;
    FullPredictor full(wind, full_information_params(planning_horizon(mp, glider.decision_interval())));
    using Partial = PlannerPilot<Mcts<Gp, Glider, Tree, Seg, Play>>;
    using Full = PlannerPilot<Mcts<FullPredictor, Glider, Tree, Seg, Play>, SharedPredictor>;
    Flight<FourierWind, Glider, Partial, RandomPilot<Glider>, Full> flight(wind, glider);
    flight.on_decision([&full](const FourierWind& f) { full.update(f); });
    for (std::uint64_t i = 0; i < 3; ++i) {
      const GliderState s = initial_state(glider, wind.box_length(), 4, i);
      flight.add(Partial(Gp(table, gp_params), glider, mp, 4, i), s);
      flight.add(RandomPilot<Glider>(glider, 4, 10 + i), s);
      flight.add(Full(full, glider, mp, 4, 20 + i), s);
    }
    flight.run(10.0);
    std::vector<FlightRow> all;
    for (std::size_t i = 0; i < flight.size(); ++i)
      for (const FlightRow& r : flight.track(i)) all.push_back(r);
    return all;
  };
  const auto fly = [&](int threads, int variant) {
    using Default = HeldWind<>;
    if (variant == 1)  // the approximations: the segment map and the wind grid
      return fly_with.template operator()<Uct, HeldWind<MappedFlow, GridLookup>, Batched>(threads,
                                                                                   variant);
    if (variant == 2) return fly_with.template operator()<Proportional, Default>(threads, variant);
    if (variant == 3)
      return fly_with.template operator()<ProportionalFltMin, Default, Batched>(threads, variant);
    return fly_with.template operator()<Uct, Default>(threads, variant);
  };
  std::vector<FlightRow> uct;
  for (const int variant : {0, 1, 2, 3}) {
    CAPTURE(variant);
    const auto one = fly(1, variant);
    if (variant == 0) uct = one;
    if (variant >= 2) {  // the tree policy is in use: other bank choices
      REQUIRE(one.size() == uct.size());
      bool differs = false;
      for (std::size_t k = 0; k < one.size(); ++k) differs = differs || one[k].bank != uct[k].bank;
      CHECK(differs);
    }
    for (const int threads : {2, 4, 8}) {
      CAPTURE(threads);
      const auto other = fly(threads, variant);
      REQUIRE(one.size() == other.size());
      bool same = true;
      for (std::size_t k = 0; k < one.size(); ++k)
        same = same && one[k].x == other[k].x && one[k].y == other[k].y &&
               one[k].z == other[k].z && one[k].bank == other[k].bank &&
               one[k].energy == other[k].energy && one[k].gust == other[k].gust;
      CHECK(same);
    }
  }
  omp_set_num_threads(saved);
#else
  MESSAGE("built without OpenMP: one thread only");
#endif
}

TEST_CASE("flight parameters and bad input are rejected with the parameter's name") {
  const Glider glider;
  UniformWind air;
  const auto name = [&](FlightParams p) {
    try {
      Flight<UniformWind, Glider, RandomPilot<Glider>> f(air, glider, p);
    } catch (const soaring::invalid_argument& e) {
      return std::string(e.parameter());
    }
    return std::string();
  };
  FlightParams p;
  p.sample_interval = 0.52;
  CHECK(name(p) == "FlightParams.sample_interval");
  p = {};
  p.field_step = 0.0;
  CHECK(name(p) == "FlightParams.field_step");
  p = {};
  p.record_interval = -1.0;
  CHECK(name(p) == "FlightParams.record_interval");
  p = {};
  p.gust = GustTerm::integrated;  // UniformWind has jets: allowed
  CHECK(name(p).empty());
  CHECK(name(FlightParams{}).empty());

  Flight<UniformWind, Glider, RandomPilot<Glider>> f(air, glider);
  GliderState bad{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, 0.05};  // not a whole bank step
  CHECK_THROWS_AS(f.add(RandomPilot(glider, 1, 0), bad), soaring::invalid_argument);
  bad.bank = 1.0;  // beyond 40 deg
  CHECK_THROWS_AS(f.add(RandomPilot(glider, 1, 0), bad), soaring::invalid_argument);
  f.add(RandomPilot(glider, 1, 0), GliderState{{}, {1.0, 0.0, 0.0}, 0.0});
  CHECK_THROWS_AS(f.run(0.123), soaring::invalid_argument);

  // A NaN wind reaching a glider stops the flight with a clear error; the
  // rows recorded before it are kept.
  UniformWind nan_air(Vec3{std::nan(""), 0.0, 0.0});
  Flight<UniformWind, Glider, RandomPilot<Glider>> g(nan_air, glider);
  g.add(RandomPilot(glider, 1, 0), GliderState{{}, {1.0, 0.0, 0.0}, 0.0});
  CHECK_THROWS_AS(g.run(1.0), soaring::invalid_argument);
  CHECK(g.track(0).size() == 1);
}

TEST_CASE("initial states follow the paper and reference presets") {
  const Glider glider;
  const double box = 50.0;
  for (std::uint64_t i = 0; i < 50; ++i) {
    const GliderState p = initial_state(glider, box, 3, i);
    CHECK(norm(p.velocity) == doctest::Approx(1.0).epsilon(1e-14));
    CHECK(p.velocity.z == 0.0);
    CHECK(p.bank == 0.0);
    CHECK(p.position.x >= 0.0);
    CHECK(p.position.x < box);
    CHECK(p.position.z < box);
    const GliderState r = initial_state(glider, box, 3, i, InitialCondition::reference);
    // Steady straight glide: airspeed 9.99 m/s, sink 0.6645 m/s (docs/model.md#check-values).
    CHECK(norm(r.velocity) == doctest::Approx(0.9989).epsilon(1e-4));
    CHECK(-r.velocity.z == doctest::Approx(0.06645).epsilon(1e-3));
    CHECK(std::abs(bank_level(r, glider.params())) <= 4);
    // The steady glide is an equilibrium: zero acceleration in still air.
    CHECK(norm(glider.acceleration(r.velocity, Vec3{}, 0.0)) < 1e-12);
  }
  CHECK(initial_state(glider, box, 3, 1).position != initial_state(glider, box, 3, 2).position);
}
