// The planning interface (predict/planning.hpp): predictors' own plans
// against the generic adaptor, and the planner's decisions through either.

#include <doctest/doctest.h>

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <vector>

#include "soaring/kernel/kolmogorov.hpp"
#include "soaring/kernel/squared_exponential.hpp"
#include "soaring/kernel/tabulated.hpp"
#include "soaring/plan/mcts.hpp"
#include "soaring/plan/segment_map.hpp"
#include "soaring/plan/wind_grid.hpp"
#include "soaring/core/random.hpp"
#include "soaring/dynamics/integrators.hpp"
#include "soaring/predict/full_information.hpp"
#include "soaring/predict/gaussian_process.hpp"
#include "soaring/predict/known_wind.hpp"
#include "soaring/predict/no_information.hpp"
#include "soaring/predict/planning.hpp"
#include "soaring/wind/fourier_wind.hpp"
#include "soaring/wind/thermal.hpp"
#include "support.hpp"

using namespace soaring;

namespace {

// A predictor seen only through the Predictor concept: it has no plan of its
// own, so a planner reaches it through GenericPlan.
template <class P>
class Opaque {
 public:
  explicit Opaque(const P& p) : p_(&p) {}
  void observe(double, const Vec3&, const Vec3&) {}
  [[nodiscard]] Vec3 predict(double t, const Vec3& x) const { return p_->predict(t, x); }
  [[nodiscard]] double variance(double t, const Vec3& x) const { return p_->variance(t, x); }

 private:
  const P* p_;
};
static_assert(Predictor<Opaque<NoInformation>> && !PlanningPredictor<Opaque<NoInformation>>);
static_assert(std::same_as<plan_t<Opaque<NoInformation>>, GenericPlan<Opaque<NoInformation>>>);

std::vector<double> planned_times(double t0, int depth) {
  std::vector<double> t;
  for (int k = 0; k < depth; ++k) t.push_back(t0 + (k + 0.5) * 0.5);
  return t;
}

// A glider that sampled a field for 10 s along a straight glide.
struct Scene {
  FourierWind wind = test::make_wind(16, 21);
  GliderState state{{10.0, 20.0, 25.0}, {1.0, 0.0, -0.05}, 0.0};
  double t = 0.0;

  template <class Gp>
  void sample(Gp& gp) {
    GliderState s{{10.0, 20.0, 25.0}, {1.0, 0.0, -0.05}, 0.0};
    double tt = 0.0;
    for (int k = 0; k < 20; ++k) {
      gp.observe(tt, s.position, wind.velocity(s.position));
      if (k < 19) {
        s.position += s.velocity * 0.5;
        tt += 0.5;
      }
    }
    state = s;
    t = tt;
  }
};

// Decisions of two planners with the same seed, one through P's own plan and
// one through the generic adaptor, from the same states.
template <class P>
void same_decisions(const P& predictor, const GliderState& start, double t, double value_tol) {
  const Glider glider;
  MctsParams mp;
  mp.playouts = 1500;
  Mcts<P> own(glider, mp, 3, 1);
  Mcts<Opaque<P>> generic(glider, mp, 3, 1);
  const Opaque<P> opaque(predictor);
  GliderState s = start;
  for (std::uint64_t k = 0; k < 3; ++k) {
    const Decision a = own.decide(s, predictor, t, k);
    const Decision b = generic.decide(s, opaque, t, k);
    CHECK(a.move == b.move);
    CHECK(a.children == b.children);
    CHECK(a.nodes == b.nodes);
    for (int c = 0; c < a.children; ++c) {
      CHECK(a.visits[c] == b.visits[c]);
      CHECK(std::abs(a.values[c] - b.values[c]) <= value_tol);
    }
    glider.apply(s, a.move);
    s.position += s.velocity * 0.5;
    t += 0.5;
  }
}

}  // namespace

TEST_CASE("plans equal predict(t, x) at their times") {
  Scene sc;
  using SeGp = GaussianProcess<SquaredExponentialKernel>;
  SeGp se(SquaredExponentialKernel{5.0, 20.0, 0.01}, GpParams{});
  sc.sample(se);
  const std::vector<double> times = planned_times(sc.t, 20);
  const auto points = test::random_points(64, 50.0, 5);

  // Non-tabulated kernel: a slice calls the kernel with the same lags and
  // sums in the same order as predict(t, x). That gives the same bits
  // unless the compiler builds the two kernel loops differently: at -O3 in
  // this file GCC 12 does, and one kernel value in a sum can differ by an
  // ulp (measured: |dw| <= 1.4e-17 v_c, on winds of 1e-13..1e-4 v_c, in 589
  // of 1280 points). The bound 1e-15 v_c is 70 times that worst difference
  // and far below any wind that matters (1 cm/s is 1e-3 v_c).
  const auto se_plan = make_plan(se, times);
  REQUIRE(se_plan.size() == times.size());
  // Full information: a slice holds the time weights predict(t, x) computes.
  const FullInformation<FourierWind, ModeDecay> full(sc.wind);
  const auto full_plan = make_plan(full, times);
  const NoInformation none;
  const auto none_plan = make_plan(none, times);
  const Thermal thermal{ThermalParams{}};
  const KnownWind<Thermal> known(thermal);
  const auto known_plan = make_plan(known, times);
  int checked = 0;
  for (std::size_t k = 0; k < times.size(); ++k)
    for (const Vec3& x : points) {
      CHECK(norm(se_plan[k].predict(x) - se.predict(times[k], x)) <= 1e-15);
      CHECK(full_plan[k].predict(x) == full.predict(times[k], x));
      CHECK(none_plan[k].predict(x) == Vec3{});
      CHECK(known_plan[k].predict(x) == thermal.velocity(x));
      ++checked;
    }
  CHECK(checked == 20 * 64);

  // The generic adaptor is predict(t, x) by construction.
  const auto generic = make_generic_plan(full, times);
  CHECK(generic[3].predict(points[0]) == full.predict(times[3], points[0]));

  // Tabulated kernel: the slices read the table's fixed-lag slices, equal to
  // its 2-D lookups to rounding (|dK| <= ~1e-16 per sample, the GP test's
  // bound 1e-14 on K); the mean is a sum of 20 alpha_i K_i with |alpha| of
  // order 1 here: measured 6e-17 v_c, bounded by 1e-13 v_c.
  const WindParams& wp = sc.wind.params();
  const Tabulated<KolmogorovKernel> table(KolmogorovKernel(wp), 60.0, 40.0);
  GaussianProcess<Tabulated<KolmogorovKernel>> gp(table, GpParams{});
  sc.sample(gp);
  const auto gp_plan = make_plan(gp, times);
  double worst = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k)
    for (const Vec3& x : points) worst = std::max(worst, norm(gp_plan[k].predict(x) - gp.predict(times[k], x)));
  MESSAGE("tabulated GP plan against predict(t, x): max |dw| = " << worst);
  CHECK(worst < 1e-13);
}

TEST_CASE("a planner decides the same through a predictor's plan and the generic adaptor") {
  // Where the plan computes what predict(t, x) computes (no information, a
  // known field, full information, a GP without a table), the moves and
  // visit counts are required equal and the children's mean values equal to
  // 1e-12 v_c^2, not bit for bit: the two planners are separate
  // instantiations, and GCC fuses multiply-adds into FMAs differently in
  // them depending on inlining and the CPU (core/arithmetic.hpp). Measured:
  // bit-equal on an AMD EPYC; in the dev build on an Intel Xeon (Skylake),
  // the no-information planner's values differ by up to 3.3e-16 (a few
  // ulps of values ~0.7). A plan that predicted another wind would move
  // them by far more than 1e-12.
  constexpr double rounding = 1e-12;
  Scene sc;
  SUBCASE("no information") { same_decisions(NoInformation{}, sc.state, sc.t, rounding); }
  SUBCASE("known steady field") {
    const Thermal thermal{ThermalParams{}};
    same_decisions(KnownWind<Thermal>(thermal), GliderState{{3.0, 2.0, 10.0}, {1.0, 0.0, 0.0}, 0.0},
                   0.0, rounding);
  }
  SUBCASE("full information") {
    const FullInformation<FourierWind, ModeDecay> full(sc.wind);
    same_decisions(full, sc.state, sc.t, rounding);
  }
  SUBCASE("Gaussian process, squared-exponential kernel") {
    GaussianProcess<SquaredExponentialKernel> gp(SquaredExponentialKernel{5.0, 20.0, 0.01},
                                                 GpParams{});
    sc.sample(gp);
    same_decisions(gp, sc.state, sc.t, rounding);
  }
  SUBCASE("Gaussian process, tabulated Kolmogorov kernel") {
    // Winds equal to ~1e-13 (above): scores of 20 segments differ by far
    // less than 1e-9 v_c^2, and no move or visit count changes.
    const Tabulated<KolmogorovKernel> table(KolmogorovKernel(sc.wind.params()), 60.0, 40.0);
    GaussianProcess<Tabulated<KolmogorovKernel>> gp(table, GpParams{});
    sc.sample(gp);
    same_decisions(gp, sc.state, sc.t, 1e-9);
  }
}

TEST_CASE("the segment flow map reproduces the held-wind flow") {
  // Starts spread over the planner's range: airspeed 8-13 m/s, climb angle
  // -14..+9 deg, any heading and bank level, winds of 1 m/s RMS. Reference:
  // 8 RK4 steps of the segment (its own error ~1e-9). The bicubic table's
  // error is measured at 2.6e-6 v_c^2 in energy on the default 32 x 32
  // grid; the bound 1e-5 is 45x below the single-RK4-step error the map
  // replaces (~5e-4, checked below as the contrast).
  const Glider g;
  SegmentMap<Glider> map(g, 0.5);
  const CounterRng rng(3, RngDomain::user);
  double worst_u = 0.0, worst_e = 0.0, worst_coarse = 0.0;
  for (std::uint64_t i = 0; i < 4000; ++i) {
    const double level = std::floor(9.0 * rng.uniform(i, 2)) - 4.0;
    GliderState s{{50.0 * rng.uniform(i, 0), 50.0 * rng.uniform(i, 1), 20.0}, {}, level * g.params().bank_step()};
    const double v = 0.8 + 0.5 * rng.uniform(i, 3), head = 6.283 * rng.uniform(i, 4),
                 gam = -0.25 + 0.4 * rng.uniform(i, 5);
    const Vec3 w{0.1 * rng.normal(i, 6), 0.1 * rng.normal(i, 7), 0.1 * rng.normal(i, 8)};
    s.velocity = Vec3{v * std::cos(gam) * std::cos(head), v * std::cos(gam) * std::sin(head),
                      v * std::sin(gam)} + w;
    const auto held = [&w](const Vec3&, double) { return w; };
    GliderState exact = s;
    for (int k = 0; k < 8; ++k) exact = rk4_step(g, exact, 0.0, 0.5 / 8, held);
    const GliderState coarse = rk4_step(g, s, 0.0, 0.5, held);
    GliderState fast = s;
    REQUIRE(map.fly(fast, w));
    CHECK(fast.bank == s.bank);
    worst_u = std::max(worst_u, norm(fast.velocity - exact.velocity));
    worst_e = std::max(worst_e, std::abs(g.energy(fast, w) - g.energy(exact, w)));
    worst_coarse = std::max(worst_coarse, std::abs(g.energy(coarse, w) - g.energy(exact, w)));
  }
  MESSAGE("segment map: max |du| " << worst_u << ", |d eps| " << worst_e
                                   << "; one RK4 step: |d eps| " << worst_coarse);
  CHECK(worst_u < 1e-5);
  CHECK(worst_e < 1e-5);
  CHECK(worst_coarse > 10.0 * worst_e);
  // Off the grid (an airspeed of 40 m/s): false, the state unchanged.
  GliderState far{{0.0, 0.0, 0.0}, {4.0, 0.0, 0.0}, 0.0};
  const GliderState before = far;
  CHECK_FALSE(map.fly(far, Vec3{}));
  CHECK(far.position == before.position);
  CHECK(far.velocity == before.velocity);
}

TEST_CASE("the wind grid interpolates a plan's winds near the glider") {
  // A GP over 10 s of samples of an N = 16 field (correlation length ~50 m):
  // trilinear interpolation on a 10 m grid errs by ~h^2/8 |d2w/dx2|, a few
  // per cent of the wind's RMS at worst; bound 8% of the field RMS over the
  // queries, and the RMS error below 2%. Points beyond the box are answered
  // by the plan exactly; a new decision refills every node it uses.
  Scene sc;
  const Tabulated<KolmogorovKernel> table(KolmogorovKernel(sc.wind.params()), 60.0, 40.0);
  GaussianProcess<Tabulated<KolmogorovKernel>> gp(table, GpParams{});
  sc.sample(gp);
  const std::vector<double> times = planned_times(sc.t, 20);
  const auto plan = make_plan(gp, times);
  WindGrid<plan_t<decltype(gp)>> grid;
  const double h = 1.0;  // 10 m in l_c
  grid.reset(plan, times.size(), sc.state.position, 1.0, 0.5, h, 1.25);
  const CounterRng rng(9, RngDomain::user);
  double sq = 0.0, ref = 0.0, worst = 0.0;
  int n = 0;
  for (std::uint64_t i = 0; i < 3000; ++i) {
    const std::size_t k = i % times.size();
    const double reach = 0.5 * static_cast<double>(k + 1);  // where slice k's points lie
    const Vec3 x = sc.state.position + Vec3{reach * (2.0 * rng.uniform(i, 0) - 1.0),
                                            reach * (2.0 * rng.uniform(i, 1) - 1.0),
                                            0.2 * reach * (2.0 * rng.uniform(i, 2) - 1.0)};
    const Vec3 exact = plan[k].predict(x);
    const Vec3 fast = grid.predict(k, x);
    sq += norm_squared(fast - exact);
    ref += norm_squared(exact);
    worst = std::max(worst, norm(fast - exact));
    ++n;
  }
  const double rms = std::sqrt(ref / n);
  MESSAGE("wind grid 10 m: RMS error " << std::sqrt(sq / n) / rms << ", max " << worst / rms
                                       << " of the wind RMS " << rms << " v_c");
  CHECK(grid.outside() == 0);
  CHECK(grid.filled() > 0);
  CHECK(std::sqrt(sq / n) < 0.02 * rms);
  CHECK(worst < 0.08 * rms);
  // Far away: the plan's own value, exactly.
  const Vec3 far = sc.state.position + Vec3{40.0, 0.0, 0.0};
  CHECK(grid.predict(3, far) == plan[3].predict(far));
  CHECK(grid.outside() == 1);
  // On a node the grid holds the plan's value (to float rounding).
  const Vec3 node = sc.state.position + Vec3{-(0.5 * 4 * 1.25 + h), -(0.5 * 4 * 1.25 + h),
                                             -(0.25 * (0.5 * 4 * 1.25 + h) + h)};
  CHECK(norm(grid.predict(3, node) - plan[3].predict(node)) < 1e-6);
  // A new decision with another plan (the GP after one more sample): no
  // value of the old one survives.
  gp.observe(sc.t + 0.5, sc.state.position, Vec3{0.3, -0.2, 0.4});
  const auto plan2 = make_plan(gp, times);
  grid.reset(plan2, times.size(), sc.state.position, 1.0, 0.5, h, 1.25);
  CHECK(norm(grid.predict(3, node) - plan2[3].predict(node)) < 1e-6);
}
