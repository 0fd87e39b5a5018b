// Glider dynamics and energy accounting (docs/dynamics.md).

#include <doctest/doctest.h>

#include <soaring/dynamics/glider.hpp>
#include <soaring/presets/gliders.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "support.hpp"

using namespace soaring;

namespace {

using test::deg;
using test::still_air;

struct SteadyFlight {
  double sink_mps;    // mean sink rate [m/s]
  double radius_m;    // turn radius [m] (infinite when straight)
  double circle_s;    // time for a full circle [s]
  double airspeed_mps;
};

// Flies at a fixed bank in still air until the phugoid has died out (its
// damping time is ~15 s; 300 s leaves e^-20 of the initial transient), then
// measures over the next 100 s.
SteadyFlight steady(double bank_deg, bool euler = false, double dt = 0.05) {
  const Glider glider;
  GliderState s;
  s.velocity = {1.0, 0.0, 0.0};
  glider.set_bank(s, bank_deg * deg);
  const auto advance = [&](double duration) {
    const auto steps = std::lround(duration / dt);
    for (long i = 0; i < steps; ++i)
      s = euler ? integrate_step_with<Euler>(glider, s, 0.0, dt, still_air)
                : glider.step(s, 0.0, dt, still_air);
  };
  advance(300.0);
  const GliderState a = s;
  double heading = 0.0, prev = std::atan2(s.velocity.y, s.velocity.x);
  const auto steps = std::lround(100.0 / dt);
  for (long i = 0; i < steps; ++i) {
    s = euler ? integrate_step_with<Euler>(glider, s, 0.0, dt, still_air)
                : glider.step(s, 0.0, dt, still_air);
    const double h = std::atan2(s.velocity.y, s.velocity.x);
    double d = h - prev;
    if (d > std::numbers::pi) d -= 2.0 * std::numbers::pi;
    if (d < -std::numbers::pi) d += 2.0 * std::numbers::pi;
    heading += d;
    prev = h;
  }
  const double sink = (a.position.z - s.position.z) / 100.0 * 10.0;  // l_c / t_c = 10 m/s
  const double omega = heading / 100.0;                                // rad per t_c
  const double vh = std::hypot(s.velocity.x, s.velocity.y);
  return {sink, omega != 0.0 ? 10.0 * vh / std::abs(omega) : INFINITY,
          omega != 0.0 ? 2.0 * std::numbers::pi / std::abs(omega) : INFINITY,
          10.0 * norm(s.velocity)};
}

// A smooth unsteady wind: three travelling waves with vector amplitudes, and
// its exact derivative along a path, Dw/Dt = dw/dt + (u . grad) w.
struct WaveWind {
  struct Wave {
    Vec3 k, a;
    double omega, phase;
  };
  std::array<Wave, 3> waves{{{{0.5, 0.2, 0.1}, {0.05, -0.1, 0.15}, 0.3, 0.4},
                             {{-0.2, 0.4, -0.3}, {0.1, 0.08, -0.12}, 0.2, 1.1},
                             {{0.1, -0.3, 0.6}, {-0.07, 0.05, 0.2}, 0.5, 2.0}}};
  [[nodiscard]] Vec3 operator()(const Vec3& x, double t) const {
    Vec3 w;
    for (const Wave& q : waves) w += q.a * std::sin(dot(q.k, x) - q.omega * t + q.phase);
    return w;
  }
  [[nodiscard]] WindSample sample(const Vec3& x, const Vec3& u, double t) const {
    WindSample s;
    for (const Wave& q : waves) {
      const double arg = dot(q.k, x) - q.omega * t + q.phase;
      s.wind += q.a * std::sin(arg);
      s.along += q.a * (std::cos(arg) * (dot(q.k, u) - q.omega));
    }
    return s;
  }
};

}  // namespace

TEST_CASE("steady straight glide: 9.99 m/s airspeed, 0.6645 m/s sink") {
  const SteadyFlight f = steady(0.0);
  // Exact values: V = (c_L^2 + c_D^2)^(-1/4) = 0.99889 v_c, sink = V sin(atan(1/15)).
  const double v = std::pow(1.0 + 1.0 / 225.0, -0.25);
  CHECK(f.airspeed_mps == doctest::Approx(10.0 * v).epsilon(1e-6));
  CHECK(f.sink_mps == doctest::Approx(10.0 * v * std::sin(std::atan(1.0 / 15.0))).epsilon(1e-6));
  CHECK(std::abs(f.sink_mps - 0.6645) < 1e-4);
  CHECK(std::isinf(f.radius_m));
}

TEST_CASE("steady turns: sink, radius and circle time of the check values") {
  struct Row {
    double bank, sink, radius, circle;
  };
  // The check values (docs/model.md#check-values) are rounded: sink to 1e-3 m/s, radius to 1 m, circle time to 1 s
  // (0.5 s for 8.5 s). Tolerances: sink 1e-3 m/s, radius 0.6 m, time 0.6 s.
  for (const Row r : {Row{10, 0.680, 57, 36}, Row{20, 0.729, 29, 18}, Row{30, 0.824, 20, 12},
                      Row{40, 0.989, 15, 8.5}}) {
    const SteadyFlight f = steady(r.bank);
    MESSAGE("bank " << r.bank << " deg: sink " << f.sink_mps << " m/s, radius " << f.radius_m
                    << " m, circle " << f.circle_s << " s");
    CHECK(std::abs(f.sink_mps - r.sink) <= 1e-3);
    CHECK(std::abs(f.radius_m - r.radius) <= 0.6);
    CHECK(std::abs(f.circle_s - r.circle) <= 0.6);
  }
  // Positive bank turns left (counter-clockwise seen from above).
  const Glider g;
  GliderState s;
  s.velocity = {1.0, 0.0, 0.0};
  g.set_bank(s, 30.0 * deg);
  for (int i = 0; i < 20; ++i) s = g.step(s, 0.0, 0.05, still_air);
  CHECK(s.velocity.y > 0.0);
}

TEST_CASE("explicit Euler is biased in turns; RK4 is not") {
  const double rk4 = steady(40.0).sink_mps;
  const double euler = steady(40.0, true).sink_mps;
  const double bias = std::abs(euler - rk4) / rk4;
  MESSAGE("sink at 40 deg bank, dt = 0.05 s: RK4 " << rk4 << " m/s, Euler " << euler
                                                   << " m/s (" << 100.0 * bias << "% off)");
  CHECK(bias > 0.05);                                         // Euler: several percent off
  CHECK(std::abs(steady(40.0, false, 0.1).sink_mps - rk4) < 1e-4);  // RK4 already converged
}

TEST_CASE("RK4 converges at fourth order in an unsteady wind") {
  const Glider g;
  const WaveWind wind;
  const auto fly = [&](double dt) {
    GliderState s;
    s.velocity = {0.8, 0.5, 0.0};
    g.set_bank(s, 20.0 * deg);
    double t = 0.0;
    const auto steps = std::lround(10.0 / dt);
    for (long i = 0; i < steps; ++i, t += dt) s = g.step(s, t, dt, wind);
    return s;
  };
  const GliderState ref = fly(0.05 / 32.0);
  std::vector<double> err;
  for (double dt : {0.2, 0.1, 0.05}) {
    const GliderState s = fly(dt);
    err.push_back(norm(s.position - ref.position) + norm(s.velocity - ref.velocity));
  }
  // Halving dt divides a fourth-order error by 16; allow 12..20 for the
  // higher-order terms at the largest step.
  for (std::size_t i = 0; i + 1 < err.size(); ++i) {
    CAPTURE(err[i]);
    CAPTURE(err[i + 1]);
    CHECK(err[i] / err[i + 1] > 12.0);
    CHECK(err[i] / err[i + 1] < 20.0);
  }
}

TEST_CASE("energy identity: drag + updraft + gust = change of eps") {
  // 60 s in an unsteady wind of ~2 m/s with a bank that changes every 0.5 s:
  // the three components integrated by the same RK4 stages must add up to the
  // change of eps = V^2/2 + z to the integrator's accuracy (fourth order in
  // dt); measured residual 3.2e-7 over eps changes of ~5, inside the bound of 1e-6.
  const Glider g;
  const WaveWind wind;
  const CounterRng rng(3, RngDomain::policy);
  GliderState s;
  s.position = {1.0, 2.0, 0.0};
  s.velocity = {0.0, 1.0, 0.0};
  EnergyBudget budget;
  double t = 0.0;
  const double eps0 = Glider::energy(s, wind(s.position, t));
  int level = 0;
  const auto sampler = [&](const Vec3& x, const Vec3& u, double tt) {
    return wind.sample(x, u, tt);
  };
  for (int d = 0; d < 120; ++d) {
    level = std::clamp(level + static_cast<int>(3.0 * rng.uniform(d)) - 1, -4, 4);
    g.set_bank(s, level * 10.0 * deg);
    for (int i = 0; i < 10; ++i, t += 0.05) s = g.step(s, t, 0.05, sampler, budget);
  }
  const double eps1 = Glider::energy(s, wind(s.position, t));
  MESSAGE("drag " << budget.drag << ", updraft " << budget.updraft << ", gust " << budget.gust
                  << "; residual " << budget.total() - (eps1 - eps0));
  CHECK(std::abs(budget.total() - (eps1 - eps0)) < 1e-6);
  CHECK(budget.drag < 0.0);
  CHECK(std::abs(budget.gust) > 1e-3);  // the test exercises all three terms
  CHECK(std::abs(budget.updraft) > 1e-3);
}

TEST_CASE("bad glider parameters and states throw soaring::invalid_argument") {
  const auto expect = [](GliderParams p, const std::string& name) {
    try {
      Glider g(p);
      FAIL("no exception for " << name);
    } catch (const soaring::invalid_argument& e) {
      CHECK(e.parameter() == name);
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  GliderParams p;
  p.decision_interval = 0.12;  // not a multiple of dt = 0.05
  expect(p, "GliderParams.decision_interval");
  p = {};
  p.dt = 0.0;
  expect(p, "GliderParams.dt");
  p = {};
  p.dt = -0.05;
  expect(p, "GliderParams.dt");
  p = {};
  p.dt = nan;
  expect(p, "GliderParams.dt");
  p = {};
  p.bank_limit_deg = 45.0;  // not a multiple of 10
  expect(p, "GliderParams.bank_limit_deg");
  p = {};
  p.drag_coefficient = -1.0;
  expect(p, "GliderParams.drag_coefficient");
  CHECK(reference_glider_params().steps_per_decision() == 20);
  CHECK(GliderParams{}.steps_per_decision() == 10);
  CHECK(GliderParams{}.bank_levels() == 9);

  const Glider g;
  GliderState s;
  CHECK_THROWS_AS(g.set_bank(s, 50.0 * deg), soaring::invalid_argument);
  CHECK_NOTHROW(g.set_bank(s, -40.0 * deg));
  s.position.x = nan;
  CHECK_THROWS_AS(g.validate(s), soaring::invalid_argument);
}

TEST_CASE("a move or a bank far outside its range is refused, not undefined") {
  const Glider g;
  const GliderState level;
  // |INT_MIN| has no int: the move range is tested without abs().
  CHECK_FALSE(g.allowed(level, std::numeric_limits<int>::min()));
  CHECK(g.hold(level, std::numeric_limits<int>::min()) == 0);
  CHECK_THROWS_AS(
      [&] {
        GliderState s;
        g.apply(s, std::numeric_limits<int>::min());
      }(),
      soaring::invalid_argument);
  // A bank of -2^31 steps was level INT_MIN, whose table index lay 2^31
  // entries before the table (a crash in step()); any bank beyond +-10^9
  // steps (or NaN) is now a level of +-10^9, far outside the limit.
  const double step = GliderParams{}.bank_step();
  for (double bank : {-2147483648.0 * step, 1e300, -1e300, std::nan("")}) {
    GliderState s;
    s.bank = bank;
    CHECK(g.moves(s).view().empty());
    CHECK_FALSE(g.allowed(s, 0));
    CHECK((g.control_index(s) < 0 || g.control_index(s) >= g.control_count()));
    const GliderState next = g.step(s, 0.0, 0.05, still_air);
    CHECK((next.bank == s.bank || std::isnan(s.bank)));
  }
}
