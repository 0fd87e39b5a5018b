// The planner: Mcts (UCT over bank moves, docs/planning.md), its parameters and its
// planning integration.

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "soaring/plan/mcts.hpp"
#include "soaring/predict/known_wind.hpp"
#include "soaring/predict/no_information.hpp"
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

GliderState level_flight(double bank = 0.0) {
  return GliderState{{5.0, 5.0, 10.0}, {1.0, 0.0, 0.0}, bank};
}

// The uniform wind as a predictor (steady and known).
using Uniform = KnownWind<UniformWind>;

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
    const MctsDecision d = mcts.decide(s, none, 0.5 * k, k);
    CHECK(d.move == 0);
    CHECK(d.children == 3);
    CHECK(d.expected_gain < 0.0);  // in still air energy is only lost
  }
  s.bank = 3 * glider.params().bank_step();
  for (int k = 0; k < 3; ++k) {
    const MctsDecision d = mcts.decide(s, none, 0.0, 100 + k);
    CHECK(d.move == -1);
    s.bank = (bank_level(s, glider.params()) + d.move) * glider.params().bank_step();
  }
  CHECK(bank_level(s, glider.params()) == 0);
  // At the limit only two moves are offered.
  s.bank = max_level * glider.params().bank_step();
  const MctsDecision d = mcts.decide(s, none, 0.0, 200);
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
    Mcts<NoInformation> mcts(glider, p, 3, 1);
    const MctsDecision d = mcts.decide(level_flight(), NoInformation{}, 0.0, 0);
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
  Mcts<NoInformation> still(glider, p, 7, 0);
  const GliderState banked = level_flight(3 * glider.params().bank_step());
  for (int k = 0; k < 5; ++k) CHECK(still.decide(banked, NoInformation{}, 0.5 * k, k).move == -1);
  ThermalParams tp;
  tp.x = 0.0;
  tp.y = 0.0;
  const Thermal thermal(tp);
  const KnownWind<Thermal> known(thermal);
  p.playouts = 4000;
  Mcts<KnownWind<Thermal>> a(glider, p, 1, 0), b(glider, p, 1, 0);
  const GliderState s{{0.0, -6.0, 10.0}, {1.0, 0.0, 0.0}, 0.0};
  const MctsDecision da = a.decide(s, known, 0.0, 0);
  CHECK(da.move == 1);
  CHECK(da.expected_gain > 0.0);
  const MctsDecision db = b.decide(s, known, 0.0, 0);
  CHECK(db.values == da.values);
  CHECK(db.visits == da.visits);
}

TEST_CASE("MCTS decisions are reproducible and keyed by (seed, glider, decision)") {
  const Glider glider;
  MctsParams p;
  p.playouts = 800;
  const UniformWind air(Vec3{0.05, -0.02, 0.01});
  const Uniform known(air);
  Mcts<Uniform> a(glider, p, 11, 4), b(glider, p, 11, 4), c(glider, p, 12, 4);
  const GliderState s = level_flight(glider.params().bank_step());
  const MctsDecision da = a.decide(s, known, 3.0, 6);
  const MctsDecision db = b.decide(s, known, 3.0, 6);
  CHECK(da.move == db.move);
  CHECK(da.visits == db.visits);
  CHECK(da.values == db.values);
  // Another seed draws other random completions: the values differ.
  const MctsDecision dc = c.decide(s, known, 3.0, 6);
  CHECK(dc.values != da.values);
  // Repeating a decision on the same planner gives the same result.
  const MctsDecision da2 = a.decide(s, known, 3.0, 6);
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
  fine.wind_sampling = WindSampling::per_stage;
  Mcts<Uniform> mc(glider, coarse, 5, 0), mf(glider, fine, 5, 0);
  for (int level : {-4, -1, 0, 2, 4}) {
    const GliderState s = level_flight(level * glider.params().bank_step());
    const MctsDecision dc = mc.decide(s, known, 0.0, 1);
    const MctsDecision df = mf.decide(s, known, 0.0, 1);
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
  const MctsDecision d = mcts.decide(s, known, 0.0, 0);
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
  const MctsDecision d1 = mcts.decide(s, NoInformation{}, 0.0, 0);
  const int carried = d1.visits[1];  // move 0 (the middle child) is chosen
  REQUIRE(d1.move == 0);
  s.position += s.velocity * 0.5;
  const MctsDecision d2 = mcts.decide(s, NoInformation{}, 0.5, 1);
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
