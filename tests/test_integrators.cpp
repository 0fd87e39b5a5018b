// The integrator policies (dynamics/integrators.hpp) and the small Dynamics
// concepts with their customisation points (dynamics/concepts.hpp): exact
// steps on a linear system, the order of convergence of each method, and a
// model that offers only the required expressions flying in a Flight and
// a planner.

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "soaring/dynamics/glider.hpp"
#include "soaring/dynamics/integrators.hpp"
#include "soaring/plan/mcts.hpp"
#include "soaring/predict/no_information.hpp"
#include "soaring/sim/flight.hpp"
#include "soaring/sim/pilots.hpp"
#include "soaring/wind/concepts.hpp"
#include "soaring/wind/thermal.hpp"

using namespace soaring;

namespace {

// du/dt = A u + b whatever the wind: with r' = u the state y = (r, u) obeys
// the linear system y' = M y + c, M = [[0, I], [0, A]], c = (0, b).
struct LinearModel {
  struct State {
    Vec3 position;
    Vec3 velocity;
  };
  struct Control {};
  std::array<Vec3, 3> a{Vec3{-0.3, 0.8, 0.1}, Vec3{-0.7, -0.2, 0.4}, Vec3{0.05, -0.5, -0.1}};
  Vec3 b{0.2, -0.1, -1.0};

  [[nodiscard]] Control control(const State&) const noexcept { return {}; }
  [[nodiscard]] Vec3 acceleration(const Vec3& u, const Vec3&, const Control&) const noexcept {
    return Vec3{dot(a[0], u), dot(a[1], u), dot(a[2], u)} + b;
  }
  [[nodiscard]] double drag_power(const Vec3&, const Vec3&, const Control&) const noexcept {
    return 0.0;
  }
  [[nodiscard]] double energy(const State& s, const Vec3& w) const noexcept {
    return point_mass_energy(s.position, s.velocity, w);
  }
  [[nodiscard]] double decision_interval() const noexcept { return 0.5; }
  [[nodiscard]] double dt() const noexcept { return 0.05; }
  [[nodiscard]] const Scales& scales() const noexcept { return scales_; }
  [[nodiscard]] Moves moves(const State&) const noexcept {
    Moves m;
    m.add(0);
    return m;
  }
  [[nodiscard]] Moves all_moves() const noexcept { return moves(State{}); }
  void apply(State&, int) const noexcept {}
  [[nodiscard]] int control_index(const State&) const noexcept { return 0; }
  [[nodiscard]] int control_count() const noexcept { return 1; }

  Scales scales_ = Scales::paper();
};
static_assert(Dynamics<LinearModel>, "LinearModel offers the required expressions only");

// (r, u) as one 6-vector and the linear map M of LinearModel.
using Y = std::array<double, 6>;
Y apply_m(const LinearModel& m, const Y& y) {
  const Vec3 u{y[3], y[4], y[5]};
  return {u.x, u.y, u.z, dot(m.a[0], u), dot(m.a[1], u), dot(m.a[2], u)};
}
Y axpy(const Y& x, double f, const Y& y) {
  Y out;
  for (std::size_t i = 0; i < 6; ++i) out[i] = x[i] + f * y[i];
  return out;
}

// The Taylor polynomial of the exact flow to degree `degree` in h: for a
// linear system y(h) = y0 + sum_k h^k / k! M^(k-1) f0, f0 = M y0 + c.
Y taylor(const LinearModel& m, const LinearModel::State& s, double h, int degree) {
  Y y{s.position.x, s.position.y, s.position.z, s.velocity.x, s.velocity.y, s.velocity.z};
  Y f = apply_m(m, y);
  f[3] += m.b.x;
  f[4] += m.b.y;
  f[5] += m.b.z;
  Y out = y;
  double coefficient = 1.0;
  for (int k = 1; k <= degree; ++k) {
    coefficient *= h / k;
    out = axpy(out, coefficient, f);
    f = apply_m(m, f);
  }
  return out;
}

template <class I>
double linear_step_error(int degree) {
  const LinearModel m;
  LinearModel::State s{{1.0, -2.0, 0.5}, {0.3, 0.9, -0.2}};
  const auto any_wind = [](const Vec3&, double) { return Vec3{0.3, -0.4, 0.2}; };
  double worst = 0.0;
  for (const double h : {0.5, 0.1, 0.013}) {
    const LinearModel::State e = integrate_step_with<I>(m, s, 0.0, h, any_wind);
    const Y t = taylor(m, s, h, degree);
    const Y got{e.position.x, e.position.y, e.position.z, e.velocity.x, e.velocity.y, e.velocity.z};
    for (std::size_t i = 0; i < 6; ++i) worst = std::max(worst, std::abs(got[i] - t[i]));
  }
  return worst;
}

// A smooth unsteady wind (non-dimensional), for the convergence orders.
Vec3 swirl(const Vec3& x, double t) {
  return {0.15 * std::sin(0.7 * x.y + 0.3 * t), 0.12 * std::cos(0.5 * x.x - 0.2 * t),
          0.2 * std::sin(0.6 * (x.x + x.y) + 0.4 * t)};
}

// The Glider at 30 deg bank in `swirl` over T = 4 t_c with n steps of I.
template <class I>
GliderState fly_glider(int n) {
  const Glider g;
  GliderState s{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, 3 * g.params().bank_step()};
  const double h = 4.0 / n;
  for (int i = 0; i < n; ++i) s = integrate_step_with<I>(g, s, i * h, h, swirl);
  return s;
}
double distance(const GliderState& a, const GliderState& b) {
  return norm(a.position - b.position) + norm(a.velocity - b.velocity);
}

// The observed order log2(e(h) / e(h/2)) of I at n and 2n steps, against
// RK4 with 64 n steps (its error is ~(1/64)^4 of RK4's at n: negligible
// beside the errors measured).
template <class I>
double observed_order(int n) {
  const GliderState exact = fly_glider<Rk4>(64 * n);
  const double e1 = distance(fly_glider<I>(n), exact);
  const double e2 = distance(fly_glider<I>(2 * n), exact);
  return std::log2(e1 / e2);
}

// A model with the required expressions only: the Glider's physics and
// bank control without the optional members (allowed, hold, validate,
// start, bank, lift_coefficient), so that the defaults are used.
struct BareGlider {
  using State = GliderState;
  using Control = Glider::Control;
  Glider g;
  [[nodiscard]] Control control(const State& s) const noexcept { return g.control(s); }
  [[nodiscard]] Vec3 acceleration(const Vec3& u, const Vec3& w, const Control& c) const noexcept {
    return g.acceleration(u, w, c);
  }
  [[nodiscard]] double drag_power(const Vec3& u, const Vec3& w, const Control& c) const noexcept {
    return g.drag_power(u, w, c);
  }
  [[nodiscard]] double energy(const State& s, const Vec3& w) const noexcept {
    return g.energy(s, w);
  }
  [[nodiscard]] double decision_interval() const noexcept { return g.decision_interval(); }
  [[nodiscard]] double dt() const noexcept { return g.dt(); }
  [[nodiscard]] const Scales& scales() const noexcept { return g.scales(); }
  [[nodiscard]] Moves moves(const State& s) const noexcept { return g.moves(s); }
  [[nodiscard]] Moves all_moves() const noexcept { return g.all_moves(); }
  void apply(State& s, int move) const { g.apply(s, move); }
  [[nodiscard]] int control_index(const State& s) const noexcept { return g.control_index(s); }
  [[nodiscard]] int control_count() const noexcept { return g.control_count(); }
};
static_assert(Dynamics<BareGlider>);

}  // namespace

TEST_CASE("integrators: one step on a linear system is the exact flow's Taylor polynomial") {
  // Euler, Heun and RK4 reproduce the exact flow of y' = M y + c to degree
  // 1, 2 and 4 in h exactly: for a linear system each stage is a polynomial
  // in h M, and the methods' coefficients are the Taylor ones up to their
  // order. So each agrees with its Taylor polynomial to rounding (1e-13 for
  // values of order 1 after up to four products), and differs from the
  // polynomial of one degree more by the next Taylor term (checked > 1e-6).
  CHECK(linear_step_error<Euler>(1) < 1e-13);
  CHECK(linear_step_error<Heun>(2) < 1e-13);
  CHECK(linear_step_error<Rk4>(4) < 1e-13);
  CHECK(linear_step_error<Euler>(2) > 1e-6);
  CHECK(linear_step_error<Heun>(3) > 1e-6);
  CHECK(linear_step_error<Rk4>(5) > 1e-6);
}

TEST_CASE("integrators: the order of convergence on a banked glider in an unsteady wind") {
  // 4 t_c at 30 deg bank in a smooth unsteady wind, with 40 and 80 steps
  // (h = 0.1 and 0.05 t_c, the flight's step): halving h divides the error
  // by 2^order. Measured orders: Euler 1.09, Heun 2.01, RK4 4.02; bounds
  // +-0.25 keep each method far from its neighbours' orders.
  const double euler = observed_order<Euler>(40);
  const double heun = observed_order<Heun>(40);
  const double rk4 = observed_order<Rk4>(40);
  MESSAGE("observed orders: Euler " << euler << ", Heun " << heun << ", RK4 " << rk4);
  CHECK(std::abs(euler - 1.0) < 0.25);
  CHECK(std::abs(heun - 2.0) < 0.25);
  CHECK(std::abs(rk4 - 4.0) < 0.25);
}

TEST_CASE("integrators: the energy components integrate with the same stages") {
  // With the energy sampler, the budget's updraft component is the
  // integral of w_z along the step. In a steady uniform wind w_z is
  // constant, so each method gives w_z h exactly; and with Dw/Dt = 0 the
  // gust term is 0.
  const Glider g;
  const GliderState s{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, 0.0};
  const auto sample = [](const Vec3&, const Vec3&, double) {
    return WindSample{Vec3{0.1, 0.0, 0.25}, Vec3{}};
  };
  const auto check = [&]<class I>() {
    EnergyBudget b;
    (void)integrate_step_with<I>(g, s, 0.0, 0.05, sample, b);
    CHECK(b.updraft == doctest::Approx(0.25 * 0.05).epsilon(1e-14));
    CHECK(b.gust == 0.0);
    CHECK(b.drag < 0.0);
  };
  check.template operator()<Euler>();
  check.template operator()<Heun>();
  check.template operator()<Rk4>();
}

TEST_CASE("WithIntegrator: the model's own integrator in Flight and Mcts") {
  using HeunGlider = WithIntegrator<Glider, Heun>;
  static_assert(std::same_as<integrator_t<Glider>, Rk4>);
  static_assert(std::same_as<integrator_t<HeunGlider>, Heun>);
  static_assert(Dynamics<HeunGlider>);
  // A Flight of the same start in a thermal with each: RK4's and Heun's
  // paths differ by Heun's global error, O(dt^2): measured 0.035 m over
  // 20 s at dt = 0.05 s (random bank moves); bounds 1e-4 m < difference
  // < 0.5 m. 0 would mean the Flight ignored the model's integrator; a
  // first-order method would be off by metres (Euler's sink is 18% high in
  // turns, ~0.1 m/s).
  const Glider plain;
  const HeunGlider heun(plain);
  Thermal f1, f2;
  Flight<Thermal, Glider, RandomPilot<Glider>> a(f1, plain);
  Flight<Thermal, HeunGlider, RandomPilot<HeunGlider>> b(f2, heun);
  const GliderState start{{0.0, -3.0, 5.0}, {1.0, 0.0, 0.0}, 0.0};
  a.add(RandomPilot<Glider>(plain, 3, 0), start);
  b.add(RandomPilot<HeunGlider>(heun, 3, 0), start);
  a.run(20.0);
  b.run(20.0);
  const double d = norm(a.state(0).position - b.state(0).position) * plain.scales().length();
  MESSAGE("RK4 against Heun after 20 s: " << d << " m");
  CHECK(d > 1e-4);
  CHECK(d < 0.5);
  // The planner integrates its segments with the model's integrator: the
  // same moves score differently, by Heun's error over the segments.
  MctsParams mp;
  mp.playouts = 10;
  mp.depth = 4;
  const NoInformation none;
  Mcts<NoInformation, Glider> ma(plain, mp, 1, 0);
  Mcts<NoInformation, HeunGlider> mb(heun, mp, 1, 0);
  const std::array<int, 4> moves{1, 1, 0, -1};
  const double ga = ma.evaluate(start, none, 0.0, moves);
  const double gb = mb.evaluate(start, none, 0.0, moves);
  CHECK(ga != gb);
  CHECK(std::abs(ga - gb) < 1e-2 * std::abs(ga));
}

TEST_CASE("Dynamics customisation points: a model without the optional members") {
  const BareGlider bare;
  const Glider glider;
  const GliderState s{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, 4 * glider.params().bank_step()};
  // The defaults against the Glider's own members.
  for (const int move : {-1, 0, 1, 2}) {
    CHECK(is_allowed(bare, s, move) == glider.allowed(s, move));
    CHECK(held_move(bare, s, move) == (glider.allowed(s, move) ? move : 0));
  }
  CHECK(record_bank(bare, s) == s.bank);  // the State's bank member
  CHECK(std::isnan(record_lift_coefficient(bare, s)));
  CHECK(record_lift_coefficient(glider, s) == 1.0);
  const GliderState st = start_state(bare, Vec3{1.0, 2.0, 3.0}, 0.5, InitialCondition::paper, 0.0);
  CHECK(st.position == Vec3{1.0, 2.0, 3.0});
  CHECK(st.velocity.x == doctest::Approx(std::cos(0.5)));
  CHECK(st.velocity.y == doctest::Approx(std::sin(0.5)));
  CHECK(st.velocity.z == 0.0);
  CHECK(st.bank == 0.0);
  GliderState nan_state = s;
  nan_state.velocity.y = std::nan("");
  CHECK_THROWS_AS(validate_state(bare, nan_state), soaring::invalid_argument);
  CHECK_NOTHROW(validate_state(bare, s));
  // It flies in a Flight with a random and a planning pilot, along the
  // Glider's path: the same moves and the same states.
  Thermal f1, f2;
  Flight<Thermal, BareGlider, RandomPilot<BareGlider>, MctsPilot<NoInformation, BareGlider>> fb(
      f1, bare);
  Flight<Thermal, Glider, RandomPilot<Glider>, MctsPilot<NoInformation, Glider>> fg(f2, glider);
  MctsParams mp;
  mp.playouts = 200;
  mp.depth = 6;
  const GliderState start{{0.0, -3.0, 5.0}, {1.0, 0.0, 0.0}, 0.0};
  fb.add(RandomPilot<BareGlider>(bare, 2, 0), start);
  fb.add(MctsPilot<NoInformation, BareGlider>(NoInformation{}, bare, mp, 2, 1), start);
  fg.add(RandomPilot<Glider>(glider, 2, 0), start);
  fg.add(MctsPilot<NoInformation, Glider>(NoInformation{}, glider, mp, 2, 1), start);
  fb.run(5.0);
  fg.run(5.0);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(fb.state(i).position == fg.state(i).position);
    CHECK(fb.state(i).bank == fg.state(i).bank);
    CHECK(std::isnan(fb.track(i).back().lift));
  }
}
