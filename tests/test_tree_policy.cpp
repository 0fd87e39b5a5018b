// The planner's tree policies (the types Uct, Proportional and
// ProportionalFltMin of plan/mcts/selection.hpp,
// docs/planning.md#tree-policies): the proportional rules' weights and draws,
// their determinism, and what they do to a search.

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <ratio>
#include <string>
#include <vector>

#include "soaring/plan/mcts.hpp"
#include "soaring/predict/known_wind.hpp"
#include "soaring/predict/no_information.hpp"
#include "soaring/wind/thermal.hpp"
#include "support.hpp"

using namespace soaring;

namespace {

// A child's statistics as the selection rules read them.
struct Child {
  double value;
  int visits;
};

// The proportional rules and UCT as runtime tags of this test (the planner
// takes them as types).
enum class Rule { uct, proportional, flt_min };

std::vector<double> weights(Rule policy, const std::vector<Child>& ch) {
  std::vector<double> w(ch.size());
  if (policy == Rule::proportional)
    Proportional::weights(ch.data(), static_cast<int>(ch.size()), w.data());
  else
    ProportionalFltMin::weights(ch.data(), static_cast<int>(ch.size()), w.data());
  return w;
}

// The child a proportional rule draws with the uniform u.
int draw_child(Rule policy, const Child* ch, int count, double u) {
  const auto draw = [u] { return u; };
  return policy == Rule::proportional ? Proportional{}.select(ch, count, 0, draw)
                                      : ProportionalFltMin{}.select(ch, count, 0, draw);
}

// Empirical frequencies of n draws of draw_child with uniforms from a
// counter-based stream of its own.
std::vector<double> frequencies(Rule policy, const std::vector<Child>& ch, int n) {
  const CounterRng rng(2027, RngDomain::user);
  std::vector<double> f(ch.size(), 0.0);
  int outside = 0;
  for (int i = 0; i < n; ++i) {
    const int c = draw_child(policy, ch.data(), static_cast<int>(ch.size()),
                             rng.uniform(static_cast<std::uint64_t>(i)));
    if (c < 0 || c >= static_cast<int>(ch.size())) {
      ++outside;
      continue;
    }
    f[static_cast<std::size_t>(c)] += 1.0 / n;
  }
  CHECK(outside == 0);
  return f;
}

std::string name(Rule p) {
  return p == Rule::proportional ? "proportional" : "proportional_flt_min";
}

using test::level_flight;

// A Mcts decision with the tree policy Tree (and batch), all else default.
template <class Tree, class P>
Decision decide_with(int batch, int playouts, std::uint64_t seed, const GliderState& s,
                     const P& predictor) {
  MctsParams p;
  p.playouts = playouts;
  p.batch = batch;
  if (batch == 1) {
    Mcts<P, Glider, Tree> m(Glider{}, p, seed, 0);
    return m.decide(s, predictor, 0.0, 0);
  }
  Mcts<P, Glider, Tree, HeldWind<>, Batched> m(Glider{}, p, seed, 0);
  return m.decide(s, predictor, 0.0, 0);
}
template <class P>
Decision decide(Rule policy, int batch, int playouts, std::uint64_t seed, const GliderState& s,
                const P& predictor) {
  switch (policy) {
    case Rule::proportional:
      return decide_with<Proportional>(batch, playouts, seed, s, predictor);
    case Rule::flt_min:
      return decide_with<ProportionalFltMin>(batch, playouts, seed, s, predictor);
    default:
      return decide_with<Uct>(batch, playouts, seed, s, predictor);
  }
}

}  // namespace

TEST_CASE("proportional tree policies: the weights w_c and the frequencies of the draws") {
  // The weights against the formulas written out by hand; then 2 x 10^5
  // draws per case, each child's frequency within 5 binomial standard
  // deviations sqrt(p (1 - p) / n) of w_c / sum w (a fixed stream: a 5 sigma
  // band passes a correct rule for any stream but with probability ~1e-6
  // per child, and a wrong rule fails it: each case checks that its
  // expected probabilities differ from the uniform ones and from the other
  // policy's by more than the band, so the test tells them apart).
  const double flt_min = static_cast<double>(std::numeric_limits<float>::min());
  struct Case {
    std::string what;
    std::vector<Child> children;
    std::vector<double> proportional, flt_min;  // the expected weights
  };
  const std::vector<Case> cases = {
      // Mixed signs: range normalisation (V - V_min) / (V_max - V_min) with
      // V_min = -0.1, V_max = 0.3; the FLT_MIN rule divides by V_max = 0.3
      // and clamps the negative mean to 0.
      {"mixed signs",
       {{0.3, 10}, {-0.1, 40}, {0.2, 5}},
       {1.0 + 1.0 / std::sqrt(10.0), 0.0 + 1.0 / std::sqrt(40.0), 0.75 + 1.0 / std::sqrt(5.0)},
       {1.0 + 1.0 / std::sqrt(10.0), 0.0 + 1.0 / std::sqrt(40.0),
        0.2 / 0.3 + 1.0 / std::sqrt(5.0)}},
      // All negative (a sinking glider): the FLT_MIN rule's value terms all
      // clamp to 0, its weights are 1 / sqrt(N_c) = 1, 1/2, 1/10; the range
      // rule still ranks the means (-0.75 best, -0.9 worst).
      {"all negative",
       {{-0.8, 1}, {-0.75, 4}, {-0.9, 100}},
       {0.1 / 0.15 + 1.0, 1.0 + 0.5, 0.0 + 0.1},
       {1.0, 0.5, 0.1}},
      // All positive, four children: V / V_max against (V - V_min) / range.
      {"all positive",
       {{0.5, 20}, {0.25, 3}, {0.1, 7}, {0.4, 1}},
       {1.0 + 1.0 / std::sqrt(20.0), 0.15 / 0.4 + 1.0 / std::sqrt(3.0), 0.0 + 1.0 / std::sqrt(7.0),
        0.3 / 0.4 + 1.0},
       {1.0 + 1.0 / std::sqrt(20.0), 0.5 + 1.0 / std::sqrt(3.0), 0.2 + 1.0 / std::sqrt(7.0),
        0.8 + 1.0}},
      // All equal and negative: no value term under either rule.
      {"all equal",
       {{-0.5, 1}, {-0.5, 4}, {-0.5, 9}},
       {1.0, 0.5, 1.0 / 3.0},
       {1.0, 0.5, 1.0 / 3.0}},
      // A largest mean below FLT_MIN: the normaliser stays FLT_MIN.
      {"tiny positive mean",
       {{0.5 * flt_min, 1}, {-1.0, 1}},
       {1.0 + 1.0, 0.0 + 1.0},
       {0.5 + 1.0, 0.0 + 1.0}},
  };
  constexpr int n = 200000;
  for (const Case& k : cases) {
    CAPTURE(k.what);
    for (const Rule policy : {Rule::proportional, Rule::flt_min}) {
      CAPTURE(name(policy));
      const std::vector<double>& expected =
          policy == Rule::proportional ? k.proportional : k.flt_min;
      const std::vector<double>& other =
          policy == Rule::proportional ? k.flt_min : k.proportional;
      // The rule and the hand formulas round differently (e.g. 0.15 / 0.4
      // against (0.25 - 0.1) / (0.5 - 0.1)): a few ulp, 1e-14 relative.
      const std::vector<double> w = weights(policy, k.children);
      for (std::size_t c = 0; c < w.size(); ++c)
        CHECK(w[c] == doctest::Approx(expected[c]).epsilon(1e-14));
      double sum = 0.0, other_sum = 0.0;
      for (std::size_t c = 0; c < w.size(); ++c) {
        sum += expected[c];
        other_sum += other[c];
      }
      const std::vector<double> f = frequencies(policy, k.children, n);
      bool tells_uniform = false, tells_other = false;
      for (std::size_t c = 0; c < f.size(); ++c) {
        const double p = expected[c] / sum;
        const double band = 5.0 * std::sqrt(p * (1.0 - p) / n);
        MESSAGE(k.what << ", " << name(policy) << ", child " << c << ": frequency " << f[c]
                       << ", expected " << p << " +- " << band);
        CHECK(std::abs(f[c] - p) <= band);
        tells_uniform =
            tells_uniform || std::abs(p - 1.0 / static_cast<double>(f.size())) > 2 * band;
        tells_other = tells_other || std::abs(p - other[c] / other_sum) > 2 * band;
      }
      CHECK(tells_uniform);
      if (k.what != "all equal")
        CHECK(tells_other);
    }
  }
  // The draw's ends: u = 0 gives the first child, u just below 1 the last.
  const std::vector<Child> ch = {{-0.8, 1}, {-0.75, 4}, {-0.9, 100}};
  CHECK(draw_child(Rule::flt_min, ch.data(), 3, 0.0) == 0);
  CHECK(draw_child(Rule::flt_min, ch.data(), 3, std::nextafter(1.0, 0.0)) == 2);
}

TEST_CASE("proportional tree policies: reproducible, and batched playouts count virtual visits") {
  // Same seed: the same decision, bit for bit, sequentially and with 8
  // playouts in flight; another seed draws another tree. In still air
  // every mean is negative, so the FLT_MIN rule's draws depend on the
  // visits alone: a batch's virtual visits are the visits the same
  // playouts see sequentially, so batch 8 gives the sequential tree
  // exactly (if virtual visits were not counted, it would not).
  const UniformWind air(Vec3{0.05, -0.02, 0.01});
  const KnownWind<UniformWind> known(air);
  const GliderState s = level_flight(Glider{}.params().bank_step());
  for (const Rule policy : {Rule::proportional, Rule::flt_min}) {
    CAPTURE(name(policy));
    for (const int batch : {1, 8}) {
      CAPTURE(batch);
      const Decision a = decide(policy, batch, 800, 11, s, known);
      const Decision b = decide(policy, batch, 800, 11, s, known);
      CHECK(a.move == b.move);
      CHECK(a.visits == b.visits);
      CHECK(a.values == b.values);
      CHECK(a.nodes == b.nodes);
      const Decision c = decide(policy, batch, 800, 12, s, known);
      CHECK(c.values != a.values);
      // The draws change the tree: not UCT's.
      const Decision u = decide(Rule::uct, batch, 800, 11, s, known);
      CHECK(u.visits != a.visits);
    }
  }
  const NoInformation none;
  const Decision one =
      decide(Rule::flt_min, 1, 1000, 3, level_flight(), none);
  const Decision eight =
      decide(Rule::flt_min, 8, 1000, 3, level_flight(), none);
  CHECK(one.visits == eight.visits);
  CHECK(one.values == eight.values);
  CHECK(one.nodes == eight.nodes);
  // With a value term (the range rule), batching changes which leaves are taken.
  const Decision p1 = decide(Rule::proportional, 1, 1000, 3, level_flight(), none);
  const Decision p8 = decide(Rule::proportional, 8, 1000, 3, level_flight(), none);
  CHECK(p1.visits != p8.visits);
  // No state carries over between decisions: the same decision on the same
  // planner repeats, another decision index draws another tree.
  MctsParams p;
  p.playouts = 500;
  Mcts<NoInformation, Glider, Proportional> m(Glider{}, p, 5, 2);
  const Decision d1 = m.decide(level_flight(), none, 0.0, 4);
  const Decision d2 = m.decide(level_flight(), none, 0.0, 4);
  CHECK(d1.values == d2.values);
  const Decision d3 = m.decide(level_flight(), none, 0.0, 5);  // another decision index
  CHECK(d3.values != d1.values);
}

TEST_CASE(
    "proportional tree policies find the better move; FLT_MIN spreads a sinking search evenly") {
  // Towards a thermal 60 m to the left (the UCT test of test_mcts.cpp):
  // both proportional rules turn in (+1) with a positive expected gain, for
  // three seeds and with batches. Their expected gains are lower than
  // UCT's (measured 0.27-0.30 against 0.68-0.70 v_c^2: the draws keep
  // flying the worse subpaths, whose scores enter the means).
  ThermalParams tp;
  tp.x = 0.0;
  tp.y = 0.0;
  const Thermal thermal(tp);
  const KnownWind<Thermal> known(thermal);
  const GliderState towards{{0.0, -6.0, 10.0}, {1.0, 0.0, 0.0}, 0.0};
  for (const Rule policy : {Rule::proportional, Rule::flt_min})
    for (const int batch : {1, 8})
      for (const std::uint64_t seed : {1, 2, 3}) {
        CAPTURE(name(policy));
        CAPTURE(batch);
        CAPTURE(seed);
        const Decision d = decide(policy, batch, 4000, seed, towards, known);
        CHECK(d.move == 1);
        CHECK(d.expected_gain > 0.0);
        CHECK(d.values[0] < d.values[2]);
      }
  // Rolling out of a 30 deg bank in still air: every mean is negative and
  // -1 is best by ~0.025 v_c^2 (test_mcts.cpp). All three policies roll
  // out; UCT and the range rule put most playouts into the best child,
  // while FLT_MIN, whose value terms all clamp to 0, draws by 1 / sqrt(N)
  // alone and keeps the three root children's visits nearly equal.
  // Measured over seeds 1-5 with 2000 playouts: max / min visits 1.8-1.9
  // (UCT), 8.0-9.5 (range rule), 1.02-1.07 (FLT_MIN, each child within 4% of
  // 2000 / 3). Bounds: > 1.4, > 3 and < 1.2 (each child within 10% of
  // 2000 / 3): uniform draws alone would spread them by 21 visits (1 sigma,
  // 3% of 2000 / 3); the 1 / sqrt(N) rule pulls them together.
  const NoInformation none;
  const GliderState banked = level_flight(3 * Glider{}.params().bank_step());
  const auto ratio = [](const Decision& d) {
    const int hi = std::max({d.visits[0], d.visits[1], d.visits[2]});
    const int lo = std::min({d.visits[0], d.visits[1], d.visits[2]});
    return static_cast<double>(hi) / lo;
  };
  for (const std::uint64_t seed : {1, 2, 3, 4, 5}) {
    CAPTURE(seed);
    const Decision u = decide(Rule::uct, 1, 2000, seed, banked, none);
    const Decision p = decide(Rule::proportional, 1, 2000, seed, banked, none);
    const Decision f = decide(Rule::flt_min, 1, 2000, seed, banked, none);
    MESSAGE("seed " << seed << " visits uct " << u.visits[0] << " " << u.visits[1] << " "
                    << u.visits[2] << ", proportional " << p.visits[0] << " " << p.visits[1] << " "
                    << p.visits[2] << ", flt_min " << f.visits[0] << " " << f.visits[1] << " "
                    << f.visits[2]);
    for (const Decision* d : {&u, &p, &f}) {
      CHECK(d->move == -1);
      CHECK(d->values[0] < 0.0);
      CHECK(d->values[1] < 0.0);
      CHECK(d->values[2] < 0.0);
    }
    CHECK(ratio(u) > 1.4);
    CHECK(ratio(p) > 3.0);
    CHECK(ratio(f) < 1.2);
    for (int c = 0; c < 3; ++c)
      CHECK(std::abs(f.visits[c] - 2000.0 / 3.0) < 0.1 * 2000.0 / 3.0);
  }
}

TEST_CASE("Uct: the child with the largest V + 2 C sqrt(2 ln N / N_c), the first of equals") {
  // The bonus written out by hand for C = 0.5 and C = 2 (the planner's
  // tables hold sqrt(2 ln n) and 1 / sqrt(n) to the last bit of the
  // direct formula, so the ranking is exact).
  const std::vector<Child> ch = {{0.90, 50}, {0.10, 5}, {0.85, 60}, {0.10, 5}};
  for (const double c : {0.1, 0.5, 2.0}) {
    CAPTURE(c);
    MctsParams p;
    p.exploration = c;
    const Uct uct(p);
    int total = 0;
    for (const Child& k : ch) total += k.visits;
    int best = 0;
    double best_u = -1e300;
    for (int i = 0; i < 4; ++i) {
      const double u = ch[static_cast<std::size_t>(i)].value +
                       2.0 * c * std::sqrt(2.0 * std::log(static_cast<double>(total)) /
                                           ch[static_cast<std::size_t>(i)].visits);
      if (u > best_u + 1e-12) {
        best_u = u;
        best = i;
      }
    }
    const auto no_draw = [] { return 0.5; };
    CHECK(uct.select(ch.data(), 4, total, no_draw) == best);
  }
  // With C = 0.1 the best mean wins; with C = 2 the little-visited child 1
  // (its twin 3 loses the tie) does: the two cases tell the bonus apart.
  MctsParams low, high;
  low.exploration = 0.1;
  high.exploration = 2.0;
  const auto no_draw = [] { return 0.5; };
  CHECK(Uct(low).select(ch.data(), 4, 120, no_draw) == 0);
  CHECK(Uct(high).select(ch.data(), 4, 120, no_draw) == 1);
}

namespace {
// A user's tree policy: always the last child.
struct LastChild {
  explicit LastChild(const MctsParams&) {}
  template <class Child, class Draw>
  int select(const Child*, int count, int /*parent_visits*/, Draw&&) const {
    return count - 1;
  }
};
}  // namespace

TEST_CASE("TreePolicy: the policy types model the concept, other types do not") {
  static_assert(TreePolicy<Uct> && TreePolicy<Proportional> && TreePolicy<ProportionalFltMin>);
  static_assert(!TreePolicy<int> && !TreePolicy<MctsParams>);
  // With LastChild the planner visits the root children in order once each
  // (unvisited children first), and afterwards only the last.
  static_assert(TreePolicy<LastChild>);
  MctsParams p;
  p.playouts = 50;
  p.depth = 3;
  Mcts<NoInformation, Glider, LastChild> m(Glider{}, p, 1, 0);
  const Decision d = m.decide(level_flight(), NoInformation{}, 0.0, 0);
  CHECK(d.visits[0] == 1);
  CHECK(d.visits[1] == 1);
  CHECK(d.visits[2] == 48);
}

namespace {
// Frequencies of n draws of `policy` over ch with parent visits `parent`,
// the uniforms from a counter-based stream of their own.
template <class T>
std::vector<double> roulette_frequencies(const T& policy, const std::vector<Child>& ch,
                                         int parent, int n) {
  const CounterRng rng(2029, RngDomain::user);
  std::vector<double> f(ch.size(), 0.0);
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform(static_cast<std::uint64_t>(i));
    const int c = policy.select(ch.data(), static_cast<int>(ch.size()), parent, [u] { return u; });
    REQUIRE(c >= 0);
    REQUIRE(c < static_cast<int>(ch.size()));
    f[static_cast<std::size_t>(c)] += 1.0 / n;
  }
  return f;
}
}  // namespace

TEST_CASE("ReferenceRoulette: the uniform phase, the weights and the draw frequencies") {
  // Each case's expected probabilities written out by hand from the rule;
  // 2 x 10^5 draws, every frequency within 5 binomial SDs (the band passes a
  // correct rule with probability ~1 - 1e-6 per child; each case's
  // probabilities differ from the neighbouring rules' by more than 2 bands,
  // checked below, so a wrong rule fails).
  constexpr int n = 200000;
  const double flt_min = static_cast<double>(std::numeric_limits<float>::min());
  struct Case {
    std::string what;
    std::vector<Child> children;
    int parent;
    std::vector<double> weights;      // U = 0.5
    std::vector<double> weights_old;  // U = 1 (the older revision)
  };
  const double e15 = 1.0 / std::sqrt(15.0), e6 = 1.0 / std::sqrt(6.0);
  const std::vector<Case> cases = {
      // No child visited, or one: uniform, whatever the values.
      {"none visited", {{0.0, 0}, {0.0, 0}, {0.0, 0}}, 1, {1, 1, 1}, {1, 1, 1}},
      {"one visited", {{0.0, 0}, {0.9, 7}, {0.0, 0}}, 8, {1, 1, 1}, {1, 1, 1}},
      // Mixed signs with an unvisited child: V_min = -0.1, V_max = 0.3, the
      // range max(FLT_MIN, 0.3) - (-0.1) = 0.4; the unvisited child weighs
      // U + 1/sqrt(15).
      {"mixed, one unvisited",
       {{0.3, 10}, {-0.1, 4}, {0.0, 0}},
       15,
       {1.0 + e15, 0.0 + e15, 0.5 + e15},
       {1.0 + e15, 0.0 + e15, 1.0 + e15}},
      // All negative: the range is FLT_MIN - V_min, so the value terms are
      // (V - V_min) / (-V_min) to within FLT_MIN.
      {"all negative",
       {{-0.5, 3}, {-0.8, 2}},
       6,
       {0.3 / (flt_min + 0.8) + e6, 0.0 + e6},
       {0.3 / (flt_min + 0.8) + e6, 0.0 + e6}},
      // Equal positive means: 0 / 0 in the rule, taken as a value term of 0.
      {"equal positive", {{0.2, 3}, {0.2, 2}}, 6, {e6, e6}, {e6, e6}},
  };
  const ReferenceRoulette<> now;
  const ReferenceRoulette<std::ratio<1>> old;
  for (const Case& k : cases) {
    CAPTURE(k.what);
    for (const bool older : {false, true}) {
      CAPTURE(older);
      const std::vector<double>& w = older ? k.weights_old : k.weights;
      double sum = 0.0;
      for (double x : w) sum += x;
      const std::vector<double> f = older ? roulette_frequencies(old, k.children, k.parent, n)
                                          : roulette_frequencies(now, k.children, k.parent, n);
      for (std::size_t c = 0; c < f.size(); ++c) {
        const double p = w[c] / sum;
        const double band = 5.0 * std::sqrt(p * (1.0 - p) / n);
        CHECK(std::abs(f[c] - p) <= band);
      }
    }
  }
  // The cases tell the rules apart: the unvisited weight moves child 2 of the
  // mixed case from 0.226 to 0.338 (bands ~0.005), and the range rule's
  // V_max - V_min would give the all-negative case 0.3 / 0.3 instead of
  // 0.3 / 0.8 (probabilities 0.71 against 0.53).
  const Case& mixed = cases[2];
  const double s0 = mixed.weights[0] + mixed.weights[1] + mixed.weights[2];
  const double s1 = mixed.weights_old[0] + mixed.weights_old[1] + mixed.weights_old[2];
  CHECK(std::abs(mixed.weights[2] / s0 - mixed.weights_old[2] / s1) > 0.1);
}

TEST_CASE("ReferenceRoulette in the planner: two new nodes per playout, no unvisited-first") {
  // Each playout adds the first unvisited node it reaches and one uniformly
  // drawn child of it, so after p playouts 1 + 2 p nodes have been visited
  // (no path of 300 playouts reaches depth 20 through visited nodes). The
  // first playout picks the root child uniformly (no child visited yet), so
  // over seeds every root child is first at times; under Uct it is always
  // move -1, the first in move order.
  const NoInformation none;
  MctsParams p;
  p.playouts = 300;
  for (const std::uint64_t seed : {1, 2, 3}) {
    Mcts<NoInformation, Glider, ReferenceRoulette<>> m(Glider{}, p, seed, 0);
    const Decision d = m.decide(level_flight(), none, 0.0, 0);
    int visited = 0;
    for (const auto& node : m.nodes()) visited += node.visits > 0;
    CHECK(visited == 1 + 2 * p.playouts);
    CHECK(d.visits[0] + d.visits[1] + d.visits[2] == p.playouts);
    // Reproducible: the same seed, the same tree.
    Mcts<NoInformation, Glider, ReferenceRoulette<>> again(Glider{}, p, seed, 0);
    const Decision e = again.decide(level_flight(), none, 0.0, 0);
    CHECK(e.visits == d.visits);
    CHECK(e.values == d.values);
  }
  std::array<int, 3> first{};
  MctsParams one;
  one.playouts = 1;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    Mcts<NoInformation, Glider, ReferenceRoulette<>> m(Glider{}, one, seed, 0);
    const Decision d = m.decide(level_flight(), none, 0.0, 0);
    for (int c = 0; c < 3; ++c) first[static_cast<std::size_t>(c)] += d.visits[c];
    Mcts<NoInformation> u(Glider{}, one, seed, 0);
    CHECK(u.decide(level_flight(), none, 0.0, 0).visits[0] == 1);
  }
  // 60 uniform draws over 3 children: each is drawn 20 +- 3.7 times; P(a
  // child never drawn) = 3 (2/3)^60 ~ 1e-10.
  for (const int c : first) CHECK(c > 0);
}
