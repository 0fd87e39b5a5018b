// The Sailplane (dynamics/sailplane.hpp): its polar against the closed
// forms, the Glider as its special case, moves and validation, MCTS climbing
// in a thermal, the random pilot's walk over both controls, and the Dynamics
// concept with a state type of a test's own.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "soaring/dynamics/glider.hpp"
#include "soaring/dynamics/sailplane.hpp"
#include "soaring/plan/mcts.hpp"
#include "soaring/plan/random_planner.hpp"
#include "soaring/predict/known_wind.hpp"
#include "soaring/predict/no_information.hpp"
#include "soaring/sim/flight.hpp"
#include "soaring/sim/statistics.hpp"
#include "soaring/wind/thermal.hpp"
#include "support.hpp"

using namespace soaring;

namespace {

using test::deg;
using test::still_air;

struct Glide {
  double airspeed;  // non-dimensional, v_c
  double sink;      // v_c
};

// Flies at c_L and bank in still air from horizontal flight at the closed
// form's airspeed until the phugoid has died out, then measures the sink
// over 100 s and the airspeed at the end. The sailplane's phugoid is
// lightly damped: damping rate ~ g / (V E) with glide ratio E, ~1 / 100 s at
// 27 m/s and E = 40, so 4000 s leave e^-40 of the initial transient.
Glide steady(const Sailplane& d, double cl, double bank_deg = 0.0) {
  SailplaneState s;
  s.lift_coefficient = cl;
  s.bank = bank_deg * deg;
  s.velocity = {norm(d.steady_glide_velocity(cl, 0.0)), 0.0, 0.0};
  d.validate(s);
  const double dt = d.scales().time_to_nd(d.dt());
  for (int i = 0; i < 80000; ++i) s = d.step(s, 0.0, dt, still_air);
  const double z0 = s.position.z;
  const int steps = 2000;
  for (int i = 0; i < steps; ++i) s = d.step(s, 0.0, dt, still_air);
  return {norm(s.velocity), (z0 - s.position.z) / (steps * dt)};
}

std::string rejected(const SailplaneParams& p) {
  try {
    const Sailplane s(p);
  } catch (const soaring::invalid_argument& e) {
    CHECK(std::string(e.what()).find(e.parameter()) != std::string::npos);
    return e.parameter();
  }
  return "";
}

// Flies a fixed bank schedule (a pure bank move of either model): the
// target level round(4 sin(k / 5)), approached one step per decision.
template <Dynamics D>
class SchedulePilot {
 public:
  using dynamics_type = D;
  explicit SchedulePilot(const D& d) : step_(d.params().bank_step()) {}
  void observe(double, const Vec3&, const Vec3&) noexcept {}
  [[nodiscard]] int decide(const typename D::State& s, double, std::uint64_t k) const {
    const int target = static_cast<int>(std::lround(4.0 * std::sin(static_cast<double>(k) / 5.0)));
    const int level = static_cast<int>(std::lround(s.bank / step_));
    return std::clamp(target - level, -1, 1);
  }

 private:
  double step_;
};

// A Dynamics model with a state of its own: the Glider's equations, and a
// state that also counts the moves applied to it.
struct CountingState {
  Vec3 position;
  Vec3 velocity;
  double bank = 0.0;
  int moves = 0;
};

class CountingGlider {
 public:
  using State = CountingState;
  using Control = Glider::Control;

  [[nodiscard]] static GliderState plain(const CountingState& s) noexcept {
    return {s.position, s.velocity, s.bank};
  }
  [[nodiscard]] Control control(const State& s) const noexcept { return g_.control(plain(s)); }
  [[nodiscard]] Vec3 acceleration(const Vec3& u, const Vec3& w, const Control& c) const noexcept {
    return g_.acceleration(u, w, c);
  }
  [[nodiscard]] double drag_power(const Vec3& u, const Vec3& w, const Control& c) const noexcept {
    return g_.drag_power(u, w, c);
  }
  [[nodiscard]] double energy(const State& s, const Vec3& w) const noexcept {
    return point_mass_energy(s.position, s.velocity, w);
  }
  [[nodiscard]] Moves moves(const State& s) const noexcept { return g_.moves(plain(s)); }
  [[nodiscard]] Moves all_moves() const noexcept { return g_.all_moves(); }
  [[nodiscard]] int hold(const State& s, int m) const noexcept { return g_.hold(plain(s), m); }
  [[nodiscard]] bool allowed(const State& s, int m) const noexcept {
    return g_.allowed(plain(s), m);
  }
  void apply(State& s, int m) const {
    GliderState p = plain(s);
    g_.apply(p, m);
    s.bank = p.bank;
    ++s.moves;
  }
  void validate(const State& s) const {
    g_.validate(plain(s));
    detail::require(s.moves >= 0, "CountingState.moves", s.moves, ">= 0");
  }
  [[nodiscard]] State start(const Vec3& x, double heading, InitialCondition kind,
                            double r01) const {
    const GliderState p = g_.start(x, heading, kind, r01);
    return {p.position, p.velocity, p.bank, 0};
  }
  [[nodiscard]] int control_index(const State& s) const noexcept {
    return g_.control_index(plain(s));
  }
  [[nodiscard]] int control_count() const noexcept { return g_.control_count(); }
  [[nodiscard]] double bank(const State& s) const noexcept { return s.bank; }
  [[nodiscard]] double lift_coefficient(const State&) const noexcept { return 1.0; }
  [[nodiscard]] double decision_interval() const noexcept { return g_.decision_interval(); }
  [[nodiscard]] double dt() const noexcept { return g_.dt(); }
  [[nodiscard]] const Scales& scales() const noexcept { return g_.scales(); }

 private:
  Glider g_;
};
static_assert(Dynamics<CountingGlider>);
static_assert(!std::same_as<CountingGlider::State, GliderState>);

}  // namespace

TEST_CASE("sailplane defaults: best glide 40 near 27 m/s, minimum sink 0.60 m/s near 21 m/s") {
  // The closed forms of the parabolic polar with the defaults (docs/dynamics.md):
  // c_L* = sqrt(c_D0 / k), E = 1 / (2 sqrt(c_D0 k)) = 40 by construction;
  // kappa = 1.225 * 100 / (2 * 35 * 10) = 0.175.
  const Sailplane d;
  const SailplaneParams& p = d.params();
  CHECK(d.wing_loading_factor() == doctest::Approx(0.175).epsilon(1e-12));
  const double best = std::sqrt(p.zero_lift_drag / p.induced_drag_factor);
  CHECK(best / d.drag_coefficient(best) == doctest::Approx(40.0).epsilon(1e-12));
  const double v_best = 10.0 * norm(d.steady_glide_velocity(best, 0.0));
  const double ms = std::sqrt(3.0) * best;
  const Vec3 u_ms = d.steady_glide_velocity(ms, 0.0);
  MESSAGE("best L/D at c_L " << best << ", " << v_best << " m/s; minimum sink "
                             << -10.0 * u_ms.z << " m/s at c_L " << ms << ", "
                             << 10.0 * norm(u_ms) << " m/s");
  // The published figures are approximate (best glide ~100 km/h, minimum
  // sink ~0.6 m/s near 75 km/h): check the ranges the defaults were chosen for.
  CHECK(v_best > 26.5);
  CHECK(v_best < 28.5);
  CHECK(-10.0 * u_ms.z > 0.58);
  CHECK(-10.0 * u_ms.z < 0.62);
  CHECK(10.0 * norm(u_ms) > 20.0);
  CHECK(10.0 * norm(u_ms) < 22.0);
  // Lift levels 0.3, 0.4, ..., 1.4; the start level is the one nearest c_L* = 0.758.
  CHECK(p.lift_levels() == 12);
  CHECK(d.control_count() == 9 * 12);
  CHECK(d.start_lift_coefficient() == doctest::Approx(0.8).epsilon(1e-12));
  const SailplaneState s = d.start({1.0, 2.0, 3.0}, 0.5, InitialCondition::paper, 0.3);
  CHECK(s.bank == 0.0);
  CHECK(s.velocity.z == 0.0);
  CHECK(norm(s.velocity) == doctest::Approx(norm(d.steady_glide_velocity(0.8, 0.0))));
  CHECK(std::atan2(s.velocity.y, s.velocity.x) == doctest::Approx(0.5));
  CHECK_NOTHROW(d.validate(s));
  // reference: the steady glide, the bank level drawn uniformly (r01 = 0.99: the top level).
  const SailplaneState r = d.start({}, 0.0, InitialCondition::reference, 0.99);
  CHECK(r.bank == doctest::Approx(40.0 * deg));
  CHECK(r.velocity.z < 0.0);
  CHECK_NOTHROW(d.validate(r));
}

TEST_CASE("sailplane steady straight glide equals the polar's closed forms at best L/D and minimum sink") {
  // A sailplane whose two lift levels are exactly c_L* = sqrt(c_D0 / k) and
  // sqrt(3) c_L* (best L/D and minimum sink). Closed forms: tan(gamma) =
  // c_D / c_L, V = sqrt(cos(gamma) / (kappa c_L)), sink = V sin(gamma). The
  // steady glide is a fixed point of the equations and of RK4, so what the
  // integration leaves is the transient (e^-40, see steady()) and rounding
  // over 82000 steps (relative ~1e-12): tolerance 1e-9 relative.
  SailplaneParams p;
  const double best = std::sqrt(p.zero_lift_drag / p.induced_drag_factor);
  p.lift_coefficient_min = best;
  p.lift_coefficient_step = (std::sqrt(3.0) - 1.0) * best;
  p.lift_coefficient_max = std::sqrt(3.0) * best;
  const Sailplane d(p);
  REQUIRE(p.lift_levels() == 2);
  const double kappa = d.wing_loading_factor();
  for (const double cl : {best, std::sqrt(3.0) * best}) {
    const double cd = d.drag_coefficient(cl);
    const double gamma = std::atan(cd / cl);
    const double v = std::sqrt(std::cos(gamma) / (kappa * cl));
    const Glide g = steady(d, p.lift_coefficient_of(cl == best ? 0 : 1));
    MESSAGE("c_L " << cl << ": airspeed " << 10.0 * g.airspeed << " m/s (closed form "
                   << 10.0 * v << "), sink " << 10.0 * g.sink << " m/s (closed form "
                   << 10.0 * v * std::sin(gamma) << ")");
    CHECK(g.airspeed == doctest::Approx(v).epsilon(1e-9));
    CHECK(g.sink == doctest::Approx(v * std::sin(gamma)).epsilon(1e-9));
  }
  // Minimum sink is a minimum, best L/D the best glide ratio: 5% either
  // side of each is worse (by ~0.1-0.4%, far above the 1e-9 above).
  const SailplaneParams dp;
  const Sailplane wide([&] {
    SailplaneParams q = dp;
    q.lift_coefficient_min = 0.05 * best;
    q.lift_coefficient_step = 0.05 * best;
    q.lift_coefficient_max = 2.0 * best;
    return q;
  }());
  const auto at = [&](double factor) {
    return steady(wide, wide.params().lift_coefficient_of(
                            static_cast<int>(std::lround(factor / 0.05)) - 1));
  };
  const double s_ms = at(1.75).sink, s_lo = at(1.65).sink, s_hi = at(1.85).sink;
  CHECK(s_ms < s_lo);
  CHECK(s_ms < s_hi);
  const auto ratio = [](const Glide& g) { return std::sqrt(g.airspeed * g.airspeed - g.sink * g.sink) / g.sink; };
  CHECK(ratio(at(1.0)) > ratio(at(0.95)));
  CHECK(ratio(at(1.0)) > ratio(at(1.05)));
}

TEST_CASE("sailplane with k = 0, c_L = 1, c_D0 = 1/15 and kappa = 1 flies the Glider's trajectory") {
  // kappa = rho v_c^2 / (2 (m/S) g) = 1 at m/S = 1.225 * 100 / 20 = 6.125 kg/m^2.
  // Both models evaluate the same operations in the same order, so the
  // trajectories agree to rounding (kappa is 1 to an ulp): 1e-12 over 60 s
  // with the bank changing, in the thermal's non-uniform updraft.
  SailplaneParams p;
  p.induced_drag_factor = 0.0;
  p.zero_lift_drag = 1.0 / 15.0;
  p.lift_coefficient_min = p.lift_coefficient_max = 1.0;
  p.wing_loading = p.air_density * p.scales.velocity * p.scales.velocity /
                   (2.0 * p.scales.gravity());
  const Sailplane sail(p);
  const Glider glider;
  REQUIRE(std::abs(sail.wing_loading_factor() - 1.0) < 1e-15);
  Thermal f1(ThermalParams{}), f2(ThermalParams{});
  Flight<Thermal, Glider, SchedulePilot<Glider>> a(f1, glider);
  Flight<Thermal, Sailplane, SchedulePilot<Sailplane>> b(f2, sail);
  const std::vector<Vec3> starts = {{0.0, -3.0, 10.0}, {2.0, 1.0, 5.0}};
  for (const Vec3& x : starts) {
    a.add(SchedulePilot<Glider>(glider), GliderState{x, {1.0, 0.0, 0.0}, 0.0});
    b.add(SchedulePilot<Sailplane>(sail), SailplaneState{x, {1.0, 0.0, 0.0}, 0.0, 1.0});
  }
  a.run(60.0);
  b.run(60.0);
  int bank_changes = 0;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const auto ta = a.track(i), tb = b.track(i);
    REQUIRE(ta.size() == tb.size());
    for (std::size_t r = 0; r < ta.size(); ++r) {
      CHECK(std::abs(ta[r].x - tb[r].x) < 1e-11);  // m: 1e-12 l_c
      CHECK(std::abs(ta[r].y - tb[r].y) < 1e-11);
      CHECK(std::abs(ta[r].z - tb[r].z) < 1e-11);
      CHECK(ta[r].bank == tb[r].bank);
      CHECK(std::abs(ta[r].drag - tb[r].drag) < 1e-11);
      if (r > 0 && ta[r].bank != ta[r - 1].bank) ++bank_changes;
    }
    CHECK(norm(a.state(i).position - b.state(i).position) < 1e-12);
    CHECK(norm(a.state(i).velocity - b.state(i).velocity) < 1e-12);
    CHECK(std::abs(a.budget(i).updraft - b.budget(i).updraft) < 1e-12);
    CHECK(a.budget(i).updraft > 0.0);  // it met the thermal
  }
  CHECK(bank_changes > 20);
}

TEST_CASE("sailplane moves: codes b + 3 l in ascending order, limits held per axis") {
  const Sailplane d;
  const SailplaneParams& p = d.params();
  SailplaneState s;
  s.lift_coefficient = 0.8;
  // Inside both ranges: all nine, ascending.
  Moves m = d.moves(s);
  REQUIRE(m.count == 9);
  for (int i = 0; i < 9; ++i) CHECK(m.move[static_cast<std::size_t>(i)] == i - 4);
  // Decoding.
  for (int b = -1; b <= 1; ++b)
    for (int l = -1; l <= 1; ++l) {
      CHECK(Sailplane::bank_move(Sailplane::move_code(b, l)) == b);
      CHECK(Sailplane::lift_move(Sailplane::move_code(b, l)) == l);
    }
  // At the top bank and the lowest c_L: only b <= 0 and l >= 0.
  s.bank = p.bank_limit();
  s.lift_coefficient = p.lift_coefficient_min;
  m = d.moves(s);
  CHECK(m.count == 4);
  CHECK(m.move[0] == Sailplane::move_code(-1, 0));
  CHECK(m.move[1] == 0);
  CHECK(m.move[2] == Sailplane::move_code(-1, 1));
  CHECK(m.move[3] == Sailplane::move_code(0, 1));
  CHECK(d.hold(s, Sailplane::move_code(1, 1)) == Sailplane::move_code(0, 1));
  CHECK(d.hold(s, Sailplane::move_code(-1, -1)) == Sailplane::move_code(-1, 0));
  CHECK(d.hold(s, Sailplane::move_code(1, -1)) == 0);
  CHECK_FALSE(d.allowed(s, Sailplane::move_code(1, 0)));
  CHECK_THROWS_AS(d.apply(s, Sailplane::move_code(0, -1)), soaring::invalid_argument);
  d.apply(s, Sailplane::move_code(-1, 1));
  CHECK(s.bank == doctest::Approx(30.0 * deg));
  CHECK(s.lift_coefficient == doctest::Approx(0.4));
  CHECK(d.control_index(s) == (3 + 4) + 9 * 1);
  // The Glider's codes are the bank-only moves.
  for (int b = -1; b <= 1; ++b) CHECK(Sailplane::lift_move(b) == 0);
  CHECK(d.all_moves().count == 9);
  CHECK_FALSE(d.allowed(s, 5));
  CHECK(d.hold(s, -7) == 0);
}

TEST_CASE("bad sailplane parameters and states are rejected naming the parameter") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SailplaneParams p;
  CHECK(rejected(p).empty());
  p.zero_lift_drag = 0.0;
  CHECK(rejected(p) == "SailplaneParams.zero_lift_drag");
  p.zero_lift_drag = -0.01;
  CHECK(rejected(p) == "SailplaneParams.zero_lift_drag");
  p = {};
  p.induced_drag_factor = -1e-3;
  CHECK(rejected(p) == "SailplaneParams.induced_drag_factor");
  p.induced_drag_factor = nan;
  CHECK(rejected(p) == "SailplaneParams.induced_drag_factor");
  p = {};
  p.induced_drag_factor = 0.0;  // allowed: a polar without induced drag
  CHECK(rejected(p).empty());
  p = {};
  p.wing_loading = 0.0;
  CHECK(rejected(p) == "SailplaneParams.wing_loading");
  p = {};
  p.air_density = -1.0;
  CHECK(rejected(p) == "SailplaneParams.air_density");
  p = {};
  p.lift_coefficient_min = 0.0;
  CHECK(rejected(p) == "SailplaneParams.lift_coefficient_min");
  p = {};
  p.lift_coefficient_max = 0.2;  // below the minimum: an empty range
  CHECK(rejected(p) == "SailplaneParams.lift_coefficient_max");
  p = {};
  p.lift_coefficient_max = 1.45;  // not a whole number of 0.1 steps
  CHECK(rejected(p) == "SailplaneParams.lift_coefficient_max");
  p = {};
  p.lift_coefficient_step = 0.0;
  CHECK(rejected(p) == "SailplaneParams.lift_coefficient_step");
  p = {};
  p.bank_limit_deg = 45.0;
  CHECK(rejected(p) == "SailplaneParams.bank_limit_deg");
  p = {};
  p.decision_interval = 0.12;
  CHECK(rejected(p) == "SailplaneParams.decision_interval");

  const Sailplane d;
  const auto state_error = [&](const SailplaneState& s) -> std::string {
    try {
      d.validate(s);
    } catch (const soaring::invalid_argument& e) {
      return e.parameter();
    }
    return "";
  };
  SailplaneState s;
  CHECK(state_error(s).empty());
  s.lift_coefficient = 1.5;  // above c_L_max
  CHECK(state_error(s) == "SailplaneState.lift_coefficient");
  s.lift_coefficient = 0.2;  // below c_L_min
  CHECK(state_error(s) == "SailplaneState.lift_coefficient");
  s.lift_coefficient = 0.85;  // between levels
  CHECK(state_error(s) == "SailplaneState.lift_coefficient");
  s.lift_coefficient = nan;
  CHECK(state_error(s) == "SailplaneState.lift_coefficient");
  s.lift_coefficient = 0.8;
  s.bank = 50.0 * deg;
  CHECK(state_error(s) == "SailplaneState.bank");
  s.bank = 15.0 * deg;
  CHECK(state_error(s) == "SailplaneState.bank");
  // Flight and Mcts validate the states they are given.
  s.bank = 0.0;
  s.lift_coefficient = 2.0;
  Thermal field;
  Flight<Thermal, Sailplane, RandomPilot<Sailplane>> flight(field, d);
  CHECK_THROWS_AS(flight.add(RandomPilot<Sailplane>(d, 1, 0), s), soaring::invalid_argument);
  Mcts<NoInformation, Sailplane> mcts(d, MctsParams{}, 1, 0);
  CHECK_THROWS_AS((void)mcts.decide(s, NoInformation{}, 0.0, 0), soaring::invalid_argument);
}

TEST_CASE("an MCTS sailplane knowing the field circles in a thermal and climbs") {
  // A wide, strong thermal suited to a sailplane: W = 4 m/s, R = 150 m. At
  // 40 deg and c_L 1.4 it circles at 23 m/s on a 63 m radius, where the
  // updraft is 3.35 m/s against 0.90 m/s of sink: a climb of ~2.4 m/s once
  // centred (measured 2.2 m/s over 100-200 s; bound 1 m/s). Started 200 m
  // from the axis heading past it, the planner must turn in, slow down
  // (raise c_L above the start level) and circle.
  ThermalParams tp;
  tp.strength = 4.0;
  tp.radius = 150.0;
  const Thermal thermal(tp);
  const KnownWind<Thermal> known(thermal);
  Thermal field = thermal;
  const Sailplane d;
  MctsParams mp;
  mp.playouts = 1000;
  using Pilot = SharedMctsPilot<KnownWind<Thermal>, Sailplane>;
  Flight<Thermal, Sailplane, Pilot> flight(field, d);
  flight.add(Pilot(known, d, mp, 5, 0), d.start({0.0, -20.0, 50.0}, 0.0, InitialCondition::paper, 0.0));
  flight.run(200.0);
  const auto rows = flight.track(0);
  std::vector<double> t, z;
  std::vector<double> lift;
  for (const FlightRow& r : rows) {
    t.push_back(r.t);
    z.push_back(r.z);
    if (r.t >= 100.0) lift.push_back(r.lift);
  }
  const double climb = climb_rate(t, z, 100.0, 200.0);
  const SailplaneState& s = flight.state(0);
  double mean_cl = 0.0;
  for (double c : lift) mean_cl += c / static_cast<double>(lift.size());
  MESSAGE("sailplane in a 4 m/s thermal: climb " << climb << " m/s over 100-200 s, mean c_L "
                                                 << mean_cl << ", final distance to the axis "
                                                 << 10.0 * std::hypot(s.position.x, s.position.y)
                                                 << " m");
  CHECK(climb > 1.0);
  CHECK(std::hypot(s.position.x, s.position.y) < 15.0);  // within 150 m: circling, not passing
  CHECK(mean_cl > d.start_lift_coefficient());           // it slowed down to circle
}

TEST_CASE("the random sailplane pilot's walk is uniform over bank levels and over c_L levels") {
  // 20000 random sailplanes, each observed at decision 400 after starting at
  // bank 0, c_L 0.8. Each axis is a lazy random walk (1/3 each way, a move
  // out of range held); its slowest mode on 12 levels decays by
  // 1 - (2/3)(1 - cos(pi / 12)) ~ 0.977 per decision, so after 400 the
  // start is forgotten to ~1e-4. The 20000 samples are independent: a
  // chi-square test per axis against the uniform distribution, bound its
  // 99.99% quantile (8 dof: 31.8; 11 dof: 35.7). Held moves per axis only
  // (Sailplane::hold), so the uniformity holds on both axes.
  const Sailplane d;
  const SailplaneParams& p = d.params();
  const int n = 20000, decisions = 400;
  std::vector<double> bank(static_cast<std::size_t>(p.bank_levels()), 0.0);
  std::vector<double> lift(static_cast<std::size_t>(p.lift_levels()), 0.0);
  int refused = 0;
  for (int g = 0; g < n; ++g) {
    RandomPilot<Sailplane> pilot(d, 21, static_cast<std::uint64_t>(g));
    SailplaneState s;
    s.lift_coefficient = 0.8;
    for (int k = 0; k < decisions; ++k) {
      const int move = pilot.decide(s, 0.0, static_cast<std::uint64_t>(k));
      if (!d.allowed(s, move)) {
        ++refused;
        continue;
      }
      d.apply(s, move);
    }
    bank[static_cast<std::size_t>(bank_level(s.bank, p.bank_step()) + p.max_bank_level())] += 1;
    lift[static_cast<std::size_t>(d.lift_level(s))] += 1;
  }
  const auto chi2 = [n](const std::vector<double>& c) {
    const double e = static_cast<double>(n) / static_cast<double>(c.size());
    double x = 0.0;
    for (double o : c) x += (o - e) * (o - e) / e;
    return x;
  };
  CHECK(refused == 0);
  MESSAGE("chi-square: bank " << chi2(bank) << " (8 dof), c_L " << chi2(lift) << " (11 dof)");
  CHECK(chi2(bank) < 31.8);
  CHECK(chi2(lift) < 35.7);
  // Allowed-moves-only would under-weight the end levels by a third: the
  // test's resolution (SD of a level's count ~ sqrt(1667) = 41) sees it.
  CHECK(lift.front() > 0.9 * n / 12.0);
  CHECK(lift.back() > 0.9 * n / 12.0);
}

TEST_CASE("a dynamics model with a state type of its own plugs into Flight and Mcts") {
  // CountingGlider: the Glider's equations on CountingState, which also
  // counts the moves applied to it. A flight of 5 s (ten decisions at 0.5 s)
  // must apply ten moves to each glider and fly exactly the Glider's path.
  const CountingGlider d;
  const Glider glider;
  Thermal f1, f2;
  Flight<Thermal, CountingGlider, RandomPilot<CountingGlider>,
         SharedMctsPilot<NoInformation, CountingGlider>>
      flight(f1, d);
  Flight<Thermal, Glider, RandomPilot<Glider>> plain(f2, glider);
  const NoInformation none;
  MctsParams mp;
  mp.playouts = 300;
  mp.depth = 6;
  const CountingState start = initial_state(d, 50.0, 4, 0);
  flight.add(RandomPilot<CountingGlider>(d, 4, 0), start);
  flight.add(SharedMctsPilot<NoInformation, CountingGlider>(none, d, mp, 4, 1), start);
  plain.add(RandomPilot<Glider>(glider, 4, 0), CountingGlider::plain(start));
  flight.run(5.0);
  plain.run(5.0);
  CHECK(flight.state(0).moves == 10);
  CHECK(flight.state(1).moves == 10);
  CHECK(flight.state(0).position == plain.state(0).position);
  CHECK(flight.state(0).bank == plain.state(0).bank);
  // In still air the planner keeps the wings level.
  CHECK(flight.state(1).bank == 0.0);

  // A decision from a banked state: rolling out is best in still air.
  Mcts<NoInformation, CountingGlider> mcts(d, mp, 2, 0);
  CountingState s{{0.0, 0.0, 10.0}, {1.0, 0.0, 0.0}, 20.0 * deg, 0};
  const Decision dec = mcts.decide(s, none, 0.0, 0);
  CHECK(dec.children == 3);
  CHECK(dec.move == -1);
  CHECK(dec.visits[0] + dec.visits[1] + dec.visits[2] == mp.playouts);
  // The tree's states are CountingStates: each node's count is its depth.
  for (const auto& node : mcts.nodes())
    if (node.visits > 0) CHECK(node.state.moves == node.depth);
}
