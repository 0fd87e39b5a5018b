// The planner: Mcts (UCT over bank moves, docs/planning.md), its parameters and its
// planning integration.

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "soaring/plan/mcts.hpp"
#include "soaring/predict/known_wind.hpp"
#include "soaring/predict/no_information.hpp"
#include "soaring/sim/flight.hpp"
#include "soaring/wind/concepts.hpp"
#include "soaring/wind/thermal.hpp"
#include "support.hpp"

using namespace soaring;

namespace {

std::string thrown_parameter(const MctsParams& p) {
  try {
    p.validate();
  } catch (const soaring::invalid_argument& e) {
    return std::string(e.parameter());
  }
  return {};
}

using test::level_flight;

// The uniform wind as a predictor (steady and known).
using Uniform = KnownWind<UniformWind>;

// The exhaustive oracle: every path of `depth` moves the dynamics allows
// from s (Dynamics::moves at each state reached, so the bank limit prunes
// the tree), each scored by the planner's own evaluate(), and the best and
// worst score among the paths starting with each first move (index move + 1).
struct Exhaustive {
  std::vector<std::vector<int>> paths;
  std::vector<double> scores;
  std::array<double, 3> best{}, worst{};
  std::array<int, 3> count{};
  std::size_t best_path = 0;
  [[nodiscard]] double top() const { return scores[best_path]; }
  [[nodiscard]] double bottom() const { return *std::min_element(scores.begin(), scores.end()); }
};

void enumerate_paths(const Glider& g, const GliderState& s, int depth, std::vector<int>& prefix,
                     std::vector<std::vector<int>>& out) {
  if (static_cast<int>(prefix.size()) == depth) {
    out.push_back(prefix);
    return;
  }
  const Moves m = g.moves(s);
  for (const int move : m.view()) {
    GliderState x = s;
    g.apply(x, move);
    prefix.push_back(move);
    enumerate_paths(g, x, depth, prefix, out);
    prefix.pop_back();
  }
}

template <class P>
Exhaustive exhaustive(Mcts<P>& planner, const P& predictor, const GliderState& s, double t) {
  Exhaustive e;
  std::vector<int> prefix;
  enumerate_paths(planner.dynamics(), s, planner.params().depth, prefix, e.paths);
  e.best.fill(-std::numeric_limits<double>::infinity());
  e.worst.fill(std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < e.paths.size(); ++i) {
    const double v = planner.evaluate(s, predictor, t, e.paths[i]);
    e.scores.push_back(v);
    const auto c = static_cast<std::size_t>(e.paths[i][0] + 1);
    e.best[c] = std::max(e.best[c], v);
    e.worst[c] = std::min(e.worst[c], v);
    ++e.count[c];
    if (v > e.scores[e.best_path]) e.best_path = i;
  }
  return e;
}

// A pilot (sim/pilots.hpp) that flies a fixed list of moves, decision k
// making moves[k]: the gain actually flown along a path, by the Flight's
// own integration (RK4 steps of dt in the exact wind at every stage).
struct ScriptedPilot {
  using dynamics_type = Glider;
  std::vector<int> moves;
  void observe(double, const Vec3&, const Vec3&) noexcept {}
  [[nodiscard]] int decide(const GliderState&, double, std::uint64_t k) const {
    return moves.at(static_cast<std::size_t>(k));
  }
};

// Energy gain eps(end) - eps(start) (v_c^2) of flying `moves` from s in the
// steady field, from the Flight's recorded energies (metres of energy height).
template <class Field>
double flown_gain(const Field& field, const Glider& glider, const GliderState& s,
                  const std::vector<int>& moves) {
  Field copy = field;
  Flight<Field, Glider, ScriptedPilot> flight(copy, glider);
  flight.add(ScriptedPilot{moves}, s);
  flight.run(static_cast<double>(moves.size()) * glider.params().decision_interval);
  const auto track = flight.track(0);
  return (track.back().energy - track.front().energy) / glider.params().scales.length();
}

}  // namespace

TEST_CASE("bad planner parameters are rejected with the parameter's name") {
  MctsParams p;
  p.depth = 0;
  CHECK(thrown_parameter(p) == "MctsParams.depth");
  p = {};
  p.playouts = 0;
  CHECK(thrown_parameter(p) == "MctsParams.playouts");
  p = {};
  p.exploration = -0.1;
  CHECK(thrown_parameter(p) == "MctsParams.exploration");
  p = {};
  p.exploration = std::nan("");
  CHECK(thrown_parameter(p) == "MctsParams.exploration");
  p = {};
  p.segment_steps = 0;
  CHECK(thrown_parameter(p) == "MctsParams.segment_steps");
  p = {};
  CHECK(thrown_parameter(p).empty());
  // The constructor validates too.
  MctsParams bad;
  bad.playouts = -5;
  CHECK_THROWS_AS((Mcts<NoInformation>(Glider{}, bad, 1, 0)), soaring::invalid_argument);
}

TEST_CASE("with a zero-wind predictor MCTS flies straight") {
  // In still air any bank costs energy (the sink grows with the bank, docs/dynamics.md),
  // so the best path holds the wings level; from a 30 deg bank it rolls out.
  const Glider glider;
  MctsParams p;
  p.playouts = 2000;
  Mcts<NoInformation> mcts(glider, p, 7, 0);
  const NoInformation none;
  GliderState s = level_flight();
  const int max_level = max_bank_level(glider.params());
  for (int k = 0; k < 10; ++k) {
    const Decision d = mcts.decide(s, none, 0.5 * k, k);
    CHECK(d.move == 0);
    CHECK(d.children == 3);
    CHECK(d.expected_gain < 0.0);  // in still air energy is only lost
  }
  s.bank = 3 * glider.params().bank_step();
  for (int k = 0; k < 3; ++k) {
    const Decision d = mcts.decide(s, none, 0.0, 100 + k);
    CHECK(d.move == -1);
    s.bank = (bank_level(s, glider.params()) + d.move) * glider.params().bank_step();
  }
  CHECK(bank_level(s, glider.params()) == 0);
  // At the limit only two moves are offered.
  s.bank = max_level * glider.params().bank_step();
  const Decision d = mcts.decide(s, none, 0.0, 200);
  CHECK(d.children == 2);
  CHECK(d.move == -1);
}

TEST_CASE("every playout is backed up: root-child visits add up to the playouts") {
  // Sequential UCT and batched playouts (the last batch of 1500 / 64 is
  // partial): the virtual visits of a batch are undone, each playout counts
  // once and creates one node.
  for (const int batch : {1, 8, 64}) {
    CAPTURE(batch);
    const Glider glider;
    MctsParams p;
    p.playouts = 1500;
    p.depth = 8;
    p.batch = batch;
    Mcts<NoInformation, Glider, Uct, HeldWind<>, Batched> mcts(glider, p, 3, 1);
    const Decision d = mcts.decide(level_flight(), NoInformation{}, 0.0, 0);
    CHECK(d.visits[0] + d.visits[1] + d.visits[2] == p.playouts);
    // One new node per playout, plus the unvisited siblings allocated with it.
    const auto nodes = mcts.nodes();
    int visited = 0;
    for (const auto& n : nodes) visited += n.visits > 0 ? 1 : 0;
    CHECK(visited == p.playouts + 1);
    CHECK(nodes[0].visits == p.playouts);
    // An expanded node's visits are its children's plus the one playout
    // that ended there when it was created (none for the root), and the
    // root's value is the visit-weighted mean of its children's.
    bool counts = true;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const auto& n = nodes[i];
      if (n.first_child < 0) continue;
      int sum = 0;
      for (int c = 0; c < n.child_count; ++c) sum += nodes[n.first_child + c].visits;
      counts = counts && sum + (i == 0 ? 0 : 1) == n.visits;
    }
    CHECK(counts);
    double mean = 0.0;
    for (int c = 0; c < d.children; ++c) mean += d.values[c] * d.visits[c];
    CHECK(nodes[0].value == doctest::Approx(mean / p.playouts).epsilon(1e-12));
  }
}

TEST_CASE("batched playouts: the same decisions in the clear cases, reproducible") {
  // Virtual visits change which leaves a batch explores, not what a good
  // path is: in still air the batched planner also rolls out of a 30 deg
  // bank (its root values differ by ~0.025 v_c^2, five times the level
  // flight case's margin, which sampling noise can invert), and towards a
  // thermal it also turns in with a positive predicted gain.
  const Glider glider;
  MctsParams p;
  p.playouts = 2000;
  p.batch = 8;
  using Batch = Batched;
  Mcts<NoInformation, Glider, Uct, HeldWind<>, Batch> still(glider, p, 7, 0);
  const GliderState banked = level_flight(3 * glider.params().bank_step());
  for (int k = 0; k < 5; ++k) CHECK(still.decide(banked, NoInformation{}, 0.5 * k, k).move == -1);
  ThermalParams tp;
  tp.x = 0.0;
  tp.y = 0.0;
  const Thermal thermal(tp);
  const KnownWind<Thermal> known(thermal);
  p.playouts = 4000;
  Mcts<KnownWind<Thermal>, Glider, Uct, HeldWind<>, Batch> a(glider, p, 1, 0), b(glider, p, 1, 0);
  const GliderState s{{0.0, -6.0, 10.0}, {1.0, 0.0, 0.0}, 0.0};
  const Decision da = a.decide(s, known, 0.0, 0);
  CHECK(da.move == 1);
  CHECK(da.expected_gain > 0.0);
  const Decision db = b.decide(s, known, 0.0, 0);
  CHECK(db.values == da.values);
  CHECK(db.visits == da.visits);
}

TEST_CASE("playout schedules: Batched with one in flight builds Sequential's tree") {
  // With batch = 1 a batch's virtual visit is undone before its own backup,
  // so the two schedules make the same calls in the same order: every
  // node's statistics are equal bit for bit (in a thermal, where the values
  // differ from child to child). Sequential refuses a batch it would ignore.
  const Glider glider;
  ThermalParams tp;
  tp.x = 0.0;
  tp.y = 0.0;
  const Thermal thermal(tp);
  const KnownWind<Thermal> known(thermal);
  MctsParams p;
  p.playouts = 1500;
  Mcts<KnownWind<Thermal>> seq(glider, p, 5, 2);
  Mcts<KnownWind<Thermal>, Glider, Uct, HeldWind<>, Batched> one(glider, p, 5, 2);
  const GliderState s{{0.0, -6.0, 10.0}, {1.0, 0.0, 0.0}, 0.0};
  const Decision ds = seq.decide(s, known, 0.0, 3);
  const Decision d1 = one.decide(s, known, 0.0, 3);
  CHECK(ds.values == d1.values);
  CHECK(ds.visits == d1.visits);
  REQUIRE(seq.nodes().size() == one.nodes().size());
  bool same = true;
  for (std::size_t i = 0; i < seq.nodes().size(); ++i)
    same = same && seq.nodes()[i].value == one.nodes()[i].value &&
           seq.nodes()[i].visits == one.nodes()[i].visits;
  CHECK(same);
  p.batch = 8;
  CHECK_THROWS_WITH_AS((Mcts<KnownWind<Thermal>>(glider, p, 5, 2)),
                       doctest::Contains("MctsParams.batch"), invalid_argument);
  p.batch = 65;
  CHECK_THROWS_WITH_AS((Mcts<KnownWind<Thermal>, Glider, Uct, HeldWind<>, Batched>(glider, p, 5, 2)),
                       doctest::Contains("MctsParams.batch"), invalid_argument);
}

TEST_CASE("MCTS decisions are reproducible and keyed by (seed, glider, decision)") {
  const Glider glider;
  MctsParams p;
  p.playouts = 800;
  const UniformWind air(Vec3{0.05, -0.02, 0.01});
  const Uniform known(air);
  Mcts<Uniform> a(glider, p, 11, 4), b(glider, p, 11, 4), c(glider, p, 12, 4);
  const GliderState s = level_flight(glider.params().bank_step());
  const Decision da = a.decide(s, known, 3.0, 6);
  const Decision db = b.decide(s, known, 3.0, 6);
  CHECK(da.move == db.move);
  CHECK(da.visits == db.visits);
  CHECK(da.values == db.values);
  // Another seed draws other random completions: the values differ.
  const Decision dc = c.decide(s, known, 3.0, 6);
  CHECK(dc.values != da.values);
  // Repeating a decision on the same planner gives the same result.
  const Decision da2 = a.decide(s, known, 3.0, 6);
  CHECK(da2.values == da.values);
}

TEST_CASE("one RK4 step per segment matches fine per-stage planning in a uniform wind") {
  // In a uniform wind the held midpoint wind is exact, so the coarse planner
  // differs from the fine one (10 RK4 steps per segment, wind at every stage)
  // by the RK4 error of one 0.5 s step, dominated by the phugoid (period
  // ~4.4 s, h omega ~ 0.7, local error ~ (h omega)^5 / 120 ~ 1.4e-3 of the
  // speed per excited segment), and by UCT sampling slightly different paths
  // once values differ (the random completions have the same keys). The
  // root values (~ -0.55, v_c^2) agree to ~1e-3 (measured <= 2.4e-3 here);
  // bound 5e-3 (1% of the value); the chosen moves must agree.
  const Glider glider;
  const UniformWind air(Vec3{0.1, 0.05, 0.02});
  const Uniform known(air);
  MctsParams coarse;
  coarse.playouts = 3000;
  MctsParams fine = coarse;
  fine.segment_steps = glider.params().steps_per_decision();
  Mcts<Uniform> mc(glider, coarse, 5, 0);
  Mcts<Uniform, Glider, Uct, PerStage> mf(glider, fine, 5, 0);
  for (int level : {-4, -1, 0, 2, 4}) {
    const GliderState s = level_flight(level * glider.params().bank_step());
    const Decision dc = mc.decide(s, known, 0.0, 1);
    const Decision df = mf.decide(s, known, 0.0, 1);
    CHECK(dc.move == df.move);
    for (int c = 0; c < dc.children; ++c)
      CHECK(std::abs(dc.values[c] - df.values[c]) < 5e-3);
  }
}

TEST_CASE("a full-information planner steers into a thermal") {
  // A glider 60 m from the axis of a 3 m/s, R = 40 m thermal, heading past
  // it: with the field known, the best 10 s path turns towards the core,
  // and its predicted energy gain is positive (the updraft there exceeds
  // any sink, 0.99 m/s at 40 deg), while straight flight gains nothing.
  ThermalParams tp;
  tp.x = 0.0;
  tp.y = 0.0;
  const Thermal thermal(tp);
  const KnownWind<Thermal> known(thermal);
  const Glider glider;
  MctsParams p;
  p.playouts = 4000;
  Mcts<KnownWind<Thermal>> mcts(glider, p, 1, 0);
  // At (0, -6 l_c) heading +x: the thermal is to the left (positive bank).
  GliderState s{{0.0, -6.0, 10.0}, {1.0, 0.0, 0.0}, 0.0};
  const Decision d = mcts.decide(s, known, 0.0, 0);
  CHECK(d.move == 1);
  CHECK(d.expected_gain > 0.0);
  CHECK(d.values[0] < d.values[2]);  // turning away is worse than turning in
}

TEST_CASE("subtree reuse keeps the chosen child's statistics") {
  const Glider glider;
  MctsParams p;
  p.playouts = 1000;
  p.reuse_subtree = true;
  Mcts<NoInformation> mcts(glider, p, 2, 0);
  GliderState s = level_flight();
  const Decision d1 = mcts.decide(s, NoInformation{}, 0.0, 0);
  const int carried = d1.visits[1];  // move 0 (the middle child) is chosen
  REQUIRE(d1.move == 0);
  s.position += s.velocity * 0.5;
  const Decision d2 = mcts.decide(s, NoInformation{}, 0.5, 1);
  CHECK(d2.move == 0);
  // The root now holds the chosen child's old playouts plus the new ones.
  CHECK(mcts.nodes()[0].visits == carried + p.playouts);
  // Without reuse the root holds only this decision's playouts.
  MctsParams q = p;
  q.reuse_subtree = false;
  Mcts<NoInformation> fresh(glider, q, 2, 0);
  (void)fresh.decide(s, NoInformation{}, 0.0, 0);
  (void)fresh.decide(s, NoInformation{}, 0.5, 1);
  CHECK(fresh.nodes()[0].visits == p.playouts);
}

TEST_CASE("evaluate scores a given path as a playout would") {
  // From the steady straight glide in still air (an equilibrium of the
  // equations, so RK4 keeps it to rounding), 20 segments without moves lose
  // exactly sink * time of energy: V sin(gamma) * 10 s = 0.6645 m/s * 10 s,
  // i.e. 0.06645 v_c * 10 t_c (rounding of 20 steps: 1e-13).
  const Glider glider;
  const double gamma = std::atan(1.0 / 15.0);
  const double speed = std::sqrt(std::cos(gamma));
  const GliderState s{{0.0, 0.0, 5.0}, {speed * std::cos(gamma), 0.0, -speed * std::sin(gamma)}, 0.0};
  Mcts<NoInformation> mcts(glider, MctsParams{}, 1, 0);
  const std::vector<int> straight(20, 0);
  CHECK(mcts.evaluate(s, NoInformation{}, 0.0, straight) ==
        doctest::Approx(-10.0 * speed * std::sin(gamma)).epsilon(1e-12));
  // Banking costs energy in still air.
  std::vector<int> turn(20, 0);
  turn[0] = 1;
  turn[1] = 1;
  CHECK(mcts.evaluate(s, NoInformation{}, 0.0, turn) <
        mcts.evaluate(s, NoInformation{}, 0.0, straight));
  // Bad paths: too long, a move beyond the limit.
  CHECK_THROWS_AS((void)mcts.evaluate(s, NoInformation{}, 0.0, std::vector<int>(21, 0)),
                  soaring::invalid_argument);
  CHECK_THROWS_AS((void)mcts.evaluate(s, NoInformation{}, 0.0, std::vector<int>(5, 1)),
                  soaring::invalid_argument);
  CHECK_THROWS_AS((void)mcts.evaluate(s, NoInformation{}, 0.0, std::vector<int>{2}),
                  soaring::invalid_argument);
}

TEST_CASE("MCTS against exhaustive search of every path at depth 4 and 5") {
  // Oracle: all 3^d paths (fewer where the 40 deg limit prunes them) scored
  // by evaluate(), the planner's own integration. With the tree as deep as
  // the paths, every playout's score is the score of one of these paths
  // (its tree part and random completion together make d allowed moves), so
  //  - each root child's value, a running mean of such scores, lies within
  //    [worst, best] of the paths starting with its move (exact up to the
  //    rounding of the running mean, ~1e-16 relative: bound 1e-12);
  //  - with 20000 playouts the best-mean move is the first move of the best
  //    path. Starts where that is clear-cut (the margin: the best score
  //    with that first move minus the best with any other, measured):
  //      uniform wind, 30 deg bank: roll out (-1); depth 4: margin 8.1e-3
  //        of a spread of 3.5e-2 (v_c^2), depth 5: 1.05e-2 of 6.4e-2;
  //      uniform wind, level: hold (0); depth 4: 1.0e-3 of 8.8e-3,
  //        depth 5: 1.1e-3 of 2.3e-2;
  //      30 m from a 3 m/s thermal's axis, heading past it: turn in (+1);
  //        depth 4: 7.9e-3 of 4.1e-2, depth 5: 1.5e-2 of 8.4e-2.
  //    The root values separate by more than the margins (UCT's mean over a
  //    subtree rewards subtrees of good paths): 2.2e-3 to 1.1e-2 measured.
  const Glider glider;
  const double step = glider.params().bank_step();
  const UniformWind air(Vec3{0.1, 0.05, 0.02});
  const Uniform uniform(air);
  ThermalParams tp;  // 3 m/s, R = 40 m, axis at the origin
  const Thermal thermal(tp);
  const KnownWind<Thermal> known(thermal);
  struct Case {
    std::string name;
    bool in_thermal;
    GliderState start;
    int expected;  // the exhaustive best path's first move, checked below too
  };
  const std::vector<Case> cases = {
      {"uniform wind, 30 deg bank", false, {{5.0, 5.0, 10.0}, {1.0, 0.0, 0.0}, 3 * step}, -1},
      {"uniform wind, level", false, {{5.0, 5.0, 10.0}, {1.0, 0.0, 0.0}, 0.0}, 0},
      {"thermal 30 m to the left", true, {{0.0, -3.0, 10.0}, {1.0, 0.0, 0.0}, 0.0}, 1},
  };
  for (const int depth : {4, 5}) {
    for (const Case& c : cases) {
      CAPTURE(depth);
      CAPTURE(c.name);
      MctsParams p;
      p.depth = depth;
      p.playouts = 20000;
      const auto check = [&](auto& planner, const auto& predictor) {
        const Exhaustive e = exhaustive(planner, predictor, c.start, 0.0);
        const int best_move = e.paths[e.best_path][0];
        CHECK(best_move == c.expected);
        double runner_up = -std::numeric_limits<double>::infinity();
        for (std::size_t m = 0; m < 3; ++m)
          if (static_cast<int>(m) - 1 != best_move) runner_up = std::max(runner_up, e.best[m]);
        MESSAGE(c.name << ", depth " << depth << ": " << e.paths.size() << " paths, margin "
                       << e.top() - runner_up << " of a spread " << e.top() - e.bottom());
        const Decision d = planner.decide(c.start, predictor, 0.0, 0);
        CHECK(d.move == best_move);
        int visits = 0;
        for (int k = 0; k < d.children; ++k) {
          const auto m = static_cast<std::size_t>(d.moves[k] + 1);
          CHECK(d.values[k] <= e.best[m] + 1e-12);
          CHECK(d.values[k] >= e.worst[m] - 1e-12);
          visits += d.visits[k];
        }
        CHECK(visits == p.playouts);
        CHECK(d.expected_gain <= e.top() + 1e-12);
      };
      if (c.in_thermal) {
        Mcts<KnownWind<Thermal>> planner(glider, p, 1, 0);
        check(planner, known);
      } else {
        Mcts<Uniform> planner(glider, p, 1, 0);
        check(planner, uniform);
      }
    }
  }
}

TEST_CASE("MCTS's expected gain approaches the exhaustive best path's score as playouts grow") {
  // Best-mean choice: the expected gain is the chosen child's mean, at most
  // the best path's score (a mean of path scores, previous test). As the
  // playouts grow, UCT visits the best paths more and the gap shrinks.
  // At the default C = 0.5 the bonus 2 C sqrt(2 ln N / n) (~0.05 v_c^2 at
  // N = 20000) exceeds the whole spread of the depth-4 scores (0.01-0.04),
  // so the search stays nearly uniform and the gap shrinks slowly; the
  // clearest case, the 30 deg bank in a uniform wind, still shrinks at every
  // step (measured 5.41e-3, 5.31e-3, 5.05e-3 at 1000, 4000, 20000 playouts,
  // while other seeds move the gap by < 1e-5). At C = 0.1, on the scale of
  // the spread, the gap shrinks faster: measured 4.85e-3, 4.25e-3, 3.11e-3
  // (bank) and 2.39e-3, 2.24e-3, 1.92e-3 (thermal); the steps (>= 1.5e-4)
  // are 10x the seed-to-seed change. Asserted: strictly decreasing, each
  // step at least 5e-5 at C = 0.1, and 20000 playouts closing at least 10%
  // of the gap at 1000.
  const Glider glider;
  const double step = glider.params().bank_step();
  const UniformWind air(Vec3{0.1, 0.05, 0.02});
  const Uniform uniform(air);
  const Thermal thermal{ThermalParams{}};
  const KnownWind<Thermal> known(thermal);
  const GliderState banked = level_flight(3 * step);
  const GliderState near_thermal{{0.0, -3.0, 10.0}, {1.0, 0.0, 0.0}, 0.0};
  const auto gaps = [&](const auto& predictor, const GliderState& s, double c) {
    using P = std::remove_cvref_t<decltype(predictor)>;
    MctsParams p;
    p.depth = 4;
    p.exploration = c;
    Mcts<P> oracle(glider, p, 1, 0);
    const double top = exhaustive(oracle, predictor, s, 0.0).top();
    std::vector<double> out;
    for (const int n : {1000, 4000, 20000}) {
      p.playouts = n;
      Mcts<P> planner(glider, p, 1, 0);
      out.push_back(top - planner.decide(s, predictor, 0.0, 0).expected_gain);
    }
    return out;
  };
  const auto default_bank = gaps(uniform, banked, 0.5);
  CAPTURE(default_bank[0]);
  CAPTURE(default_bank[1]);
  CAPTURE(default_bank[2]);
  CHECK(default_bank[2] >= -1e-12);
  CHECK(default_bank[1] < default_bank[0]);
  CHECK(default_bank[2] < default_bank[1]);
  for (const bool in_thermal : {false, true}) {
    CAPTURE(in_thermal);
    const std::vector<double> g =
        in_thermal ? gaps(known, near_thermal, 0.1) : gaps(uniform, banked, 0.1);
    CAPTURE(g[0]);
    CAPTURE(g[1]);
    CAPTURE(g[2]);
    CHECK(g[2] >= -1e-12);
    CHECK(g[0] - g[1] > 5e-5);
    CHECK(g[1] - g[2] > 5e-5);
    CHECK(g[2] < 0.9 * g[0]);
  }
}

TEST_CASE("the best path's planned gain is the gain flown along it") {
  // The exhaustive best depth-4 path (previous tests) flown by a Flight
  // with a scripted pilot: RK4 steps of dt = 0.05 s in the exact wind at
  // every stage, energy from the recorded rows. The fine reference planner
  // (segment_steps = 10 = 0.5 s / dt, PerStage segments) integrates
  // exactly so in a steady field: the same RK4 steps, the same stage winds,
  // so it must agree to rounding (the Flight batches the stages of its
  // gliders; the recorded energies are in metres: bound 1e-12 v_c^2,
  // measured <= 3e-15). The default coarse planner (one RK4 step of 0.5 s,
  // the wind held at the segment's midpoint) differs by its integration
  // error: in the uniform wind only RK4's error of the 0.5 s step (the
  // phugoid's h omega ~ 0.7: ~1e-4 v_c^2 per segment in energy, cf. the
  // coarse-vs-fine test above), in the thermal also the held updraft (it
  // changes by up to ~5% across a 5 m segment 30 m from the axis). Measured
  // |coarse - flown| 3.9e-5 (uniform) and 9.4e-4 (thermal) of gains -0.087
  // and 0.174 (fine - flown: 0 and 7e-16); bounds 1e-4 and 3e-3 (2.5-3x the
  // measured, below the 7.9e-3 and 8.1e-3 margins of the exhaustive test, so
  // the held wind cannot reorder its clear-cut first moves).
  const Glider glider;
  const double step = glider.params().bank_step();
  const UniformWind air(Vec3{0.1, 0.05, 0.02});
  const Uniform uniform(air);
  const Thermal thermal{ThermalParams{}};
  const KnownWind<Thermal> known(thermal);
  MctsParams coarse;
  coarse.depth = 4;
  MctsParams fine = coarse;
  fine.segment_steps = glider.params().steps_per_decision();
  REQUIRE(fine.segment_steps == 10);
  const auto run = [&](const auto& field, const auto& predictor, const GliderState& s,
                       double bound) {
    using P = std::remove_cvref_t<decltype(predictor)>;
    Mcts<P> mc(glider, coarse, 1, 0);
    Mcts<P, Glider, Uct, PerStage> mf(glider, fine, 1, 0);
    const Exhaustive e = exhaustive(mc, predictor, s, 0.0);
    const std::vector<int>& best = e.paths[e.best_path];
    const double flown = flown_gain(field, glider, s, best);
    const double planned_fine = mf.evaluate(s, predictor, 0.0, best);
    const double planned_coarse = e.top();
    MESSAGE("flown " << flown << ", fine - flown " << planned_fine - flown << ", coarse - flown "
                     << planned_coarse - flown);
    CHECK(std::abs(planned_fine - flown) < 1e-12);
    CHECK(std::abs(planned_coarse - flown) < bound);
    // And the same for every path: the fine planner is the flight.
    double worst = 0.0;
    for (const auto& path : e.paths)
      worst = std::max(worst,
                       std::abs(mf.evaluate(s, predictor, 0.0, path) - flown_gain(field, glider, s, path)));
    CHECK(worst < 1e-12);
  };
  SUBCASE("uniform wind, 30 deg bank") {
    run(air, uniform, level_flight(3 * step), 1e-4);
  }
  SUBCASE("thermal 30 m to the left") {
    run(thermal, known, GliderState{{0.0, -3.0, 10.0}, {1.0, 0.0, 0.0}, 0.0}, 3e-3);
  }
}
