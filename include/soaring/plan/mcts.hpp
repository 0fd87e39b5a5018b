#pragma once
// Monte Carlo tree search over bank moves (SPEC section 6).
//
// The tree's edges are the bank moves (-1, 0, +1 steps; at the limit only
// the moves that stay inside), each node one planned segment of one decision
// interval. A playout descends from the root by UCT,
//   U(A, a) = V(A + a) + 2 C sqrt(2 ln(sum_b N(A, b)) / N(A, a)),
// creates one new node (children are tried in the order -1, 0, +1 before UCT
// chooses among them), completes the path to depth d with uniformly random
// allowed moves, and is scored by the predicted energy gain
// eps(end) - eps(start) with eps = V^2 / 2 + z. The score is backed up as a
// running mean into every node on the path. The move taken is the root child
// with the highest mean (MctsChoice::best_mean, SPEC 6) or the most visits.
//
// Planning integration (MctsParams::segment_steps, wind_sampling): by default
// a segment is one RK4 step of the whole decision interval, with the
// predicted wind held at its value at the segment's midpoint time and the
// straight-line midpoint position x + u dt / 2 (docs/planning.md measures
// this against fine per-stage integration). When the predictor offers
// fixed-time slices (`p.at_time(t).predict(x)`, as GaussianProcess and
// FullInformation do), the d midpoint times of a decision get one slice each,
// built once per decision.
//
// Storage: nodes live in one vector reused across decisions (no allocation
// per playout once it has grown to the tree size); each node caches its end
// state and end energy, so a playout integrates only the segments below the
// tree. Random moves are keyed by (seed, glider, decision, playout): the
// same decision on any thread count, and independent of which thread runs
// which glider.
//
// Subtree reuse (MctsParams::reuse_subtree): after a decision, the chosen
// child's subtree becomes the next tree. Its visit counts and values are
// kept as prior statistics; its cached states are recomputed when first
// traversed (the glider's true state and the predictor have changed).
// Reuse needs one Mcts per glider; without it, one per thread suffices.

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/random.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/plan/random_policy.hpp"
#include "soaring/predict/concepts.hpp"

namespace soaring {

// The dynamics a planner integrates: Glider, or anything with its shape.
template <class D>
concept Dynamics = requires(const D d, const Vec3& u, const Vec3& w, double bank,
                            const GliderState& s, double t, double h) {
  { d.params() } -> std::convertible_to<const GliderParams&>;
  { d.acceleration(u, w, bank) } -> std::same_as<Vec3>;
  { D::energy(s, w) } -> std::convertible_to<double>;
  { d.step(s, t, h, [](const Vec3&, double) { return Vec3{}; }) } -> std::same_as<GliderState>;
};

// Predictors with a fixed-time fast path: p.at_time(t) -> slice, slice.predict(x).
template <class P>
concept SlicedPredictor = Predictor<P> && requires(const P& p, double t, const Vec3& x) {
  { p.at_time(t).predict(x) } -> std::same_as<Vec3>;
};

enum class MctsChoice { best_mean, most_visited };
enum class WindSampling {
  segment_midpoint,  // one predicted wind per segment, held (fast; the default)
  per_stage          // the predictor at every RK4 stage (reference)
};

struct MctsParams {
  int depth = 20;             // decisions per planned path (10 s at 0.5 s)
  int playouts = 10000;       // per decision
  double exploration = 0.5;   // C of the UCT bonus, >= 0
  MctsChoice choice = MctsChoice::best_mean;
  bool reuse_subtree = false;
  int segment_steps = 1;      // RK4 steps per planned segment
  WindSampling wind_sampling = WindSampling::segment_midpoint;

  static MctsParams paper() { return {}; }
  // The authors' code: depth 12 (at 1 s decisions), 1000 playouts.
  static MctsParams reference() {
    MctsParams p;
    p.depth = 12;
    p.playouts = 1000;
    return p;
  }

  void validate() const {
    detail::require(depth >= 1 && depth <= 200, "MctsParams.depth", depth,
                    "an integer in [1, 200]");
    detail::require(playouts >= 1, "MctsParams.playouts", playouts, "an integer >= 1");
    detail::require(std::isfinite(exploration) && exploration >= 0.0, "MctsParams.exploration",
                    exploration, "a finite number >= 0");
    detail::require(segment_steps >= 1 && segment_steps <= 1000, "MctsParams.segment_steps",
                    segment_steps, "an integer in [1, 1000]");
  }
};

// One tree node: the segment flown with bank `level` after the parent's
// segment. States are non-dimensional.
struct MctsNode {
  Vec3 position;              // at the end of the segment
  Vec3 velocity;
  double end_energy = 0.0;    // eps at the end (with the segment's wind)
  double value = 0.0;         // running mean of the scores of playouts through it
  int visits = 0;
  int parent = -1;
  int first_child = -1;       // children are contiguous; -1: not expanded
  std::int8_t child_count = 0;
  std::int8_t level = 0;      // bank level (steps) held during the segment
  std::int8_t move = 0;       // the move from the parent (-1, 0, +1)
  std::uint8_t depth = 0;     // 0 for the root
  std::uint32_t stamp = 0;    // decision whose state is cached
};

struct MctsDecision {
  int move = 0;               // the move taken (-1, 0, +1 bank steps)
  double expected_gain = 0.0; // mean predicted energy gain of that move (v_c^2)
  int children = 0;           // root children (allowed moves)
  std::array<int, 3> moves{};
  std::array<int, 3> visits{};
  std::array<double, 3> values{};
  int nodes = 0;              // tree size after the decision
};

template <class P, class D = Glider>
class Mcts {
  static_assert(Predictor<P>,
                "Mcts<P, D>: P must model soaring::Predictor (observe, predict, variance)");
  static_assert(Dynamics<D>,
                "Mcts<P, D>: D must model soaring::Dynamics (params, acceleration, energy, step)");

 public:
  Mcts(const D& dynamics, const MctsParams& params, std::uint64_t seed, std::uint64_t glider)
      : dynamics_(dynamics),
        params_((params.validate(), params)),
        rng_(seed, RngDomain::planner),
        glider_(glider) {
    const GliderParams& gp = dynamics_.params();
    interval_ = gp.scales.time_to_nd(gp.decision_interval);
    max_level_ = max_bank_level(gp);
    const auto table = static_cast<std::size_t>(params_.playouts) + 2;
    log_table_.resize(table);
    inv_sqrt_table_.resize(table);
    log_table_[0] = 0.0;
    inv_sqrt_table_[0] = 0.0;  // never used: unvisited children are tried first
    for (std::size_t n = 1; n < table; ++n) {
      log_table_[n] = std::sqrt(2.0 * std::log(static_cast<double>(n)));
      inv_sqrt_table_[n] = 1.0 / std::sqrt(static_cast<double>(n));
    }
    for (int l = -max_level_; l <= max_level_; ++l) {
      const double b = l * gp.bank_step();
      trig_.push_back({std::cos(b), std::sin(b)});
    }
  }

  [[nodiscard]] const MctsParams& params() const noexcept { return params_; }
  [[nodiscard]] const D& dynamics() const noexcept { return dynamics_; }

  // Plans from state s at time t (non-dimensional) with the predictor's wind
  // and returns the move. `decision` numbers the decisions of this glider (it
  // keys the random moves).
  MctsDecision decide(const GliderState& s, const P& predictor, double t,
                      std::uint64_t decision) {
    Glider::validate(s);
    detail::require(std::isfinite(t), "Mcts::decide t", t, "a finite time");
    ++stamp_;
    t0_ = t;
    predictor_ = &predictor;
    prepare_slices(predictor, t);

    const int level0 = bank_level(s, dynamics_.params());
    detail::require(std::abs(level0) <= max_level_, "Mcts::decide state bank", s.bank,
                    "|bank| <= GliderParams.bank_limit_deg");
    start_energy_ = D::energy(s, wind_at(t, s.position));
    if (params_.reuse_subtree && chosen_ >= 0) reroot();
    if (!params_.reuse_subtree || nodes_.empty() || nodes_[0].level != level0) {
      nodes_.clear();
      nodes_.emplace_back();
    }
    MctsNode& root = nodes_[0];
    root.position = s.position;
    root.velocity = s.velocity;
    root.end_energy = start_energy_;
    root.level = static_cast<std::int8_t>(level0);
    root.stamp = stamp_;
    root.parent = -1;
    root.depth = 0;

    for (int p = 0; p < params_.playouts; ++p) playout(decision, static_cast<std::uint64_t>(p));

    MctsDecision out;
    const MctsNode& r = nodes_[0];
    int best = -1;
    for (int c = 0; c < r.child_count; ++c) {
      const MctsNode& n = nodes_[r.first_child + c];
      out.moves[c] = n.move;
      out.visits[c] = n.visits;
      out.values[c] = n.value;
      if (n.visits == 0) continue;
      if (best < 0) {
        best = c;
        continue;
      }
      const MctsNode& b = nodes_[r.first_child + best];
      const bool better = params_.choice == MctsChoice::best_mean
                              ? n.value > b.value
                              : (n.visits > b.visits || (n.visits == b.visits && n.value > b.value));
      if (better) best = c;
    }
    out.children = r.child_count;
    out.nodes = static_cast<int>(nodes_.size());
    if (best < 0) best = 0;  // unreachable with playouts >= 1
    out.move = out.moves[best];
    out.expected_gain = out.values[best];
    chosen_ = r.first_child + best;
    return out;
  }

  // The predicted energy gain eps(end) - eps(start) (v_c^2) of flying the
  // given moves from s at time t, with this planner's integration: the score
  // a playout along that path gets. moves.size() <= depth; each move must
  // stay inside the bank limit.
  [[nodiscard]] double evaluate(const GliderState& s, const P& predictor, double t,
                                std::span<const int> moves) {
    Glider::validate(s);
    detail::require(moves.size() <= static_cast<std::size_t>(params_.depth),
                    "Mcts::evaluate moves.size()", static_cast<double>(moves.size()),
                    "<= MctsParams.depth");
    t0_ = t;
    predictor_ = &predictor;
    prepare_slices(predictor, t);
    const double start = D::energy(s, wind_at(t, s.position));
    int level = bank_level(s, dynamics_.params());
    Vec3 r = s.position, u = s.velocity;
    double end = start;
    for (std::size_t k = 0; k < moves.size(); ++k) {
      level += moves[k];
      detail::require(std::abs(moves[k]) <= 1 && std::abs(level) <= max_level_,
                      "Mcts::evaluate move", moves[k],
                      "-1, 0 or +1, staying inside the bank limit");
      end = fly_segment(static_cast<int>(k), level, r, u);
    }
    return end - start;
  }

  // The tree of the last decision (node 0 the root), e.g. to draw the paths
  // considered. Positions are non-dimensional.
  [[nodiscard]] std::span<const MctsNode> nodes() const noexcept { return nodes_; }
  // Predicted energy of the start state (v_c^2), as used in the scores.
  [[nodiscard]] double start_energy() const noexcept { return start_energy_; }

 private:
  struct Trig {
    double cos, sin;
  };
  template <class Q, bool = SlicedPredictor<Q>>
  struct slice_of {
    using type = int;  // unused
  };
  template <class Q>
  struct slice_of<Q, true> {
    using type = std::remove_cvref_t<decltype(std::declval<const Q&>().at_time(0.0))>;
  };
  using Slice = typename slice_of<P>::type;
  // Predictors whose slices can share per-lag tables (GaussianProcess::LagCache).
  template <class Q>
  struct cache_of {
    using type = int;  // unused
  };
  template <class Q>
    requires requires { typename Q::LagCache; }
  struct cache_of<Q> {
    using type = typename Q::LagCache;
  };
  using Cache = typename cache_of<P>::type;
  // Lags kept across decisions: 69 recur at M = 50 on the 0.5 s grid; the cap
  // only bounds memory when sample times are irregular (4 KB per lag).
  static constexpr std::size_t max_cached_lags = 2048;

  void prepare_slices(const P& predictor, double t) {
    if constexpr (SlicedPredictor<P>) {
      if (params_.wind_sampling != WindSampling::segment_midpoint) return;
      const auto d = static_cast<std::size_t>(params_.depth);
      if (slices_.size() < d) slices_.resize(d);
      if constexpr (requires { cache_.size(); })
        if (cache_.size() > max_cached_lags) cache_.clear();  // (re)built below
      for (std::size_t k = 0; k < d; ++k) {
        const double tk = t + (static_cast<double>(k) + 0.5) * interval_;
        if constexpr (requires(Slice& sl) { predictor.at_time(tk, sl, cache_); })
          predictor.at_time(tk, slices_[k], cache_);
        else if constexpr (requires(Slice& sl) { predictor.at_time(tk, sl); })
          predictor.at_time(tk, slices_[k]);
        else
          slices_[k] = predictor.at_time(tk);
      }
    }
  }

  [[nodiscard]] Vec3 wind_at(double t, const Vec3& x) const { return predictor_->predict(t, x); }

  // Predicted wind held over segment k (0-based depth of the segment).
  [[nodiscard]] Vec3 segment_wind(int k, const Vec3& mid) const {
    if constexpr (SlicedPredictor<P>)
      return slices_[static_cast<std::size_t>(k)].predict(mid);
    else
      return predictor_->predict(t0_ + (k + 0.5) * interval_, mid);
  }

  [[nodiscard]] Vec3 accel(const Vec3& u, const Vec3& w, int level) const noexcept {
    if constexpr (requires { dynamics_.acceleration(u, w, 0.0, 0.0); }) {
      const Trig& tr = trig_[static_cast<std::size_t>(level + max_level_)];
      return dynamics_.acceleration(u, w, tr.cos, tr.sin);
    } else {
      return dynamics_.acceleration(u, w, level * dynamics_.params().bank_step());
    }
  }

  // Integrates segment k (from time t0 + k interval) with bank `level`:
  // (r, u) in, end state out; returns the end energy.
  double fly_segment(int k, int level, Vec3& r, Vec3& u) const {
    const int steps = params_.segment_steps;
    const double h = interval_ / steps;
    if (params_.wind_sampling == WindSampling::segment_midpoint) {
      const Vec3 w = segment_wind(k, r + u * (0.5 * interval_));
      for (int i = 0; i < steps; ++i) {
        // RK4 with the wind held: the right-hand side depends on u only.
        const Vec3 k1 = accel(u, w, level);
        const Vec3 k2 = accel(u + k1 * (0.5 * h), w, level);
        const Vec3 k3 = accel(u + k2 * (0.5 * h), w, level);
        const Vec3 k4 = accel(u + k3 * h, w, level);
        r += u * h + (k1 + k2 + k3) * (h * h / 6.0);
        u += (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (h / 6.0);
      }
      return 0.5 * norm_squared(u - w) + r.z;
    }
    GliderState s{r, u, level * dynamics_.params().bank_step()};
    double t = t0_ + k * interval_;
    const auto wind = [this](const Vec3& x, double tt) { return predictor_->predict(tt, x); };
    for (int i = 0; i < steps; ++i, t += h) s = dynamics_.step(s, t, h, wind);
    r = s.position;
    u = s.velocity;
    return D::energy(s, predictor_->predict(t0_ + (k + 1) * interval_, r));
  }

  // (Re)computes a node's cached end state from its parent's.
  void refresh(int index) {
    MctsNode& n = nodes_[index];
    const MctsNode& parent = nodes_[n.parent];
    Vec3 r = parent.position, u = parent.velocity;
    n.end_energy = fly_segment(parent.depth, n.level, r, u);
    n.position = r;
    n.velocity = u;
    n.stamp = stamp_;
  }

  void expand(int index) {
    const int level = nodes_[index].level;
    const Moves moves = allowed_moves(level, max_level_);
    const int first = static_cast<int>(nodes_.size());
    const auto depth = static_cast<std::uint8_t>(nodes_[index].depth + 1);
    for (int c = 0; c < moves.count; ++c) {
      MctsNode child;
      child.parent = index;
      child.move = static_cast<std::int8_t>(moves.move[c]);
      child.level = static_cast<std::int8_t>(level + moves.move[c]);
      child.depth = depth;
      nodes_.push_back(child);
    }
    nodes_[index].first_child = first;
    nodes_[index].child_count = static_cast<std::int8_t>(moves.count);
  }

  // Makes the previously chosen child's subtree the tree (reuse_subtree).
  void reroot() {
    // Breadth-first copy of the chosen subtree into a fresh arena.
    scratch_.clear();
    scratch_.push_back(nodes_[chosen_]);
    scratch_[0].parent = -1;
    for (std::size_t i = 0; i < scratch_.size(); ++i) {
      const int old_first = scratch_[i].first_child;
      if (old_first < 0) continue;
      const int count = scratch_[i].child_count;
      scratch_[i].first_child = static_cast<int>(scratch_.size());
      for (int c = 0; c < count; ++c) {
        MctsNode n = nodes_[old_first + c];
        n.parent = static_cast<int>(i);
        n.depth = static_cast<std::uint8_t>(scratch_[i].depth + 1);
        scratch_.push_back(n);
      }
    }
    // Depths relative to the new root.
    const int base = scratch_[0].depth;
    for (auto& n : scratch_) n.depth = static_cast<std::uint8_t>(n.depth - base);
    scratch_[0].depth = 0;
    std::swap(nodes_, scratch_);
    chosen_ = -1;
  }


  // UCT child of node `index` (all children visited at least once).
  [[nodiscard]] int select(int index) const noexcept {
    const MctsNode& n = nodes_[index];
    int total = 0;
    for (int c = 0; c < n.child_count; ++c) total += nodes_[n.first_child + c].visits;
    const double bonus = 2.0 * params_.exploration * sqrt_2log(total);
    int best = n.first_child;
    double best_u = -std::numeric_limits<double>::infinity();
    for (int c = 0; c < n.child_count; ++c) {
      const MctsNode& ch = nodes_[n.first_child + c];
      const double u = ch.value + bonus * inv_sqrt(ch.visits);
      if (u > best_u) {
        best_u = u;
        best = n.first_child + c;
      }
    }
    return best;
  }

  // sqrt(2 ln n) and 1 / sqrt(n), tabulated for n <= playouts (the counts
  // of one decision; reused subtrees may exceed it and compute directly).
  [[nodiscard]] double sqrt_2log(int n) const noexcept {
    return static_cast<std::size_t>(n) < log_table_.size()
               ? log_table_[static_cast<std::size_t>(n)]
               : std::sqrt(2.0 * std::log(static_cast<double>(n)));
  }
  [[nodiscard]] double inv_sqrt(int n) const noexcept {
    return static_cast<std::size_t>(n) < inv_sqrt_table_.size()
               ? inv_sqrt_table_[static_cast<std::size_t>(n)]
               : 1.0 / std::sqrt(static_cast<double>(n));
  }

  void playout(std::uint64_t decision, std::uint64_t p) {
    path_.clear();
    int index = 0;
    path_.push_back(0);
    const int d = params_.depth;
    // Selection and expansion.
    while (nodes_[index].depth < d) {
      if (nodes_[index].first_child < 0) expand(index);
      const MctsNode& n = nodes_[index];
      int next = -1;
      for (int c = 0; c < n.child_count; ++c)
        if (nodes_[n.first_child + c].visits == 0) {
          next = n.first_child + c;
          break;
        }
      const bool created = next >= 0;
      if (!created) next = select(index);
      if (nodes_[next].stamp != stamp_) refresh(next);
      index = next;
      path_.push_back(index);
      if (created) break;
    }
    // Random completion to depth d.
    const MctsNode& leaf = nodes_[index];
    double end_energy = leaf.end_energy;
    if (leaf.depth < d) {
      Vec3 r = leaf.position, u = leaf.velocity;
      int level = leaf.level;
      // One 32-bit uniform per move, eight per Philox call; the pick
      // floor(u32 * count / 2^32) is uniform to 2^-32.
      std::array<std::uint64_t, 4> words{};
      std::uint64_t call = 0;
      for (int k = leaf.depth, j = 0; k < d; ++k, ++j) {
        if ((j & 7) == 0) words = rng_.bits(glider_, decision, p, call++);
        const std::uint64_t u32 = (words[(j & 7) >> 1] >> (32 * (j & 1))) & 0xffffffffULL;
        const Moves m = allowed_moves(level, max_level_);
        const int pick = static_cast<int>((u32 * static_cast<std::uint64_t>(m.count)) >> 32);
        level += m.move[pick];
        end_energy = fly_segment(k, level, r, u);
      }
    }
    const double score = end_energy - start_energy_;
    for (const int i : path_) {
      MctsNode& n = nodes_[i];
      ++n.visits;
      n.value += (score - n.value) / n.visits;
    }
  }

  D dynamics_;
  MctsParams params_;
  CounterRng rng_;
  std::uint64_t glider_;
  double interval_ = 0.5;
  int max_level_ = 4;
  std::vector<Trig> trig_;
  std::vector<double> log_table_, inv_sqrt_table_;
  std::vector<MctsNode> nodes_, scratch_;
  std::vector<int> path_;
  std::vector<Slice> slices_;
  Cache cache_{};
  const P* predictor_ = nullptr;
  double t0_ = 0.0;
  double start_energy_ = 0.0;
  std::uint32_t stamp_ = 0;
  int chosen_ = -1;
};

}  // namespace soaring
