#pragma once
// Mcts: Monte Carlo tree search over the dynamics' moves (docs/planning.md).
//
// The tree's edges are the moves the dynamics allows from a node's state
// (Dynamics::moves; for the Glider the bank moves -1, 0, +1 steps, for the
// Sailplane up to nine bank and c_L moves, at the limits only the ones that
// stay inside), each node one planned segment of one decision interval. A
// playout descends from the root by UCT,
//   U(A, a) = V(A + a) + 2 C sqrt(2 ln(sum_b N(A, b)) / N(A, a)),
// or by another tree policy (the type Tree, mcts/selection.hpp),
// creates one new node (children are tried in the order of Dynamics::moves,
// -1, 0, +1 for the Glider, before the policy chooses among them),
// completes the path to depth d with uniformly random allowed moves, and
// is scored by the predicted energy gain
// eps(end) - eps(start) (Dynamics::energy). The score is backed up as a
// running mean into every node on the path. The move taken is the root child
// with the highest mean (MctsChoice::best_mean, the default) or the most visits.
//
// Planned segments (the type Seg, mcts/segments.hpp): by default a segment
// is one step of the dynamics' integrator over the whole decision interval,
// with the predicted wind held at its value at the segment's midpoint time
// and the straight-line midpoint position x + u dt / 2 (docs/planning.md
// measures this against fine per-stage integration).
//
// Playouts (the type Play, mcts/playouts.hpp): one after another
// (Sequential, plain UCT, the default) or MctsParams::batch in flight with
// virtual visits (Batched).
//
// Storage: nodes live in one vector reused across decisions (no allocation
// per playout once it has grown to the tree size); each node caches its end
// state and end energy, so a playout integrates only the segments below the
// tree. Random moves are keyed by (seed, glider, decision, playout), the
// proportional tree policies' draws by (seed, glider, decision, playout,
// tree level) in a domain of their own: the same decision on any thread
// count, and independent of which thread runs which glider.
//
// Subtree reuse (MctsParams::reuse_subtree): after a decision, the chosen
// child's subtree becomes the next tree. Its visit counts and values are
// kept as prior statistics; its cached states are recomputed when first
// traversed (the glider's true state and the predictor have changed).
// Reuse needs one Mcts per glider; without it, one per thread suffices.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/random.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/plan/concepts.hpp"
#include "soaring/plan/mcts/params.hpp"
#include "soaring/plan/mcts/playouts.hpp"
#include "soaring/plan/mcts/segments.hpp"
#include "soaring/plan/mcts/selection.hpp"
#include "soaring/predict/concepts.hpp"

namespace soaring {

template <class P, class D = Glider, class Tree = Uct, class Seg = HeldWind<>,
          class Play = Sequential>
class Mcts {
  static_assert(Predictor<P>,
                "Mcts<P, D>: P must model soaring::Predictor (observe, predict, variance)");
  static_assert(Dynamics<D>,
                "Mcts<P, D>: D must model soaring::Dynamics (dynamics/concepts.hpp)");
  static_assert(TreePolicy<Tree>,
                "Mcts<P, D, Tree>: Tree must model soaring::TreePolicy (plan/mcts/selection.hpp)");
  static_assert(PlayoutSchedule<Play>,
                "Mcts<P, D, Tree, Seg, Play>: Play must model soaring::PlayoutSchedule "
                "(plan/mcts/playouts.hpp)");

 public:
  using State = typename D::State;
  using Node = MctsNode<State>;
  using dynamics_type = D;
  using predictor_type = P;
  using tree_policy = Tree;
  using segment_policy = Seg;
  using playout_schedule = Play;

  Mcts(const D& dynamics, const MctsParams& params, std::uint64_t seed, std::uint64_t glider)
      : dynamics_(dynamics),
        params_((params.validate(), params)),
        rng_(seed, RngDomain::planner),
        draw_rng_(seed, RngDomain::tree_policy),
        glider_(glider),
        tree_(params_),
        interval_(dynamics_.scales().time_to_nd(dynamics_.decision_interval())),
        segments_(dynamics_, params_, interval_),
        playouts_(params_) {}

  [[nodiscard]] const MctsParams& params() const noexcept { return params_; }
  [[nodiscard]] const D& dynamics() const noexcept { return dynamics_; }

  // Plans from state s at time t (non-dimensional) with the predictor's wind
  // and returns the move. `decision` numbers the decisions of this glider (it
  // keys the random moves).
  Decision decide(const State& s, const P& predictor, double t, std::uint64_t decision) {
    validate_state(dynamics_, s);
    detail::require(std::isfinite(t), "Mcts::decide t", t, "a finite time");
    ++stamp_;
    prepare(predictor, t, s);
    start_energy_ = dynamics_.energy(s, predictor.predict(t, s.position));
    if (params_.reuse_subtree && chosen_ >= 0) reroot();
    if (!params_.reuse_subtree || nodes_.empty() ||
        dynamics_.control_index(nodes_[0].state) != dynamics_.control_index(s)) {
      nodes_.clear();
      nodes_.emplace_back();
      hot_.assign(1, Hot{});
      meta_.assign(1, Meta{});
    }
    Node& root = nodes_[0];
    root.state = s;
    root.end_energy = start_energy_;
    root.stamp = stamp_;
    root.parent = -1;
    root.depth = 0;

    playouts_.run(*this, decision, params_.playouts);
    // The search ran on hot_ and meta_; the nodes carry the statistics too.
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      nodes_[i].value = hot_[i].value;
      nodes_[i].visits = hot_[i].visits;
      nodes_[i].first_child = hot_[i].first_child;
      nodes_[i].child_count = meta_[i].child_count;
    }

    Decision out;
    const Node& r = nodes_[0];
    int best = -1;
    for (int c = 0; c < r.child_count; ++c) {
      const Node& n = nodes_[r.first_child + c];
      out.moves[c] = n.move;
      out.visits[c] = n.visits;
      out.values[c] = n.value;
      if (n.visits == 0) continue;
      if (best < 0) {
        best = c;
        continue;
      }
      const Node& b = nodes_[r.first_child + best];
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
  // be allowed where it is made.
  [[nodiscard]] double evaluate(const State& s, const P& predictor, double t,
                                std::span<const int> moves) {
    validate_state(dynamics_, s);
    detail::require(moves.size() <= static_cast<std::size_t>(params_.depth),
                    "Mcts::evaluate moves.size()", static_cast<double>(moves.size()),
                    "<= MctsParams.depth");
    prepare(predictor, t, s);
    const double start = dynamics_.energy(s, predictor.predict(t, s.position));
    State x = s;
    double end = start;
    for (std::size_t k = 0; k < moves.size(); ++k) {
      detail::require(is_allowed(dynamics_, x, moves[k]), "Mcts::evaluate move", moves[k],
                      "a move the dynamics allows from the state reached");
      dynamics_.apply(x, moves[k]);
      end = fly_segment(static_cast<int>(k), x);
    }
    return end - start;
  }

  // The tree of the last decision (node 0 the root), e.g. to draw the paths
  // considered. Positions are non-dimensional.
  [[nodiscard]] std::span<const Node> nodes() const noexcept { return nodes_; }
  // Predicted energy of the start state (v_c^2), as used in the scores.
  [[nodiscard]] double start_energy() const noexcept { return start_energy_; }

 private:
  void prepare(const P& predictor, double t, const State& s) {
    segments_.prepare(predictor, t, s);
  }
  // Segment k with the controls of s (the start state in, the end state
  // out); returns the end energy.
  double fly_segment(int k, State& s) { return segments_.fly(dynamics_, k, s); }

  // (Re)computes a node's cached end state from its parent's.
  void refresh(int index) {
    Node& n = nodes_[index];
    const Node& parent = nodes_[n.parent];
    State x = parent.state;
    dynamics_.apply(x, n.move);
    n.end_energy = fly_segment(parent.depth, x);
    n.state = x;
    n.stamp = stamp_;
  }

  void expand(int index) {
    const Moves moves = dynamics_.moves(nodes_[index].state);
    const int first = static_cast<int>(nodes_.size());
    const auto depth = static_cast<std::uint8_t>(nodes_[index].depth + 1);
    for (int c = 0; c < moves.count; ++c) {
      Node child;
      child.parent = index;
      child.move = static_cast<std::int8_t>(moves.move[static_cast<std::size_t>(c)]);
      child.depth = depth;
      nodes_.push_back(child);
      hot_.push_back(Hot{});
      meta_.push_back(Meta{0, depth});
    }
    nodes_[index].first_child = first;
    nodes_[index].child_count = static_cast<std::int8_t>(moves.count);
    hot_[static_cast<std::size_t>(index)].first_child = first;
    meta_[static_cast<std::size_t>(index)].child_count = static_cast<std::int8_t>(moves.count);
  }

  // Makes the previously chosen child's subtree the tree (reuse_subtree).
  void reroot() {
    copy_subtree(nodes_, chosen_, scratch_);
    std::swap(nodes_, scratch_);
    chosen_ = -1;
    hot_.resize(nodes_.size());
    meta_.resize(nodes_.size());
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      hot_[i] = Hot{nodes_[i].value, nodes_[i].visits, nodes_[i].first_child};
      meta_[i] = Meta{nodes_[i].child_count, nodes_[i].depth};
    }
  }

  // The uniform draw of playout p at node `index`, keyed by (glider,
  // decision, playout, the node's depth): one draw per level of a descent.
  [[nodiscard]] double draw(int index, std::uint64_t decision, std::uint64_t p) const noexcept {
    const auto depth = meta_[static_cast<std::size_t>(index)].depth;
    return detail::u01_closed_open(draw_rng_.bits(glider_, decision, p, depth)[0]);
  }

  // The child of node `index` the tree policy picks.
  [[nodiscard]] int select(int index, std::uint64_t decision, std::uint64_t p) const noexcept {
    const auto i = static_cast<std::size_t>(index);
    const Hot* ch = hot_.data() + hot_[i].first_child;
    const int count = meta_[i].child_count;
    const auto u = [&] { return draw(index, decision, p); };
    return hot_[i].first_child + tree_.select(ch, count, hot_[i].visits, u);
  }

  // Visits `next`, a child of the path's last node: refreshes its cached
  // state when new (or from a reused subtree) and appends it to the path.
  void step_to(int parent, int next, bool created, bool virtual_visits) {
    if (created || (params_.reuse_subtree && nodes_[next].stamp != stamp_)) refresh(next);
    if (created && virtual_visits)  // a neutral value until its first score
      hot_[static_cast<std::size_t>(next)].value = hot_[static_cast<std::size_t>(parent)].value;
    path_.push_back(next);
    if (virtual_visits) ++hot_[static_cast<std::size_t>(next)].visits;
  }

  // Selection and expansion from the root: appends the path's nodes to
  // path_ and returns the leaf (a new node, or a node at depth d). With
  // `virtual_visits` every node on the path counts one visit at once.
  // (decision, p) key the tree policy's draws of playout p.
  int descend(bool virtual_visits, std::uint64_t decision, std::uint64_t p) {
    int index = 0;
    path_.push_back(0);
    if (virtual_visits) ++hot_[0].visits;
    const int d = params_.depth;
    const auto depth = [&](int i) { return meta_[static_cast<std::size_t>(i)].depth; };
    while (depth(index) < d) {
      if (hot_[static_cast<std::size_t>(index)].first_child < 0) expand(index);
      const int first = hot_[static_cast<std::size_t>(index)].first_child;
      const int count = meta_[static_cast<std::size_t>(index)].child_count;
      int next = -1;
      if constexpr (tries_unvisited_first<Tree>) {
        for (int c = 0; c < count; ++c)
          if (hot_[static_cast<std::size_t>(first + c)].visits == 0) {
            next = first + c;
            break;
          }
        if (next < 0) next = select(index, decision, p);
      } else {
        next = select(index, decision, p);
      }
      // A node's cached state is from this decision unless it came with a
      // reused subtree.
      const bool created = hot_[static_cast<std::size_t>(next)].visits == 0;
      step_to(index, next, created, virtual_visits);
      index = next;
      if (!created) continue;
      if constexpr (expands_random_child<Tree>) {
        if (depth(index) < d) {
          if (hot_[static_cast<std::size_t>(index)].first_child < 0) expand(index);
          const int n = meta_[static_cast<std::size_t>(index)].child_count;
          const int c = std::min(n - 1, static_cast<int>(draw(index, decision, p) * n));
          const int child = hot_[static_cast<std::size_t>(index)].first_child + c;
          step_to(index, child, true, virtual_visits);
          index = child;
        }
      }
      break;
    }
    return index;
  }

  // ---- the search steps a playout schedule (the type Play) drives ----
  friend typename Play::template Playouts<Mcts>;

  // Random completion of one playout to depth d: the state, the segment
  // index and the random words of one path below the tree.
  struct Lane {
    State x;
    double end_energy = 0.0;
    std::uint64_t p = 0, call = 0;
    int k = 0, j = 0;
    std::array<std::uint64_t, 4> words{};
  };

  void clear_path() noexcept { path_.clear(); }
  [[nodiscard]] const std::vector<int>& path() const noexcept { return path_; }
  // Takes back the visits the descents since clear_path() counted.
  void undo_virtual_visits() noexcept {
    for (const int i : path_) --hot_[static_cast<std::size_t>(i)].visits;
  }

  void start_lane(Lane& l, int leaf, std::uint64_t p) {
    const Node& n = nodes_[leaf];
    l.x = n.state;
    l.end_energy = n.end_energy;
    l.p = p;
    l.call = 0;
    l.k = n.depth;
    l.j = 0;
  }
  [[nodiscard]] bool lane_done(const Lane& l) const noexcept { return l.k >= params_.depth; }

  // One random move and one segment of a lane. One 32-bit uniform per move,
  // eight per Philox call; the pick floor(u32 * count / 2^32) is uniform to
  // 2^-32.
  void lane_step(Lane& l, std::uint64_t decision) {
    const int j = l.j;
    if ((j & 7) == 0) l.words = rng_.bits(glider_, decision, l.p, l.call++);
    const std::uint64_t u32 = (l.words[(j & 7) >> 1] >> (32 * (j & 1))) & 0xffffffffULL;
    const Moves m = dynamics_.moves(l.x);
    const int pick = static_cast<int>((u32 * static_cast<std::uint64_t>(m.count)) >> 32);
    dynamics_.apply(l.x, m.move[static_cast<std::size_t>(pick)]);
    l.end_energy = fly_segment(l.k, l.x);
    ++l.k;
    ++l.j;
  }

  // The score of the lane's completed playout, eps(end) - eps(start), as
  // the running mean of every node on path[0, len).
  void backup(const int* path, std::size_t len, const Lane& l) {
    const double score = l.end_energy - start_energy_;
    for (std::size_t i = 0; i < len; ++i) {
      Hot& n = hot_[static_cast<std::size_t>(path[i])];
      ++n.visits;
      n.value = n.visits == 1 ? score : n.value + (score - n.value) / n.visits;
    }
  }

  D dynamics_;
  MctsParams params_;
  CounterRng rng_, draw_rng_;  // the completions' moves; the tree policy's draws
  std::uint64_t glider_;
  Tree tree_;
  double interval_ = 0.5;
  typename Seg::template Segments<P, D> segments_;
  // The search's hot statistics, parallel to nodes_ (small, so that the
  // selection's reads of a node's children stay in cache).
  struct Hot {
    double value = 0.0;
    int visits = 0;
    int first_child = -1;
  };
  struct Meta {
    std::int8_t child_count = 0;
    std::uint8_t depth = 0;
  };
  std::vector<Node> nodes_, scratch_;
  std::vector<Hot> hot_;
  std::vector<Meta> meta_;
  std::vector<int> path_;  // the paths of the playouts in flight, one after another
  typename Play::template Playouts<Mcts> playouts_;
  double start_energy_ = 0.0;
  std::uint32_t stamp_ = 0;
  int chosen_ = -1;
};

}  // namespace soaring
